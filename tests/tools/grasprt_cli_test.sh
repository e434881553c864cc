#!/usr/bin/env bash
# One case of grasprt's command-line contract:
#   grasprt_cli_test.sh CASE GRASPRT GRASPSIM SOURCE_DIR WORK_DIR
set -u
case_name=$1 grasprt=$2 graspsim=$3 src=$4 work=$5
rm -rf "$work" && mkdir -p "$work" && cd "$work" || exit 1

tool=grasprt
source "$(dirname "${BASH_SOURCE[0]}")/cli_lib.sh"
db=$src/databases
# A small simulated pile (organized 640x480 PCD with VIEWPOINT) and its truth.
scene() { "$graspsim" scene --objects dumbbell:2,pipe_tee:1 --seed 5 -o s >/dev/null || fail "graspsim failed"; }
detect_args=(detect --db "$db/dumbbell.graspdb" --db "$db/pipe_tee.graspdb")

case $case_name in
detect_contract)
  scene
  run 0 "$grasprt" "${detect_args[@]}" --scan s/scan.pcd -o r.json --background bg.pcd
  grep -q "^detect: 3 objects" out.txt || fail "summary line: $(cat out.txt)"
  [[ -s err.txt ]] && fail "stderr not empty: $(cat err.txt)"
  validate recognition r.json
  validate truth s/truth.json
  python3 - r.json s/truth.json bg.pcd <<'PY' || fail "result.json contract"
import json, math, sys
r, t = json.load(open(sys.argv[1])), json.load(open(sys.argv[2]))
assert next(iter(r)) == "format" and r["format"] == "graspdb.recognition/1.0", r["format"]
assert r["status"] == "ok" and r["message"] == ""
assert r["timings"]["total_s"] >= r["timings"]["preprocess_s"] > 0
assert [o["rank"] for o in r["objects"]] == list(range(1, len(r["objects"]) + 1))
for o in r["objects"]:
    X = o["X_WO"]
    assert len(X) == 4 and all(len(row) == 4 for row in X) and X[3] == [0, 0, 0, 1]
    for i in range(3):  # orthonormal rotation
        for j in range(3):
            d = sum(X[k][i] * X[k][j] for k in range(3))
            assert abs(d - (i == j)) < 1e-6, (i, j, d)
    assert 0 < o["score"] <= 1 and o["visible_points"] > 0
    # Both shipped models have their origin at the centre: compare positions.
    near = [math.dist([X[i][3] for i in range(3)], [T["X_WO"][i][3] for i in range(3)])
            for T in t["objects"] if T["model"] == o["model"]]
    assert min(near) < 0.01, (o["model"], near)
header = open(sys.argv[3], "rb").read(400).split(b"DATA")[0].decode()
assert f"POINTS {r['background_points']}\n" in header, header
PY
  ;;
deterministic)
  scene
  run 0 "$grasprt" "${detect_args[@]}" --scan s/scan.pcd -o a.json
  run 0 "$grasprt" "${detect_args[@]}" --scan s/scan.pcd -o b.json
  python3 -c "
import json, sys
a, b = (json.load(open(f)) for f in sys.argv[1:])
assert a['objects'] == b['objects'] and a['background_points'] == b['background_points']" a.json b.json \
    || fail "two runs on the same scan gave different objects"
  ;;
primitives_db)
  scene
  run 0 "$grasprt" primitives --db "$db/dumbbell.graspdb" --scan s/scan.pcd -o p.json
  validate primitives p.json
  python3 - p.json "$db/dumbbell.graspdb.txt" <<'PY' || fail "prims.json contract"
import json, sys
p = json.load(open(sys.argv[1]))["primitives"]
assert p, "no primitives"
kinds = {q["type"] for q in p}
assert kinds <= {"cylinder", "sphere", "plane"}, kinds
assert "cylinder" in kinds and "sphere" in kinds, kinds
for q in p:
    assert q["support"] and all(0 <= i < 640 * 480 for i in q["support"])
    if q["type"] == "sphere":
        assert abs(q["radius"] - 0.025) < 1e-3, q["radius"]  # the dumbbell's heads
    if q["type"] == "plane":
        assert len(q["normal"]) == 3 and len(q["point"]) == 3
PY
  ;;
primitives_free_radii)
  scene
  run 0 "$grasprt" primitives --radius-range 0.01:0.05 --scan s/scan.pcd -o p.json
  python3 -c "
import json, sys
p = json.load(open(sys.argv[1]))['primitives']
r = [q['radius'] for q in p if q['type'] != 'plane']
assert r and all(0.01 <= x <= 0.05 for x in r), r" p.json || fail "free radii outside the range"
  ;;
no_viewpoint)
  scene
  python3 - s/scan.pcd nv.pcd <<'PY'
import sys
data = open(sys.argv[1], "rb").read()
head, body = data.split(b"DATA binary\n", 1)
head = b"".join(l + b"\n" for l in head.split(b"\n") if l and not l.startswith(b"VIEWPOINT"))
open(sys.argv[2], "wb").write(head + b"DATA binary\n" + body)
PY
  # Uncropped, the whole scan is searched: under ASan that takes longer than
  # the 5 s default budget, so the test gives its own deadline.
  run 0 "$grasprt" "${detect_args[@]}" --scan nv.pcd -o r.json --deadline-ms 600000
  one_line_error "no VIEWPOINT"
  grep -q "assumed to be the identity" err.txt || fail "the warning does not say what is assumed: $(cat err.txt)"
  [[ -s r.json ]] || fail "no result written"
  ;;
unorganized)
  scene
  # The valid points only, as an ASCII cloud of height 1.
  python3 - s/scan.pcd flat.pcd <<'PY'
import math, struct, sys
data = open(sys.argv[1], "rb").read()
head, body = data.split(b"DATA binary\n", 1)
pts = [p for p in struct.iter_unpack("<fff", body) if all(math.isfinite(c) for c in p)]
viewpoint = [l for l in head.decode().split("\n") if l.startswith("VIEWPOINT")][0]
with open(sys.argv[2], "w") as f:
    f.write("VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n")
    f.write(f"WIDTH {len(pts)}\nHEIGHT 1\n{viewpoint}\nPOINTS {len(pts)}\nDATA ascii\n")
    f.writelines("%.6f %.6f %.6f\n" % p for p in pts)
PY
  run 0 "$grasprt" "${detect_args[@]}" --scan flat.pcd -o r.json
  python3 -c "
import json, sys
n = len(json.load(open(sys.argv[1]))['objects'])
assert n >= 2, n" r.json || fail "an unorganized cloud of the scene gave too few objects: $(cat out.txt)"
  ;;
empty_cloud)
  printf 'VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 0\nHEIGHT 1\nPOINTS 0\nDATA ascii\n' >empty.pcd
  run 2 "$grasprt" "${detect_args[@]}" --scan empty.pcd -o r.json
  one_line_error "no points"
  [[ -e r.json ]] && fail "wrote a result for an empty cloud"
  ;;
all_nan)
  { printf 'VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 4\nHEIGHT 2\nPOINTS 8\nDATA ascii\n'
    for i in 1 2 3 4 5 6 7 8; do echo "nan nan nan"; done; } >nan.pcd
  run 2 "$grasprt" "${detect_args[@]}" --scan nan.pcd -o r.json
  one_line_error "NaN"
  run 2 "$grasprt" primitives --scan nan.pcd -o p.json
  one_line_error "NaN"
  ;;
too_large)
  # 5 million points (60 MB of zeros after the header): refused, not processed.
  { printf 'VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 5000000\nHEIGHT 1\nPOINTS 5000000\nDATA binary\n'
    head -c 60000000 /dev/zero; } >big.pcd
  run 2 "$grasprt" "${detect_args[@]}" --scan big.pcd -o r.json
  one_line_error "5000000 points"
  rm -f big.pcd
  ;;
truncated_scan)
  scene
  head -c 100000 s/scan.pcd >cut.pcd
  run 2 "$grasprt" "${detect_args[@]}" --scan cut.pcd -o r.json
  one_line_error "cut.pcd"
  echo "not a point cloud" >junk.pcd
  run 2 "$grasprt" "${detect_args[@]}" --scan junk.pcd -o r.json
  one_line_error "junk.pcd"
  run 2 "$grasprt" "${detect_args[@]}" --scan missing.pcd -o r.json
  one_line_error "missing.pcd"
  ;;
bad_artifacts)
  scene
  for f in future_major bitflip truncated empty bad_magic; do
    run 2 "$grasprt" detect --db "$src/tests/conformance/$f.graspdb" --scan s/scan.pcd -o r.json
    one_line_error "$f.graspdb"
  done
  grep -q "version" <("$grasprt" detect --db "$src/tests/conformance/future_major.graspdb" --scan s/scan.pcd -o r.json 2>&1) \
    || fail "a future major version is not named as such"
  [[ -e r.json ]] && fail "wrote a result with a bad artifact"
  ;;
keeps_old_output)
  echo '{"old": true}' >r.json
  run 2 "$grasprt" "${detect_args[@]}" --scan missing.pcd -o r.json
  grep -q '"old"' r.json || fail "a failed run replaced the old result"
  ;;
unwritable_output)
  scene
  run 2 "$grasprt" "${detect_args[@]}" --scan s/scan.pcd -o /proc/graspdb_not_here/r.json
  one_line_error "/proc/graspdb_not_here"
  ;;
bad_option)
  run 2 "$grasprt" detect --scan x.pcd -o r.json
  one_line_error "--db"
  run 2 "$grasprt" detect --db "$db/can.graspdb" --scan x.pcd -o r.json --frobnicate 1
  one_line_error "--frobnicate"
  run 2 "$grasprt" primitives --scan x.pcd -o p.json --radius-range 0.1
  one_line_error "MIN:MAX"
  run 2 "$grasprt" primitives --scan x.pcd -o p.json --radius-range 0.1:0.05
  one_line_error "MIN < MAX"
  run 2 "$grasprt" primitives --scan x.pcd -o p.json --radius-range 0.01:0.05 --db "$db/can.graspdb"
  one_line_error "excludes"
  run 2 "$grasprt" detect --db "$db/can.graspdb" --scan x.pcd -o r.json --deadline-ms=-5
  one_line_error "--deadline-ms"
  run 2 "$grasprt" detect --db "$db/can.graspdb" --scan x.pcd -o r.json --threads 1000
  one_line_error "--threads"
  run 2 "$grasprt" detect --db "$db/can.graspdb" --scan x.pcd
  one_line_error "-o"
  run 2 "$grasprt" teleport
  grep -q "unknown command" err.txt || fail "unknown command: $(cat err.txt)"
  run 0 "$grasprt" --help
  grep -q "detect" out.txt || fail "--help does not list detect"
  run 2 "$grasprt"
  one_line_error "subcommand is required"
  ;;
pick_contract)
  scene
  run 0 "$grasprt" pick --db "$db/dumbbell.graspdb" --db "$db/pipe_tee.graspdb" --scan s/scan.pcd \
    --robot "$src/models/robots/iiwa14_graspdb.urdf" --world "$src/models/worlds/box_side.json" -o p.json
  grep -q "^pick: ok" out.txt || fail "summary line: $(cat out.txt)"
  validate pick p.json
  python3 - p.json <<'PY' || fail "pick.json contract"
import json, sys
p = json.load(open(sys.argv[1]))
assert next(iter(p)) == "format" and p["format"] == "graspdb.pick/1.1"
assert p["status"] == "ok" and p["message"] == ""
assert set(p["frames"]) == {"W", "O", "G", "Pre"}
assert [s["name"] for s in p["segments"]] == ["over_box", "to_pregrasp", "approach", "lift", "retreat"]
assert sorted(p["planning_order"]) == sorted(["over_box", "to_pregrasp", "approach"])
for s in p["segments"]:
    assert all(len(q) == 7 for q in s["joints"]) and len(s["t_s"]) == len(s["joints"])
    assert s["t_s"] == sorted(s["t_s"])
    # The motion (1.1): samples every period_s and at the end, from rest at
    # the first waypoint to rest at the last.
    m = s["samples"]
    n = len(m["t_s"])
    assert n >= 1 and len(m["q"]) == len(m["qd"]) == len(m["qdd"]) == n
    assert m["t_s"][0] == 0 and abs(m["t_s"][-1] - s["t_s"][-1]) < 1e-12
    assert all(0 < b - a <= m["period_s"] + 1e-12 for a, b in zip(m["t_s"], m["t_s"][1:]))
    assert max(abs(x - y) for x, y in zip(m["q"][0], s["joints"][0])) < 1e-9
    assert max(abs(x - y) for x, y in zip(m["q"][-1], s["joints"][-1])) < 1e-6
    assert max(map(abs, m["qd"][0] + m["qd"][-1])) < 1e-6
# One clock: segments back to back or later, the gripper closing at the grasp.
for a, b in zip(p["segments"], p["segments"][1:]):
    assert b["start_s"] >= a["start_s"] + a["t_s"][-1] - 1e-9
assert [e["command"] for e in p["gripper"]] == ["open", "close", "open"]
approach = p["segments"][2]
assert abs(p["gripper"][1]["t_s"] - (approach["start_s"] + approach["t_s"][-1])) < 1e-9
t = p["timings"]
assert t["total_s"] >= t["recognition_s"] > 0 and t["total_s"] < 60, t
assert abs(p["gripper"][1]["width"] - p["grasp"]["width"]) < 1e-12
assert p["arm"] == 0
# Segments join up.
for a, b in zip(p["segments"], p["segments"][1:]):
    assert max(abs(x - y) for x, y in zip(a["joints"][-1], b["joints"][0])) < 1e-9
assert -p["grasp"]["X_WG"][2][2] > 0.3, "approach from above"
PY
  ;;
pick_deterministic)
  scene
  # On one thread and on three: the same pick (the threads only split the work).
  for t in 1 3; do
    run 0 "$grasprt" pick --db "$db/pipe_tee.graspdb" --scan s/scan.pcd --robot "$src/models/robots/iiwa14_graspdb.urdf" \
      --threads $t -o t$t.json
  done
  python3 -c "
import json, sys
a, b = (json.load(open(f)) for f in sys.argv[1:])
assert a['grasp'] == b['grasp'] and a['segments'] == b['segments'] and a['candidates'] == b['candidates']" t1.json t3.json \
    || fail "two picks on the same scan, on 1 and 3 threads, differ"
  ;;
pick_timeout)
  scene
  # A deadline too short for the whole pick: a result with status timeout and
  # what was done, exit 1 (it was exit 2 with no file). Also for detect.
  run 1 "$grasprt" pick --db "$db/pipe_tee.graspdb" --scan s/scan.pcd --robot "$src/models/robots/iiwa14_graspdb.urdf" \
    --deadline-ms 40 -o p.json
  python3 -c "
import json, sys
p = json.load(open(sys.argv[1]))
assert p['status'] == 'timeout' and 'deadline' in p['message'] and p['segments'] == [], p" p.json \
    || fail "timeout result: $(cat p.json)"
  validate pick p.json
  run 1 "$grasprt" "${detect_args[@]}" --scan s/scan.pcd --deadline-ms 1 -o r.json
  python3 -c "
import json, sys
r = json.load(open(sys.argv[1]))
assert r['status'] == 'timeout' and r['objects'] == [], r" r.json || fail "detect timeout: $(cat r.json)"
  validate recognition r.json
  ;;
pick_no_grasp)
  scene
  # A world with the robot 3 m away: nothing is reachable, which is an outcome, not an error.
  echo '{"format": "graspdb.world/1.0", "robot_base": {"xyz": [0, -3.0, 0]}}' > far.json
  run 1 "$grasprt" pick --db "$db/pipe_tee.graspdb" --scan s/scan.pcd --robot "$src/models/robots/iiwa14_graspdb.urdf" \
    --world far.json -o p.json
  python3 -c "
import json, sys
p = json.load(open(sys.argv[1]))
assert p['status'] == 'no_feasible_grasp' and p['message'] and p['segments'] == [] and p['grasp'] is None" p.json \
    || fail "no-grasp result: $(cat p.json)"
  validate pick p.json
  ;;
pick_camera_check)
  scene
  # The scan's VIEWPOINT moved along x: the box it sees is that far off.
  moved_scan() {
    python3 - s/scan.pcd "$1" "$2" <<'PY'
import sys
src, dx, dst = sys.argv[1], float(sys.argv[2]), sys.argv[3]
data = open(src, "rb").read()
head, sep, body = data.partition(b"\nDATA")
lines = head.decode().split("\n")
for i, l in enumerate(lines):
    if l.startswith("VIEWPOINT"):
        v = l.split()
        v[1] = repr(float(v[1]) + dx)
        lines[i] = " ".join(v)
open(dst, "wb").write("\n".join(lines).encode() + sep + body)
PY
  }
  args=(pick --db "$db/pipe_tee.graspdb" --robot "$src/models/robots/iiwa14_graspdb.urdf" -o p.json)
  moved_scan 0.03 far.pcd
  run 2 "$grasprt" "${args[@]}" --scan far.pcd
  one_line_error "camera check: by the box it sees, the camera is"
  grep -qF "beyond the 15 mm / 1.5 deg bound: recalibrate the camera" err.txt || fail "no bound: $(cat err.txt)"
  [[ -e p.json ]] && fail "a refused scan left p.json"
  # 10 cm off: the walls' points lie outside the fit's gate; the scan sees
  # through the box where the pose puts it.
  moved_scan 0.1 gross.pcd
  run 2 "$grasprt" "${args[@]}" --scan gross.pcd
  one_line_error "camera check: the box is not where the camera pose puts it"
  [[ -e p.json ]] && fail "a refused scan left p.json"
  # Off: used as given (a 1 ms deadline: the pick times out at once).
  run 1 "$grasprt" "${args[@]}" --scan far.pcd --camera-check off --deadline-ms 1
  moved_scan 0.005 near.pcd
  "$grasprt" "${args[@]}" --scan near.pcd >out.txt 2>err.txt
  code=$?
  ((code <= 1)) || fail "exit $code: $(cat err.txt)"
  grep -q "^grasprt: camera corrected: by the box it sees, the camera is [45]\.[0-9] mm" err.txt || fail "no correction line: $(cat err.txt)"
  validate pick p.json
  ;;
pick_bad_inputs)
  scene
  args=(pick --db "$db/pipe_tee.graspdb" --scan s/scan.pcd -o p.json)
  run 2 "$grasprt" "${args[@]}"
  one_line_error "--robot is required"
  echo '<robot name="x"><link name="a"/>' > bad.urdf
  run 2 "$grasprt" "${args[@]}" --robot bad.urdf
  one_line_error "not a valid URDF"
  run 2 "$grasprt" "${args[@]}" --robot missing.urdf
  one_line_error "cannot read robot description"
  # The shipped arm with link_3's collision element removed: it planned
  # through link_3 and printed "pick: ok"; now refused, naming the link.
  python3 - "$src/models/robots/iiwa14_graspdb.urdf" unchecked.urdf <<'PY'
import sys, xml.etree.ElementTree as ET
tree = ET.parse(sys.argv[1])
link = next(l for l in tree.getroot().iter("link") if l.get("name") == "link_3")
for c in link.findall("collision"):
    link.remove(c)
tree.write(sys.argv[2])
PY
  run 2 "$grasprt" "${args[@]}" --robot unchecked.urdf
  one_line_error "link 'link_3' has visual geometry but no collision geometry"
  arm=(--robot "$src/models/robots/iiwa14_graspdb.urdf")
  # Mesh collision geometry without its offline conversion (graspc robot):
  # refused, naming the link; a converted file that is damaged is refused.
  shared_iiwa=$src/../shared/data/robots/iiwa_description/urdf/iiwa14_primitive_collision.urdf
  run 2 "$grasprt" "${args[@]}" --robot "$shared_iiwa"
  one_line_error "link 'iiwa_link_6': mesh collision geometry has not been converted"
  echo "graspdb.robot_collision/1.0" >damaged.collision
  run 2 "$grasprt" "${args[@]}" --robot "$shared_iiwa" --collision damaged.collision
  one_line_error "damaged.collision: "
  # Joint limits: a file that is not MoveIt's format, and one that widens.
  echo "limits: {}" >limits.yaml
  run 2 "$grasprt" "${args[@]}" "${arm[@]}" --joint-limits limits.yaml
  one_line_error "limits.yaml: has no 'joint_limits' map"
  # Bad world files: WORLD JSON | what the one-line error names. The spelling
  # before the versioning rule (graspdb-world/1) is read as 1.0; a newer minor
  # or another major is refused.
  while IFS='|' read -r world expected; do
    echo "$world" >w.json
    run 2 "$grasprt" "${args[@]}" "${arm[@]}" --world w.json
    one_line_error "$expected"
  done <<'CASES'
{"format": "graspdb.world/1.0", "q_start": [0, 0]}|7 joint values
{"format": "graspdb.world/1.0", "units": "mm"}|units
{"format": "graspdb.world/1.0", "box": {"inner_size": [600, 400]}}|is this one in millimetres?
{"format": "graspdb-world/1", "box": 3}|box must be an object
{"format": "graspdb.world/1.2"}|graspdb.world/1.2
{"format": "graspdb.world/1.0", "obstacles": [{"xyz": [0.5, 0, 0.1], "size": [0.1, 0.1, 0.2]}]}|obstacles need format graspdb.world/1.1
{"format": "graspdb.world/1.1", "obstacles": [{"xyz": [0.5, 0, 0.1], "size": [100, 100, 200]}]}|obstacles[0].size[0] = 100 m is outside [0.001, 5] m
{"format": "graspdb.world/2.0"}|incompatible
CASES
  # A scan older than --max-scan-age by the stamp the caller gives it, or
  # without a stamp, is refused.
  run 2 "$grasprt" "${args[@]}" "${arm[@]}" --max-scan-age 5
  one_line_error "no capture stamp"
  run 2 "$grasprt" "${args[@]}" "${arm[@]}" --max-scan-age 5 --scan-stamp $(($(date +%s) - 100))
  one_line_error "over max_scan_age (5.00 s): scan again"
  run 2 "$grasprt" "${args[@]}" "${arm[@]}" --planner prm
  one_line_error "--planner: expects lbkpiece|rrtconnect, got 'prm'"
  run 2 "$grasprt" "${args[@]}" "${arm[@]}" --seed -4
  one_line_error "--seed: expects a whole number in [0, 4294967295]"
  python3 - s/scan.pcd nv.pcd <<'PY'
import sys
data = open(sys.argv[1], "rb").read()
head, body = data.split(b"DATA binary\n", 1)
lines = [l for l in head.split(b"\n") if not l.startswith(b"VIEWPOINT")]
open(sys.argv[2], "wb").write(b"\n".join(lines) + b"DATA binary\n" + body)
PY
  run 2 "$grasprt" pick --db "$db/pipe_tee.graspdb" --scan nv.pcd --robot "$src/models/robots/iiwa14_graspdb.urdf" -o p.json
  one_line_error "VIEWPOINT"
  [[ -e p.json ]] && fail "an error left an output file"
  ;;
slim)
  # The robot-side tool links neither assimp nor the compiler nor the simulator.
  deps=$(ldd "$grasprt") || fail "ldd failed"
  for lib in assimp graspdb_compiler graspdb_sim mujoco; do
    grep -q "$lib" <<<"$deps" && fail "grasprt links $lib: $(grep "$lib" <<<"$deps")"
  done
  grep -q graspdb_recognition <<<"$deps" && grep -q graspdb_grasping <<<"$deps" ||
    fail "grasprt does not link the runtime (recognition, grasping)?"
  ;;
*) fail "unknown case" ;;
esac
echo "ok [$case_name]"
