#!/usr/bin/env bash
# The box-clearing benchmark (issues 5 and 7): 10 runs of 10 pipe connectors
# and 10 runs of mixed piles, every pick executed in physics with the
# shipped arm, world and databases (each plan re-checked against the true
# meshes first); then the same piles with injected errors: object poses off
# by 3 mm / 2 deg, and the camera pose X_WC off by 5 mm / 0.5 deg. The tees
# and the mixed piles run side by side (two cores). Tables go to
# OUT/<case>/table.{md,json}, a summary line per case to stdout. On a
# terminal (and not with CI set or --quiet), a progress line on stderr counts
# the runs finished over all cases, with the time elapsed and an estimate.
#   bench/clear_bench.sh [--quiet] [BUILD_DIR] [OUT_DIR] [RUNS] [ERROR_RUNS]
set -euo pipefail
quiet=0
[[ ${1:-} == --quiet ]] && { quiet=1; shift; }
build=${1:-build}
out=${2:-out/clear}
runs=${3:-10}
error_runs=${4:-$runs}
sim=$build/bin/graspsim
mkdir -p "$out"
clear() {  # clear NAME OBJECTS SEED RUNS [options...]
  local name=$1 objects=$2 seed=$3 n=$4; shift 4
  local start=$SECONDS
  "$sim" clear --objects "$objects" --runs "$n" --seed "$seed" -o "$out/$name" "$@" >/dev/null 2>"$out/$name.log" ||
    { tail -5 "$out/$name.log"; return 1; }
  [[ -t 2 && $quiet == 0 ]] && printf '\r\033[K' >&2  # under the progress line
  echo "$name: $((SECONDS - start)) s: $(tail -1 "$out/$name/table.md")"
}
stream() {  # stream NAME OBJECTS SEED
  clear "$1" "$2" "$3" "$runs"
  clear "$1_object_error" "$2" "$3" "$error_runs" --object-error 3,2
  clear "$1_camera_error" "$2" "$3" "$error_runs" --camera-error 5,0.5
}
# Progress: every case's log gets a line "run K/N: ..." when a run ends.
progress() {
  local total=$((2 * (runs + 2 * error_runs))) start=$SECONDS done elapsed left
  while sleep 2; do
    done=$(cat "$out"/*.log 2>/dev/null | grep -c "^graspsim: run [0-9]*/[0-9]*: " || true)
    elapsed=$((SECONDS - start))
    left=""
    ((done > 0 && done < total)) && left=", about $((elapsed * (total - done) / done)) s left"
    printf '\r\033[Kclear_bench  %d/%d runs  %d s elapsed%s' "$done" "$total" "$elapsed" "$left" >&2
  done
}
rm -f "$out"/*.log
monitor=""
if [[ -t 2 && $quiet == 0 && ( -z ${CI:-} || ${CI:-} == 0 || ${CI:-} == false ) ]]; then
  progress &
  monitor=$!
  trap 'kill "$monitor" 2>/dev/null; printf "\r\033[K" >&2' EXIT
fi
stream tees pipe_tee:10 3 &
tees=$!
stream mixed dumbbell:2,pipe_tee:2,pipe_elbow:2,can:2,box:2 5
wait "$tees"
