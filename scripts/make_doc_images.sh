#!/usr/bin/env bash
# Regenerates the pictures in docs/images/ from the current build:
#   ./scripts/make_doc_images.sh   (after ./scripts/demo.sh or a build)
set -euo pipefail
repo=$(cd "$(dirname "$0")/.." && pwd)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
"$repo/build/sim/graspsim" scene --objects dumbbell:3,pipe_tee:3,pipe_elbow:2,can:1,box:1 --seed 7 -o "$tmp/pile"
mkdir -p "$repo/docs/images"
cp "$tmp/pile/depth.png" "$repo/docs/images/pile_depth.png"
cp "$tmp/pile/labels.png" "$repo/docs/images/pile_labels.png"
echo "wrote docs/images/pile_depth.png and docs/images/pile_labels.png"
