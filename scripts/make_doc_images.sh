#!/usr/bin/env bash
# Regenerates the pictures in docs/images/ from the current build:
#   ./scripts/make_doc_images.sh   (after ./scripts/demo.sh or a build)
# The pile's depth and label images, and screenshots of a pick report and a
# model report taken in headless Chromium (scripts/setup.sh installs it).
set -euo pipefail
repo=$(cd "$(dirname "$0")/.." && pwd)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
"$repo/build/bin/graspsim" scene --objects dumbbell:3,pipe_tee:3,pipe_elbow:2,can:1,box:1 --seed 7 -o "$tmp/pile"
mkdir -p "$repo/docs/images"
cp "$tmp/pile/depth.png" "$repo/docs/images/pile_depth.png"
cp "$tmp/pile/labels.png" "$repo/docs/images/pile_labels.png"

# The demo's pile and pick (seed 7), as the README shows them.
"$repo/build/bin/graspsim" scene --objects dumbbell:3,pipe_tee:2,pipe_elbow:2,can:2,box:1 --seed 7 -o "$tmp/scene"
dbs=()
for name in dumbbell pipe_tee pipe_elbow can box; do dbs+=(--db "$repo/databases/$name.graspdb"); done
# Run from $tmp so the reports name the inputs as the README does.
(cd "$tmp" && mkdir -p out databases && ln -s ../scene out/scene && cp "$repo/databases/pipe_tee.graspdb" databases/ &&
  "$repo/build/bin/grasprt" pick "${dbs[@]}" --scan out/scene/scan.pcd \
    --robot "$repo/models/robots/iiwa14_graspdb.urdf" --world "$repo/models/worlds/box_side.json" \
    -o pick.json --report pick.html >/dev/null &&
  "$repo/build/bin/graspc" report databases/pipe_tee.graspdb -o model.html >/dev/null)
shoot() { "$repo/scripts/headless_chromium.sh" --screenshot="$2" "file://$1" >/dev/null 2>&1; }
shoot "$tmp/pick.html" "$repo/docs/images/pick_report.png"
shoot "$tmp/model.html" "$repo/docs/images/model_report.png"
echo "wrote docs/images/pile_depth.png, pile_labels.png, pick_report.png and model_report.png"
