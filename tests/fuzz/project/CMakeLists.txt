# Standalone clang build of graspdb::schema with the libFuzzer target.
cmake_minimum_required(VERSION 3.25)
project(graspdb_fuzz LANGUAGES C CXX)
set(GRASPDB_SANITIZE OFF)
set(GRASPDB_WERROR OFF)
include(${GRASPDB_SOURCE_DIR}/cmake/GraspdbBuildFlags.cmake)
include(GNUInstallDirs)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
set(BUILD_SHARED_LIBS OFF)
# Coverage instrumentation and sanitizers for the library under test.
target_compile_options(graspdb_build_flags INTERFACE -fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer)
target_link_options(graspdb_build_flags INTERFACE -fsanitize=address,undefined)
add_subdirectory(${GRASPDB_SOURCE_DIR}/schema schema)

add_executable(fuzz_artifact_reader ${GRASPDB_SOURCE_DIR}/tests/fuzz/fuzz_artifact_reader.cc)
target_link_libraries(fuzz_artifact_reader PRIVATE graspdb::schema)
graspdb_target_defaults(fuzz_artifact_reader)
target_link_options(fuzz_artifact_reader PRIVATE -fsanitize=fuzzer)
