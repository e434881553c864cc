# libFuzzer target for the artifact reader. libFuzzer needs clang while the
# project builds with g++, so the fuzzer is a separate clang build of
# graspdb::schema (ExternalProject), run for a bounded time by ctest.
find_program(GRASPDB_CLANGXX NAMES clang++ clang++-14)
find_program(GRASPDB_CLANG NAMES clang clang-14)
if(NOT GRASPDB_CLANGXX OR NOT GRASPDB_CLANG)
  message(FATAL_ERROR "clang is needed for the libFuzzer target: run scripts/setup.sh")
endif()
set(GRASPDB_FUZZ_SECONDS 30 CACHE STRING "How long ctest runs the artifact fuzzer")

include(ExternalProject)
ExternalProject_Add(schema_fuzzer_build
  SOURCE_DIR ${CMAKE_CURRENT_SOURCE_DIR}/project
  BINARY_DIR ${CMAKE_CURRENT_BINARY_DIR}/build
  CMAKE_ARGS -DCMAKE_C_COMPILER=${GRASPDB_CLANG} -DCMAKE_CXX_COMPILER=${GRASPDB_CLANGXX}
             -DCMAKE_BUILD_TYPE=RelWithDebInfo -DGRASPDB_SOURCE_DIR=${PROJECT_SOURCE_DIR}
  CMAKE_GENERATOR ${CMAKE_GENERATOR}
  INSTALL_COMMAND ""
  BUILD_ALWAYS ON
  USES_TERMINAL_BUILD OFF)

add_test(NAME schema_fuzz
  COMMAND ${CMAKE_COMMAND} -DFUZZER=${CMAKE_CURRENT_BINARY_DIR}/build/fuzz_artifact_reader
          -DSEEDS=${PROJECT_SOURCE_DIR}/tests/conformance -DWORK=${CMAKE_CURRENT_BINARY_DIR}/corpus
          -DSECONDS=${GRASPDB_FUZZ_SECONDS} -P ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzzer.cmake)
# COST: the longest tests start first, so a cold ctest -j (no timings from
# an earlier run) does not end waiting for one of them.
set_tests_properties(schema_fuzz PROPERTIES LABELS integration TIMEOUT 600 COST 30)
