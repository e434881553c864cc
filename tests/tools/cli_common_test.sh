#!/usr/bin/env bash
# What every tool's command line does the same way (apps/cli.h):
#   cli_common_test.sh CASE GRASPC GRASPRT GRASPSIM SOURCE_DIR WORK_DIR
set -u
case_name=$1 graspc=$2 grasprt=$3 graspsim=$4 src=$5 work=$6
rm -rf "$work" && mkdir -p "$work" && cd "$work" || exit 1
tool=graspc
source "$(dirname "${BASH_SOURCE[0]}")/cli_lib.sh"
declare -A commands=([graspc]="compile build dump diff verify report" [grasprt]="detect primitives pick"
                     [graspsim]="scene clear")
declare -A paths=([graspc]=$graspc [grasprt]=$grasprt [graspsim]=$graspsim)

case $case_name in
help_everywhere)
  # Every subcommand: --help on stdout, exit 0, its options with a type, the
  # defaults shown, and the exit codes under it.
  for t in graspc grasprt graspsim; do
    run 0 "${paths[$t]}" --help
    mv out.txt top.txt
    for c in ${commands[$t]}; do
      grep -q "^  $c " top.txt || fail "$t --help does not list $c"
      run 0 "${paths[$t]}" "$c" --help
      grep -q "^Usage: $t $c" out.txt || fail "$t $c --help: $(head -2 out.txt)"
      grep -q "^Exit status: " out.txt || fail "$t $c --help names no exit codes"
      grep -q -- "-h,--help" out.txt || fail "$t $c --help lists no options"
      [[ -s err.txt ]] && fail "$t $c --help wrote to stderr: $(cat err.txt)"
    done
  done
  run 0 "$grasprt" detect --help
  grep -q -- "--deadline-ms FLOAT:\[0, 3.6e+06\] ms=0" out.txt || fail "no unit and default: $(grep deadline out.txt)"
  run 0 "$graspsim" scene --help
  grep -q -- "--camera-height FLOAT:\[0.5, 3\] m=1" out.txt || fail "no unit and default: $(grep camera out.txt)"
  ;;
version_everywhere)
  for t in graspc grasprt graspsim; do
    run 0 "${paths[$t]}" --version
    grep -q "^$t [0-9]\+\.[0-9]\+\.[0-9]\+" out.txt || fail "$t --version: $(cat out.txt)"
  done
  ;;
key_value_form)
  # --key=value and --key value are the same command line.
  run 0 "$graspsim" scene --objects=can:1 --seed=3 --noise=off --output=a
  run 0 "$graspsim" scene --objects can:1 --seed 3 --noise off -o b
  cmp -s a/truth.json b/truth.json || fail "--key=value and --key value gave different scenes"
  ;;
bad_value_names_the_option)
  # A bad value: one line naming the option and the value, exit 2, for every kind of value.
  tool=graspsim
  run 2 "$graspsim" scene --objects can:1 -o x --seed 1.5
  one_line_error "--seed: expects a whole number, got '1.5'"
  run 2 "$graspsim" clear --objects can:1 -o x --runs=1001
  one_line_error "--runs: expects a whole number in [1, 1000], got '1001'"
  tool=graspc
  run 2 "$graspc" diff a.graspdb
  one_line_error "ARTIFACTS"
  run 2 "$graspc" diff --tolerance=-1 a.graspdb b.graspdb
  one_line_error "--tolerance"
  ;;
*) fail "unknown case" ;;
esac
echo "ok [$case_name]"
