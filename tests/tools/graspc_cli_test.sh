#!/usr/bin/env bash
# One case of graspc's command-line contract:
#   graspc_cli_test.sh CASE GRASPC SOURCE_DIR WORK_DIR
set -u
case_name=$1 graspc=$2 src=$3 work=$4
rm -rf "$work" && mkdir -p "$work" && cd "$work" || exit 1
gripper=$src/models/grippers/parallel_jaw.json
models=$src/models/objects

tool=graspc
source "$(dirname "${BASH_SOURCE[0]}")/cli_lib.sh"
compile_box() { run 0 "$graspc" compile "$models/box.obj" --gripper "$gripper" -o "${1:-box.graspdb}" --quiet; }

case $case_name in
compile_ok)
  run 0 "$graspc" compile "$models/can_mm.stl" --units mm --gripper "$gripper" -o can.graspdb --name can
  grep -q "^can: primitives 3 (2 plane, 1 cylinder, 0 sphere)" out.txt || fail "summary: $(cat out.txt)"
  [[ -s can.graspdb ]] || fail "no artifact written"
  ls | grep -q tmp && fail "temporary file left behind: $(ls)"
  ;;
dump_stable)
  compile_box a.graspdb
  compile_box b.graspdb
  cmp -s a.graspdb b.graspdb || fail "two compiles differ"
  run 0 "$graspc" dump a.graspdb; mv out.txt dump1.txt
  run 0 "$graspc" dump a.graspdb; cmp -s out.txt dump1.txt || fail "dump is not stable"
  head -1 dump1.txt | grep -q "^graspdb 1.2$" || fail "first line: $(head -1 dump1.txt)"
  grep -q "^primitive p0 plane " dump1.txt || fail "no primitive line"
  grep -q "^grasp plane_pair/" dump1.txt || fail "no grasp line"
  ;;
dump_json)
  compile_box
  run 0 "$graspc" dump --json box.graspdb
  validate artifact_dump out.txt
  python3 - out.txt <<'PY' || fail "JSON contract"
import json, sys
j = json.load(open(sys.argv[1]))
assert j["format"] == "graspdb.artifact_dump/1.0" and j["artifact_version"] == "1.2"
assert j["meta"]["name"] == "box"
assert all(p["type"] in ("plane", "cylinder", "sphere") for p in j["primitives"])
assert len(j["grasps"]) > 0
g = j["grasps"][0]
assert len(g["X_OG"]) == 4 and all(len(r) == 4 for r in g["X_OG"]) and "score" in g and "width" in g
assert "edges" in j and "symmetries" in j
PY
  ;;
verify_ok)
  compile_box
  run 0 "$graspc" verify box.graspdb
  grep -q "valid graspdb 1.2 artifact 'box'" out.txt || fail "$(cat out.txt)"
  ;;
verify_corrupt)
  compile_box
  for f in truncated bitflip bad_magic future_major empty; do
    run 2 "$graspc" verify "$src/tests/conformance/$f.graspdb"
    one_line_error "$f.graspdb"
  done
  head -c 1000 box.graspdb >cut.graspdb
  run 2 "$graspc" verify cut.graspdb
  one_line_error "truncated"
  run 2 "$graspc" dump cut.graspdb
  one_line_error "cut.graspdb"
  ;;
diff_same)
  compile_box a.graspdb
  compile_box b.graspdb
  run 0 "$graspc" diff a.graspdb b.graspdb
  [[ -s out.txt ]] && fail "diff printed: $(cat out.txt)"
  ;;
diff_changed)
  compile_box a.graspdb
  run 0 "$graspc" compile "$models/box.obj" --gripper "$gripper" -o b.graspdb --standoff 0.08 --quiet
  run 1 "$graspc" diff a.graspdb b.graspdb
  grep -q "^~ grasp plane_pair/.*X_OPre moved 20.0000 mm" out.txt || fail "diff: $(head -5 out.txt)"
  grep -q "^+ meta param.grasp.pre_grasp_standoff 0.08" out.txt || fail "diff meta: $(grep meta out.txt)"
  ;;
diff_error)
  compile_box
  run 2 "$graspc" diff box.graspdb "$src/tests/conformance/bitflip.graspdb"
  one_line_error "checksum mismatch"
  ;;
missing_mesh)
  run 2 "$graspc" compile nothere.stl --gripper "$gripper" -o x.graspdb
  one_line_error "nothere.stl: cannot open"
  [[ -e x.graspdb ]] && fail "output written"
  ;;
empty_mesh)
  : >empty.stl
  run 2 "$graspc" compile empty.stl --gripper "$gripper" -o x.graspdb
  one_line_error "empty.stl: empty file"
  ;;
garbage_mesh)
  head -c 3000 /dev/urandom >garbage.stl
  run 2 "$graspc" compile garbage.stl --gripper "$gripper" -o x.graspdb
  one_line_error "garbage.stl"
  [[ -e x.graspdb ]] && fail "output written"
  ;;
wrong_units)
  run 2 "$graspc" compile "$models/can_mm.stl" --gripper "$gripper" -o x.graspdb
  one_line_error "wrong units?"
  ;;
malformed_gripper)
  printf '{"format": "graspdb.gripper/1.0", "name": "g", ' >g.json
  run 2 "$graspc" compile "$models/box.obj" --gripper g.json -o x.graspdb
  one_line_error "g.json: malformed gripper file"
  sed 's/"clearance"/"clearence"/' "$gripper" >typo.json
  run 2 "$graspc" compile "$models/box.obj" --gripper typo.json -o x.graspdb
  one_line_error "typo.json: gripper field 'clearence': unknown key"
  ;;
no_primitive)
  # An icosahedron subdivided and bulged into a blob: no plane, cylinder or sphere.
  python3 - <<'PY'
import math
t = (1 + 5 ** 0.5) / 2
v = [(-1, t, 0), (1, t, 0), (-1, -t, 0), (1, -t, 0), (0, -1, t), (0, 1, t), (0, -1, -t), (0, 1, -t), (t, 0, -1), (t, 0, 1), (-t, 0, -1), (-t, 0, 1)]
f = [(0,11,5),(0,5,1),(0,1,7),(0,7,10),(0,10,11),(1,5,9),(5,11,4),(11,10,2),(10,7,6),(7,1,8),(3,9,4),(3,4,2),(3,2,6),(3,6,8),(3,8,9),(4,9,5),(2,4,11),(6,2,10),(8,6,7),(9,8,1)]
for _ in range(4):
    mid = {}
    def m(a, b):
        k = (min(a, b), max(a, b))
        if k not in mid:
            mid[k] = len(v); v.append(tuple((p + q) / 2 for p, q in zip(v[a], v[b])))
        return mid[k]
    f = [g for a, b, c in f for g in ((a, m(a, b), m(c, a)), (b, m(b, c), m(a, b)), (c, m(c, a), m(b, c)), (m(a, b), m(b, c), m(c, a)))]
out = open("blob.obj", "w")
for x, y, z in v:
    n = math.sqrt(x * x + y * y + z * z)
    r = 0.04 * (1 + 0.35 * math.sin(3 * x / n) * math.sin(2 * y / n + 1) * math.cos(4 * z / n))
    out.write("v %.9f %.9f %.9f\n" % (r * x / n, r * y / n, r * z / n))
for a, b, c in f:
    out.write("f %d %d %d\n" % (a + 1, b + 1, c + 1))
PY
  run 2 "$graspc" compile blob.obj --gripper "$gripper" -o x.graspdb
  one_line_error "blob.obj: no primitive found"
  ;;
open_mesh)
  head -n -1 "$models/box.obj" >open.obj
  run 2 "$graspc" compile open.obj --gripper "$gripper" -o x.graspdb
  one_line_error "not closed"
  ;;
unwritable_output)
  run 2 "$graspc" compile "$models/box.obj" --gripper "$gripper" -o /nonexistent_dir/x.graspdb
  one_line_error "/nonexistent_dir/x.graspdb"
  ;;
keeps_old_output_on_error)
  compile_box out.graspdb
  cp out.graspdb before.graspdb
  run 2 "$graspc" compile "$models/can_mm.stl" --gripper "$gripper" -o out.graspdb
  cmp -s out.graspdb before.graspdb || fail "a failed compile changed the existing output"
  ;;
write_failure_keeps_outputs)
  # The failure comes at the very end, when the files are written.
  compile_box out.graspdb
  cp out.graspdb before.graspdb
  run 2 "$graspc" compile "$models/box.obj" --gripper "$gripper" -o out.graspdb --dump /nonexistent_dir/out.txt --seed 5
  one_line_error "/nonexistent_dir/out.txt"
  cmp -s out.graspdb before.graspdb || fail "the artifact was replaced although its dump could not be written"
  mkdir blocked.graspdb
  run 2 "$graspc" compile "$models/box.obj" --gripper "$gripper" -o blocked.graspdb
  one_line_error "blocked.graspdb: cannot rename"
  ls | grep -q "\.tmp\." && fail "temporary file left behind: $(ls)"
  ;;
bad_option)
  run 2 "$graspc" compile "$models/box.obj" --gripper "$gripper" -o x.graspdb --samples many
  one_line_error "--samples: expects a whole number, got 'many'"
  run 2 "$graspc" compile "$models/box.obj" --gripper "$gripper" -o x.graspdb --samples=10
  one_line_error "--samples: expects a whole number in [1000, 5000000]"
  run 2 "$graspc" compile "$models/box.obj" --gripper "$gripper" -o x.graspdb --units mm --scale 0.001
  one_line_error "excludes"
  run 2 "$graspc" compile "$models/box.obj" --gripper "$gripper" -o x.graspdb --frobnicate
  one_line_error "--frobnicate"
  run 2 "$graspc" compile "$models/box.obj" -o x.graspdb
  one_line_error "--gripper is required"
  run 2 "$graspc" frobnicate
  one_line_error "unknown command 'frobnicate'"
  [[ -e x.graspdb ]] && fail "a bad command line wrote an artifact"
  ;;
build_catalog)
  # The output directory and its parents are created (a fresh checkout has no out/).
  run 0 "$graspc" build "$models/catalog.json" -o new/dbs --dumps
  [[ $(wc -l <out.txt) == 5 ]] || fail "expected one summary line per model: $(cat out.txt)"
  for m in dumbbell pipe_tee pipe_elbow can box; do
    grep -q "^$m: primitives" out.txt || fail "no line for $m"
    [[ -s new/dbs/$m.graspdb && -s new/dbs/$m.graspdb.txt ]] || fail "missing outputs for $m"
  done
  # A catalogue is one result: with one model failing, none of the others
  # replaces its old artifact (it did: a mix of old and new was left).
  cp new/dbs/box.graspdb box_before.graspdb
  printf '{"format": "graspdb.catalog/1.0", "gripper": "%s", "models": [{"name": "box", "mesh": "%s", "units": "m"}, {"name": "can", "mesh": "missing.stl", "units": "mm"}]}\n' \
    "$src/models/grippers/parallel_jaw.json" "$src/models/objects/box.obj" >broken.json
  touch -d '2001-01-01' new/dbs/box.graspdb
  run 2 "$graspc" build broken.json -o new/dbs
  grep -q "1 of 2 models failed: nothing written to new/dbs" err.txt || fail "no summary of the failure: $(cat err.txt)"
  [[ $(stat -c %Y new/dbs/box.graspdb) == $(date -d '2001-01-01' +%s) ]] || fail "box.graspdb was replaced"
  cmp -s new/dbs/box.graspdb box_before.graspdb || fail "box.graspdb changed"
  ;;
shipped_inputs)
  # The files people write (gripper, catalogue, worlds) against their schemas;
  # and the check can fail: a newer major of a world file is not valid.
  validate gripper "$src"/models/grippers/*.json
  validate catalog "$models/catalog.json"
  validate world "$src"/models/worlds/*.json
  sed 's#graspdb.world/1.0#graspdb.world/2.0#' "$src/models/worlds/box_side.json" >future.json
  python3 "$(dirname "${BASH_SOURCE[0]}")/validate_json.py" world future.json >/dev/null 2>&1 &&
    fail "a graspdb.world/2.0 file passed the 1.0 schema"
  ;;
robot_meshes)
  # The shared iiwa's mesh collision links (link 6 and 7, OBJ) converted to
  # convex hulls for the runtime: deterministic, atomic, one line on errors.
  robots=$src/../shared/data/robots
  urdf=$robots/iiwa_description/urdf/iiwa14_primitive_collision.urdf
  [[ -f $urdf ]] || fail "the shared robot descriptions are missing ($robots)"
  run 0 "$graspc" robot "$urdf" --package "drake_models=$robots" -o a.collision
  grep -q "^a.collision: 2 collision mesh(es) of .* as convex hulls, [0-9]* vertices$" out.txt ||
    fail "summary: $(cat out.txt)"
  head -1 a.collision | grep -qx "graspdb.robot_collision/1.0" || fail "no format tag"
  run 0 "$graspc" robot "$urdf" --package "drake_models=$robots" -o b.collision
  cmp -s a.collision b.collision || fail "two conversions differ"
  run 2 "$graspc" robot "$urdf" -o c.collision
  one_line_error "no directory for package 'drake_models': give it with --package drake_models=DIR"
  [[ -e c.collision ]] && fail "a failed conversion left c.collision"
  run 2 "$graspc" robot "$urdf" --package "drake_models=/nonexistent" -o c.collision
  one_line_error "link_6.obj: cannot open"
  echo "<robot" >bad.urdf
  run 2 "$graspc" robot bad.urdf -o c.collision
  one_line_error "bad.urdf: not a valid URDF"
  ;;
*) fail "unknown case" ;;
esac
exit 0
