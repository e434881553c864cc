#!/usr/bin/env bash
# The whole test suite, in four stages (their times: docs/BENCHMARKS.md "CI").
# Each test runs once, where it shows most:
#  1. the main build, warnings as errors: the integration tests (databases,
#     layering, packaging, fuzzing), the concurrency test, the determinism
#     tests (picks planned with OMPL to the end, each tool's output files:
#     7-50 s each under ASan) and the costly pick tests (label costly: a
#     clearing run, exact sweeps, the reports in a browser); the benchmarks
#     are compiled there without optimisation, to check that they build
#     (none is run);
#  2. the libraries, tools and tests again under AddressSanitizer +
#     UndefinedBehaviorSanitizer: the unit tests (label core), the pick tests
#     (grasping) and the command-line tests (tools, browser included);
#  3. the runtime and the concurrency test under ThreadSanitizer: 8 threads
#     of 20 whole picks sharing one database, equal to the same picks on one
#     thread (scenes from stage 1's graspsim);
#  4. the robot-only build (no simulator, no reports: it needs neither
#     MuJoCo, Node.js nor Chromium), its Debian package installed, and the
#     consumer project in tests/cmake_export/ built and run against it.
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"
start=$SECONDS
stage() { echo "test.sh: $* ($((SECONDS - start)) s)"; }

# Line tables only (-g1): backtraces keep file and line, and the build, most
# of the suite's time on two cores, is shorter (the heaviest file, PCL's ICP
# in recognition/src/icp_refinement.cc: 102 s at -O2 -g, 71 s at -O2 -g1).
lines_only=("-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O2 -g1 -DNDEBUG" "-DCMAKE_C_FLAGS_RELWITHDEBINFO=-O2 -g1 -DNDEBUG")
configure "$repo/build" -DGRASPDB_WERROR=ON -DGRASPDB_BUILD_UNIT_TESTS=OFF -DGRASPDB_BENCHMARKS_COMPILE_CHECK=ON \
  "${lines_only[@]}"
build "$repo/build"
stage "main build done"
(cd "$repo/build" && ctest -j "$(nproc)" --output-on-failure --timeout 900 -L "integration|concurrency|determinism|costly")
stage "main suite passed; now the unit, pick and command-line tests under ASan + UBSan"

# -O1 -g1: sanitizer reports keep file and line, and the build is shorter.
configure "$repo/build-asan" -DGRASPDB_WERROR=ON -DGRASPDB_SANITIZE=ON -DGRASPDB_BUILD_BENCHMARKS=OFF \
  "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -g1 -DNDEBUG" "-DCMAKE_C_FLAGS_RELWITHDEBINFO=-O1 -g1 -DNDEBUG"
build "$repo/build-asan" schema_test primitives_test compiler_test grasping_test io_test recognition_test \
  recognition_scene_test sim_test report_test pick_test graspc grasprt graspsim
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:strict_string_checks=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
(cd "$repo/build-asan" && ctest -j "$(nproc)" --output-on-failure -L "core|grasping|tools" -LE "determinism|costly" --timeout 900)
stage "ASan + UBSan passed; now the concurrency test under TSan"

configure "$repo/build-tsan" -DGRASPDB_WERROR=ON -DGRASPDB_SANITIZE_THREAD=ON -DGRASPDB_BUILD_SIM=OFF \
  -DGRASPDB_BUILD_REPORT=OFF -DGRASPDB_BUILD_APPS=OFF -DGRASPDB_BUILD_BENCHMARKS=OFF -DGRASPDB_BUILD_UNIT_TESTS=OFF \
  -DCMAKE_DISABLE_FIND_PACKAGE_mujoco=ON "-DGRASPDB_SCENE_TOOL=$repo/build/bin/graspsim" \
  "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -g1 -DNDEBUG" "-DCMAKE_C_FLAGS_RELWITHDEBINFO=-O1 -g1 -DNDEBUG"
# Also for the build: gtest_discover_tests runs the test binary.
export TSAN_OPTIONS="halt_on_error=1:second_deadlock_stack=1:suppressions=$repo/tests/concurrency/tsan.supp"
build "$repo/build-tsan" concurrency_test
(cd "$repo/build-tsan" && ctest --output-on-failure -L concurrency --timeout 1200)
stage "TSan passed; now the robot-only package"

# The same compile flags as the main build, so ccache serves its objects.
configure "$repo/build-robot" -DGRASPDB_WERROR=ON "${lines_only[@]}" -DGRASPDB_BUILD_SIM=OFF \
  -DGRASPDB_BUILD_REPORT=OFF -DGRASPDB_BUILD_TESTS=OFF -DGRASPDB_BUILD_BENCHMARKS=OFF \
  -DCMAKE_DISABLE_FIND_PACKAGE_mujoco=ON -DCMAKE_INSTALL_PREFIX=/usr
build "$repo/build-robot"
bash "$repo/tests/integration/deb_test.sh" "$repo/build-robot" "$repo" "$repo/build-robot/deb_test"
stage "all passed"
