#!/usr/bin/env bash
# The main job on the shipped default: install what is missing, build, and
# compile every shipped model into out/databases/, one summary line each.
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"
echo "Building graspc (first time: a few minutes)..."
configure "$repo/build"
build "$repo/build" graspc
echo "Compiling the shipped models (models/objects/catalog.json) into out/databases/:"
"$repo/build/compiler/graspc" build "$repo/models/objects/catalog.json" -o "$repo/out/databases" --dumps
echo "Inspect one: build/compiler/graspc dump out/databases/pipe_tee.graspdb | less"
