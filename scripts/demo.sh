#!/usr/bin/env bash
# The main job on the shipped default: install what is missing, build,
# compile every shipped model into out/databases/ (one summary line each),
# then simulate a pile in the transport box and recognise it with grasprt.
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"
echo "Building graspc (first time: a few minutes)..."
configure "$repo/build"
build "$repo/build" graspc graspsim grasprt
echo "Compiling the shipped models (models/objects/catalog.json) into out/databases/:"
"$repo/build/compiler/graspc" build "$repo/models/objects/catalog.json" -o "$repo/out/databases" --dumps
echo "Inspect one: build/compiler/graspc dump out/databases/pipe_tee.graspdb | less"
echo
echo "A simulated pile (seed 7, Kinect noise on) in out/scene/, recognised with grasprt detect:"
"$repo/build/sim/graspsim" scene --objects dumbbell:3,pipe_tee:2,pipe_elbow:2,can:2,box:1 --seed 7 -o "$repo/out/scene"
dbs=()
for name in dumbbell pipe_tee pipe_elbow can box; do dbs+=(--db "$repo/out/databases/$name.graspdb"); done
"$repo/build/runtime/grasprt" detect "${dbs[@]}" --scan "$repo/out/scene/scan.pcd" -o "$repo/out/scene/result.json" \
  --background "$repo/out/scene/background.pcd"
python3 - "$repo/out/scene/result.json" "$repo/out/scene/truth.json" <<'PY'
import json, math, sys
result, truth = (json.load(open(f)) for f in sys.argv[1:])
print("rank  model       x (m)    y (m)    z (m)   score  visible points")
for o in result["objects"]:
    t = [row[3] for row in o["X_WO"][:3]]
    print(f"{o['rank']:>4}  {o['model']:<10} {t[0]:7.3f}  {t[1]:7.3f}  {t[2]:7.3f}   {o['score']:.2f}  {o['visible_points']:>6}")
seen = sum(1 for o in truth["objects"] if o["visible_fraction"] >= 0.5)
print(f"{len(result['objects'])} recognised; the truth has {len(truth['objects'])} objects, {seen} of them >= 50 % visible"
      f"; {result['timings_ms']['total']:.0f} ms. Poses are X_WO in the world frame (out/scene/result.json).")
PY
