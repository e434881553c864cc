#!/usr/bin/env bash
# The main job on the shipped default: install what is missing, build,
# compile every shipped model into out/databases/ (one summary line each),
# then simulate a pile in the transport box, recognise it and plan a pick
# with grasprt (the shipped arm beside the box), and finally clear a box,
# every pick executed in physics.
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"
echo "Building graspc (first time: a few minutes)..."
configure "$repo/build"
build "$repo/build" graspc graspsim grasprt
echo "Compiling the shipped models (models/objects/catalog.json) into out/databases/:"
"$repo/build/bin/graspc" build "$repo/models/objects/catalog.json" -o "$repo/out/databases" --dumps
echo "Inspect one: build/bin/graspc dump out/databases/pipe_tee.graspdb | less"
echo
echo "A simulated pile (seed 7, Kinect noise on) in out/scene/, recognised with grasprt detect:"
"$repo/build/bin/graspsim" scene --objects dumbbell:3,pipe_tee:2,pipe_elbow:2,can:2,box:1 --seed 7 -o "$repo/out/scene"
dbs=()
for name in dumbbell pipe_tee pipe_elbow can box; do dbs+=(--db "$repo/out/databases/$name.graspdb"); done
"$repo/build/bin/grasprt" detect "${dbs[@]}" --scan "$repo/out/scene/scan.pcd" -o "$repo/out/scene/result.json" \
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
      f"; {1000 * result['timings']['total_s']:.0f} ms. Poses are X_WO in the world frame (out/scene/result.json).")
PY
echo
echo "A pick on the same scan (models/robots/iiwa14_graspdb.urdf, models/worlds/box_side.json):"
pick_status=0
"$repo/build/bin/grasprt" pick "${dbs[@]}" --scan "$repo/out/scene/scan.pcd" \
  --robot "$repo/models/robots/iiwa14_graspdb.urdf" --world "$repo/models/worlds/box_side.json" \
  -o "$repo/out/scene/pick.json" --report "$repo/out/scene/pick.html" >/dev/null || pick_status=$?
((pick_status <= 1)) || exit "$pick_status"
python3 - "$repo/out/scene/pick.json" <<'PY'
import json, sys
p = json.load(open(sys.argv[1]))
c, t = p["candidates"], p["timings"]
if p["status"] != "ok":
    print(f"no pick: {p['status']}: {p['message']}")
else:
    o, g = p["object"], p["grasp"]
    at = [round(row[3], 3) for row in o["X_WO"][:3]]
    print(f"picks the {o['model']} of rank {o['rank']} at {at} (m, world) with grasp {g['key']}, "
          f"jaws closing to {1000 * g['width']:.0f} mm")
    for s in p["segments"]:
        print(f"  {s['start_s']:5.2f} s  segment {s['name']:<12} {len(s['joints']):>3} waypoints, {s['t_s'][-1]:.2f} s")
    for e in p["gripper"]:
        print(f"  {e['t_s']:5.2f} s  gripper {e['command']:<5} to {1000 * e['width']:.0f} mm")
print(f"candidates: {c['total']} in all; removed: {c['from_below']} from below, {c['height_map']} by the height map "
      f"and box, {c['ik']} by IK, {c['planning']} by planning; {c['not_evaluated']} on lower-ranked objects not needed")
print(f"time: recognition {1000 * t['recognition_s']:.0f} ms, grasp selection {1000 * t['selection_s']:.0f} ms, "
      f"planning {1000 * t['planning_s']:.0f} ms, total {1000 * t['total_s']:.0f} ms (out/scene/pick.json)")
PY
echo
echo "Clearing a box of the same mix, every pick executed in MuJoCo (the gripper closes on the object,"
echo "lifts it and carries it out; only what is carried out leaves the box):"
"$repo/build/bin/graspsim" clear --objects dumbbell:2,pipe_tee:2,pipe_elbow:2,can:2,box:2 --runs 1 --seed 7 \
  "${dbs[@]}" -o "$repo/out/box_clearing" --report "$repo/out/box_clearing/clear.html" --log "$repo/out/box_clearing.log" | grep -E "boxes cleared;"
echo "(out/box_clearing/table.md and table.json, with why each object left could not be grasped;"
echo " the log of each attempt in out/box_clearing.log)"
"$repo/build/bin/graspc" report "$repo/out/databases/pipe_tee.graspdb" -o "$repo/out/databases/pipe_tee.html" --quiet
echo
echo "Open these in a browser (self-contained, offline; drag to orbit, toggle layers on the left):"
echo "  out/scene/pick.html             the pick: scan, objects, every candidate grasp, height map, the arm's motion"
echo "  out/box_clearing/clear.html     the run table and a view of every attempt"
echo "  out/databases/pipe_tee.html     a model: primitives, graph, symmetry axes, grasps by score"
