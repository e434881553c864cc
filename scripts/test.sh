#!/usr/bin/env bash
# The whole test suite: install what is missing, build with warnings as
# errors, run ctest; then build the core libraries and their unit tests with
# AddressSanitizer + UndefinedBehaviorSanitizer and run those again.
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"
start=$SECONDS
configure "$repo/build" -DGRASPDB_WERROR=ON
build "$repo/build"
(cd "$repo/build" && ctest -j "$(nproc)" --output-on-failure --timeout 900)
echo "test.sh: main suite passed after $((SECONDS - start)) s; now the core tests under ASan + UBSan"

# -O1 -g1 (line tables only): sanitizer reports keep file and line, and the
# build, most of the suite's time on a 2-core machine, is shorter (one heavy
# file, primitive_detection.cc: 286 s at -O2 -g, 123 s at -O1 -g1, on a busy machine).
configure "$repo/build-asan" -DGRASPDB_WERROR=ON -DGRASPDB_SANITIZE=ON -DGRASPDB_BUILD_BENCHMARKS=OFF \
  "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -g1 -DNDEBUG" "-DCMAKE_C_FLAGS_RELWITHDEBINFO=-O1 -g1 -DNDEBUG"
build "$repo/build-asan" schema_test runtime_test compiler_test sim_test recognition_test grasping_test report_test
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:strict_string_checks=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
(cd "$repo/build-asan" && ctest -j "$(nproc)" --output-on-failure -L core --timeout 900)
echo "test.sh: all passed in $((SECONDS - start)) s"
