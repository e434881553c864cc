#!/usr/bin/env bash
# One case of graspsim's command-line contract:
#   graspsim_cli_test.sh CASE GRASPSIM SOURCE_DIR WORK_DIR
set -u
case_name=$1 graspsim=$2 src=$3 work=$4
rm -rf "$work" && mkdir -p "$work" && cd "$work" || exit 1

tool=graspsim
source "$(dirname "${BASH_SOURCE[0]}")/cli_lib.sh"
case $case_name in
scene_files)
  run 0 "$graspsim" scene --objects dumbbell:2,pipe_tee:1 --seed 7 -o a
  for f in scan.pcd truth.json depth.png labels.png; do [[ -s a/$f ]] || fail "missing a/$f"; done
  head -c 200 a/scan.pcd | grep -q "^WIDTH 640" || fail "not an organized 640-wide PCD"
  head -c 200 a/scan.pcd | grep -q "^VIEWPOINT 0 0 1 0 1 0 0" || fail "VIEWPOINT is not the sensor pose"
  validate truth a/truth.json
  python3 - a/truth.json <<'PY' || fail "truth.json contract"
import json, sys
j = json.load(open(sys.argv[1]))
c = j["camera"]
assert (c["width"], c["height"], c["fx"], c["fy"]) == (640, 480, 525.0, 525.0)
assert len(c["X_WC"]) == 4 and all(len(r) == 4 for r in c["X_WC"])
assert sorted(o["model"] for o in j["objects"]) == ["dumbbell", "dumbbell", "pipe_tee"]
for o in j["objects"]:
    assert 0 <= o["visible_fraction"] <= 1 and o["visible_points"] >= 0 and len(o["X_WO"]) == 4
PY
  ;;
deterministic)
  run 0 "$graspsim" scene --objects can:2,box:2 --seed 3 -o a
  run 0 "$graspsim" scene --objects can:2,box:2 --seed 3 -o b
  for f in scan.pcd truth.json; do cmp -s a/$f b/$f || fail "$f differs between two runs"; done
  run 0 "$graspsim" scene --objects can:2,box:2 --seed 4 -o c
  cmp -s a/truth.json c/truth.json && fail "another seed gave the same scene"
  ;;
mesh_path)
  run 0 "$graspsim" scene --objects "$src/models/objects/can_mm.stl:1" --scale 0.001 --seed 1 -o m
  grep -q '"model": "can_mm"' m/truth.json || fail "a mesh path's model is its file stem: $(grep model m/truth.json)"
  ;;
unknown_model)
  run 2 "$graspsim" scene --objects teapot:3 -o x
  one_line_error "unknown model 'teapot'"
  ;;
unreadable_mesh)
  echo "not a mesh" >junk.stl
  run 2 "$graspsim" scene --objects junk.stl:1 -o x
  one_line_error "junk.stl"
  ;;
bad_counts)
  for spec in dumbbell:-1 dumbbell:0 dumbbell:abc dumbbell:1000 dumbbell; do
    run 2 "$graspsim" scene --objects "$spec" -o x
    [[ $(wc -l <err.txt) == 1 ]] || fail "$spec: $(cat err.txt)"
  done
  ;;
too_many)
  run 2 "$graspsim" scene --objects dumbbell:40,can:30 -o x
  one_line_error "at most 60"
  ;;
unwritable_output)
  run 2 "$graspsim" scene --objects can:1 -o /proc/graspdb_not_here
  one_line_error "/proc/graspdb_not_here"
  ;;
clear_tables)
  run 0 "$graspsim" clear --objects pipe_tee:2 --runs 1 --seed 3 -o c
  [[ -s c/table.md && -s c/table.json ]] || fail "no tables"
  validate clear_table c/table.json
  grep -q "^| 1 | 2 |" c/table.md || fail "table.md row: $(cat c/table.md)"
  python3 - c/table.json <<'PY' || fail "table.json contract: $(cat c/table.json)"
import json, sys
t = json.load(open(sys.argv[1]))
r = t["runs"][0]
assert set(r) >= {"run", "objects", "cleared", "picks", "trials_per_object", "selection_s", "planning_s", "colliding_plans"}
assert r["objects"] == 2 and r["picks"] and r["colliding_plans"] == 0, r
for p in r["picks"]:
    assert set(p) >= {"detections", "present", "selection_s", "planning_s", "trials"} and p["trials"] >= 1
    assert 0 <= p["detections"] <= p["present"]
assert "summary" in t and t["summary"]["runs"] == 1
# Executed in physics by default: every pick counted is an executed grasp that held.
assert t["execute"] == "physics" and r["executed"] >= len(r["picks"]) and r["grasp_successes"] == len(r["picks"])
assert {"disturbances", "lost"} <= set(r) and t["summary"]["executed"] == r["executed"]
# The arm is checked kinematically by default (--arm simulated simulates it).
assert t["arm"] == "kinematic" and r["link_contacts"] == 0 and r["tracking_tcp_max"] == 0 and r["tracking_tcp_per_pick"] == []
PY
  grep -q "execution: physics" c/table.md || fail "table.md title: $(head -1 c/table.md)"
  ;;
clear_teleport_and_errors)
  run 0 "$graspsim" clear --objects pipe_tee:2 --runs 1 --seed 3 --execute teleport --object-error 3,2 -o c
  grep -q "execution: teleport; injected errors: object poses off by 3.00 mm / 2.00 deg" c/table.md ||
    fail "table.md title: $(head -1 c/table.md)"
  python3 -c "
import json, sys
t = json.load(open('c/table.json'))
assert t['execute'] == 'teleport' and t['summary']['executed'] == 0, t['summary']
assert 'object poses' in t['errors']
" || fail "table.json in teleport mode: $(cat c/table.json)"
  ;;
clear_bad_options)
  run 2 "$graspsim" clear --objects pipe_tee:2 --runs 0 -o c
  one_line_error "--runs"
  run 2 "$graspsim" clear --objects pipe_tee:2 -o c --robot missing.urdf
  one_line_error "cannot read robot description"
  run 2 "$graspsim" clear --objects pipe_tee:2 -o c --db missing.graspdb
  one_line_error "missing.graspdb"
  run 2 "$graspsim" clear --objects pipe_tee:2 -o c --planner prm
  one_line_error "--planner"
  run 2 "$graspsim" clear --objects pipe_tee:2 -o c --execute fiat
  one_line_error "--execute: expects physics|teleport, got 'fiat'"
  run 2 "$graspsim" clear --objects pipe_tee:2 -o c --object-error 3
  one_line_error "--object-error expects MM,DEG"
  run 2 "$graspsim" clear --objects pipe_tee:2 -o c --camera-error 3,90
  one_line_error "--camera-error"
  run 2 "$graspsim" clear --objects pipe_tee:2 -o c --finger-force 0
  one_line_error "--finger-force"
  run 2 "$graspsim" clear --objects pipe_tee:2 -o c --places 9
  one_line_error "--places"
  run 2 "$graspsim" clear --objects pipe_tee:2 -o c --arm wobbly
  one_line_error "--arm: expects kinematic|simulated, got 'wobbly'"
  run 2 "$graspsim" clear --objects pipe_tee:2 -o c --arm simulated --execute teleport
  one_line_error "a simulated arm needs execution in physics"
  run 2 "$graspsim" clear --objects pipe_tee:2 -o c --arm simulated --world "$src/models/worlds/two_arms.json"
  one_line_error "the simulated arm is one arm"
  ;;
bad_option)
  run 2 "$graspsim" scene --objects can:1 -o x --noise maybe
  one_line_error "--noise: expects on|off, got 'maybe'"
  run 2 "$graspsim" scene --objects can:1 -o x --camera-height 9
  one_line_error "--camera-height"
  ;;
*) fail "unknown case" ;;
esac
exit 0
