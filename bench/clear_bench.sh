#!/usr/bin/env bash
# The box-clearing benchmark (issue 5): 10 runs of 10 pipe connectors and 10
# runs of mixed piles, with the shipped arm, world and databases; each pick's
# plan is re-checked against the true meshes. Tables go to OUT/{tees,mixed}/.
#   bench/clear_bench.sh [BUILD_DIR] [OUT_DIR]
set -euo pipefail
build=${1:-build}
out=${2:-out/clear}
sim=$build/sim/graspsim
mkdir -p "$out"
"$sim" clear --objects pipe_tee:10 --runs 10 --seed 3 -o "$out/tees" 2>"$out.tees.log" || { cat "$out.tees.log"; exit 1; }
"$sim" clear --objects dumbbell:2,pipe_tee:2,pipe_elbow:2,can:2,box:2 --runs 10 --seed 5 -o "$out/mixed" \
  2>"$out.mixed.log" || { cat "$out.mixed.log"; exit 1; }
