#!/usr/bin/env bash
# One case of the HTML reports' contract, opened in a real browser where it
# matters (headless Chromium, WebGL on SwiftShader):
#   report_test.sh CASE GRASPC GRASPRT GRASPSIM SOURCE_DIR WORK_DIR
# A browser case exits 77 (ctest: skipped) only when Chromium is not installed.
set -u
case_name=$1 graspc=$(realpath "$2") grasprt=$(realpath "$3") graspsim=$(realpath "$4") src=$(realpath "$5") work=$6
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
rm -rf "$work" && mkdir -p "$work" && cd "$work" && work=$(pwd) || exit 1
tool=graspc
source "$here/cli_lib.sh" || exit 1
db=$src/databases
dbs=(--db "$db/pipe_tee.graspdb" --db "$db/can.graspdb" --db "$db/dumbbell.graspdb")

need_chromium() {
  command -v chromium >/dev/null || { echo "SKIP: chromium is not installed (scripts/setup.sh installs it)"; exit 77; }
}

# browse PAGE.html SHOT.png [#FRAGMENT]: no console output or page errors, a
# 3D canvas with both drawn and background pixels, and a screenshot of it.
browse() {
  local page=$1 shot=$2 fragment=${3:-}
  local chromium=("$src/scripts/headless_chromium.sh" --enable-logging=stderr --v=0)
  export GRASPDB_CHROMIUM_PROFILE=$work/profile
  timeout 180 "${chromium[@]}" --dump-dom "file://$page$fragment" >dom.html 2>browser.log || fail "chromium --dump-dom failed"
  # Every console line counts, except WebGL's own performance notes (the
  # readPixels of the render check stalls SwiftShader, and Chromium says so).
  grep ":CONSOLE" browser.log | grep -v "GL Driver Message (OpenGL, Performance" >console.txt
  [[ -s console.txt ]] && fail "console output: $(head -5 console.txt)"
  python3 - dom.html <<'PY' || fail "the page did not render (see $work/dom.html)"
import re, sys
head = open(sys.argv[1], encoding="utf-8").read(4000)
tag = re.search(r"<html[^>]*>", head).group(0)
attrs = dict(re.findall(r'data-([a-z-]+)="([^"]*)"', tag))
assert "errors" not in attrs, "page errors: " + attrs["errors"]
assert attrs.get("ready") == "1", tag
drawn, background, canvas = (int(attrs[k]) for k in ("rendered-pixels", "background-pixels", "canvas-pixels"))
# A scene drawn over a cleared background: neither blank nor all one colour.
assert canvas >= 400 * 300, tag
assert drawn > 0.02 * canvas, f"only {drawn} of {canvas} pixels drawn"
assert background > 0.02 * canvas, f"only {background} of {canvas} pixels are background"
print(f"{sys.argv[1]}: {drawn} of {canvas} canvas pixels drawn")
PY
  timeout 180 "${chromium[@]}" --screenshot="$shot" "file://$page$fragment" >/dev/null 2>>browser.log ||
    fail "chromium --screenshot failed"
  python3 - "$shot" <<'PY' || fail "no screenshot"
import struct, sys
data = open(sys.argv[1], "rb").read()
assert data[:8] == b"\x89PNG\r\n\x1a\n" and len(data) > 20000, len(data)
w, h = struct.unpack(">II", data[16:24])
assert (w, h) == (1400, 900), (w, h)
PY
}

pile() { "$graspsim" scene --objects pipe_tee:2,can:1,dumbbell:1 --seed 5 -o s >/dev/null || fail "graspsim scene failed"; }

case $case_name in
model_in_browser)
  need_chromium
  run 0 "$graspc" report "$db/pipe_tee.graspdb" -o "$work/model.html"
  grep -q "model report of 'pipe_tee'" out.txt || fail "summary: $(cat out.txt)"
  browse "$work/model.html" "$work/model.png"
  ;;
pick_in_browser)
  need_chromium
  pile
  run 0 "$grasprt" pick "${dbs[@]}" --scan s/scan.pcd --robot "$src/models/robots/iiwa14_graspdb.urdf" \
    --world "$src/models/worlds/box_side.json" -o pick.json --report "$work/pick.html"
  browse "$work/pick.html" "$work/pick.png"
  # The report carries what the issue asks for: every layer, drawn, and both tables.
  python3 - pick.html pick.json <<'PY' || fail "the report's layers and tables"
import json, re, sys
page = open(sys.argv[1], encoding="utf-8").read()
data = json.loads(re.search(r'<script id="graspdb-data" type="application/json">(.*?)</script>', page, re.S).group(1))
pick = json.load(open(sys.argv[2]))
view = data["views"][0]
layers = {l["name"]: l for l in view["layers"]}
for name in ["scan: background", "scan: object points", "recognised objects", "object labels",
             "grasps removed: height map or box", "chosen grasp and pre-grasp", "height map around the target",
             "TCP path", "transport box"]:
    assert layers[name]["items"], name + " is empty"
anim = layers["arm motion (animated)"]["animation"]
assert len(anim["frame_set"]) > 50 and 0 in anim["frame_set"] and 1 in anim["frame_set"], "no open and closed frames"
assert [s["name"] for s in anim["segments"]] == [s["name"] for s in pick["segments"]]
tables = {t["title"]: t for t in view["tables"]}
counts = tables["Candidate grasps by the stage that removed them"]["rows"][0]
c = pick["candidates"]
assert counts == [str(c[k]) for k in ("total", "from_below", "height_map", "ik", "planning", "not_evaluated")], counts
# Every candidate is in exactly one stage layer.
stage_total = sum(l.get("count", 0) for n, l in layers.items() if n.startswith("grasps "))
assert stage_total + 1 == c["total"], (stage_total, c["total"])
assert "Stage timings (ms)" in tables
PY
  ;;
clear_in_browser)
  need_chromium
  tool=graspsim
  run 0 "$graspsim" clear --objects pipe_tee:2,can:1 --runs 1 --seed 5 --execute teleport -o c \
    --report "$work/clear.html" --quiet
  [[ -s err.txt ]] && fail "--quiet, yet stderr: $(cat err.txt)"
  grep -qF "Runs (Table 1 of the paper)" clear.html || fail "no run table"
  python3 - clear.html <<'PY' || fail "views"
import json, re, sys
page = open(sys.argv[1], encoding="utf-8").read()
data = json.loads(re.search(r'<script id="graspdb-data" type="application/json">(.*?)</script>', page, re.S).group(1))
attempts = [t for t in data["tables"] if t["title"].startswith("Attempts")][0]["rows"]
assert len(data["views"]) == len(attempts) >= 3, (len(data["views"]), len(attempts))
assert all(v["name"].startswith("run 1 · attempt ") for v in data["views"])
PY
  browse "$work/clear.html" "$work/clear.png"
  # Another view than the first, opened as a user switching to it would.
  browse "$work/clear.html" "$work/clear_last.png" "#view=last"
  grep -q 'data-view="[1-9]' dom.html || fail "#view=last did not open the last view"
  ;;
deterministic)
  pile
  for i in 1 2; do
    "$grasprt" pick "${dbs[@]}" --scan s/scan.pcd --robot "$src/models/robots/iiwa14_graspdb.urdf" \
      -o pick$i.json --report pick$i.html >/dev/null || fail "pick $i"
    "$graspc" report "$db/can.graspdb" -o model$i.html >/dev/null || fail "report $i"
  done
  # Identical but for the measured times.
  python3 - pick1.html pick2.html <<'PY' || fail "two picks of the same scan gave different reports"
import re, sys
timings = re.compile(r'"rows":\[\[[^]]*\]\],"title":"Stage timings \(ms\)"')
a, b = (timings.sub("TIMINGS", open(f, encoding="utf-8").read()) for f in sys.argv[1:])
assert a.count("TIMINGS") == 1 and a == b
PY
  cmp -s model1.html model2.html || fail "two model reports differ"
  ;;
bad_artifact)
  head -c 3000 "$db/can.graspdb" >truncated.graspdb
  run 2 "$graspc" report truncated.graspdb -o r.html
  one_line_error "truncated.graspdb"
  [[ -e r.html ]] && fail "a report was written for a bad artifact"
  run 2 "$graspc" report "$db/can.graspdb"
  one_line_error "--output is required"
  ;;
unwritable)
  run 2 "$graspc" report "$db/can.graspdb" -o /proc/graspdb/r.html
  one_line_error "/proc/graspdb"
  # A failed run leaves an existing report as it was.
  echo keep >old.html
  head -c 3000 "$db/can.graspdb" >bad.graspdb
  run 2 "$graspc" report bad.graspdb -o old.html
  [[ $(cat old.html) == keep ]] || fail "a failed run changed the existing report"
  # A directory in the way: refused, its contents kept, no temporary file left.
  mkdir existing && echo x >existing/inside
  run 2 "$graspc" report "$db/can.graspdb" -o existing
  one_line_error "existing"
  [[ $(cat existing/inside) == x ]] || fail "the directory's contents changed"
  ls -A | grep -q "\.tmp\." && fail "temporary files left: $(ls -A)"
  # grasprt: a bad --report path writes neither the report nor pick.json.
  tool=grasprt
  pile
  run 2 "$grasprt" pick "${dbs[@]}" --scan s/scan.pcd --robot "$src/models/robots/iiwa14_graspdb.urdf" \
    -o pick.json --report /proc/graspdb/pick.html
  one_line_error "/proc/graspdb"
  [[ -e pick.json ]] && fail "pick.json written although the report could not be"
  ;;
progress_on_terminal_only)
  printf '{"format": "graspdb-catalog/1", "gripper": "%s", "models": [{"name": "can", "mesh": "%s", "units": "mm"}, {"name": "box", "mesh": "%s", "units": "m"}]}\n' \
    "$src/models/grippers/parallel_jaw.json" "$src/models/objects/can_mm.stl" "$src/models/objects/box.obj" >catalog.json
  # Not a terminal (a CI log): no progress line.
  run 0 "$graspc" build catalog.json -o quiet_dir
  grep -q $'\r' err.txt && fail "progress written to a non-terminal: $(cat -v err.txt)"
  # A terminal (script(1) gives one): progress with count, elapsed and estimate.
  # (CI unset: the test runs inside CI, which usually sets it.)
  env -u CI script -qec "'$graspc' build catalog.json -o tty_dir" /dev/null >tty.txt 2>&1 || fail "build under script failed"
  grep -qa "graspc build  1/2 .* elapsed, about .* left · box" tty.txt || fail "no progress on a terminal: $(cat -v tty.txt)"
  # --quiet and CI silence it even on a terminal.
  env -u CI script -qec "'$graspc' build catalog.json -o q_dir --quiet" /dev/null >q.txt 2>&1 || fail "--quiet build failed"
  grep -qa "elapsed" q.txt && fail "--quiet still shows progress: $(cat -v q.txt)"
  CI=true script -qec "'$graspc' build catalog.json -o ci_dir" /dev/null >ci.txt 2>&1 || fail "CI build failed"
  grep -qa "elapsed" ci.txt && fail "CI=true still shows progress: $(cat -v ci.txt)"
  ;;
*)
  fail "unknown case"
  ;;
esac
echo "PASS [$case_name]"
