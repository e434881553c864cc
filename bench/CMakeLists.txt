# Benchmarks (not part of ctest): see docs/BENCHMARKS.md for how to run them.
find_package(benchmark REQUIRED)
# The PCD files of ../shared/data: PCL reads the mOSD labels the runtime
# ignores. PCL's GlobalHypothesesVerification is recognition_bench's peer of
# our acceptance (recognition).
find_package(PCL 1.13 REQUIRED COMPONENTS common io recognition)
# Peers: OpenCV's surface_matching (PPF, libopencv-contrib-dev, which Debian
# ships without a CMake package unless the whole of libopencv-dev comes too)
# and KDL's ChainIkSolverPos_LMA (liborocos-kdl-dev).
find_path(OPENCV_INCLUDE_DIR opencv2/surface_matching.hpp PATH_SUFFIXES opencv4 REQUIRED)
find_library(OPENCV_SURFACE_MATCHING_LIBRARY opencv_surface_matching REQUIRED)
find_library(OPENCV_CORE_LIBRARY opencv_core REQUIRED)
find_package(orocos_kdl REQUIRED)

# CI compiles the benchmarks to check that they build, and runs none of
# them: without optimisation they compile in about 70 % of the time. Their
# timings then mean nothing; never measure with it on.
option(GRASPDB_BENCHMARKS_COMPILE_CHECK "Compile the benchmarks without optimisation (CI: they build, none is run)" OFF)

# graspdb_add_benchmark(<name> SOURCES ... LIBRARIES ... [INCLUDES ...])
function(graspdb_add_benchmark name)
  cmake_parse_arguments(PARSE_ARGV 1 ARG "" "" "SOURCES;LIBRARIES;INCLUDES")
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBRARIES})
  target_include_directories(${name} SYSTEM PRIVATE ${ARG_INCLUDES})
  target_compile_definitions(${name} PRIVATE GRASPDB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  graspdb_target_defaults(${name})
  if(GRASPDB_BENCHMARKS_COMPILE_CHECK)
    target_compile_options(${name} PRIVATE -O0 -g0)
  endif()
endfunction()

graspdb_add_benchmark(compile_bench SOURCES compile_bench.cc LIBRARIES graspdb::compiler
                      INCLUDES ${PROJECT_SOURCE_DIR}/models)
graspdb_add_benchmark(artifact_load_bench SOURCES artifact_load_bench.cc
                      LIBRARIES graspdb::compiler benchmark::benchmark)
graspdb_add_benchmark(scene_bench SOURCES scene_bench.cc LIBRARIES graspdb::sim)
graspdb_add_benchmark(recognition_bench SOURCES recognition_bench.cc ppf_peer.cc ghv_peer.cc
                      LIBRARIES graspdb::report graspdb::sim graspdb::compiler graspdb::runtime ${OPENCV_SURFACE_MATCHING_LIBRARY}
                                ${OPENCV_CORE_LIBRARY} ${PCL_LIBRARIES}
                      INCLUDES ${OPENCV_INCLUDE_DIR} ${PCL_INCLUDE_DIRS})
graspdb_add_benchmark(real_scans_bench SOURCES real_scans_bench.cc
                      LIBRARIES graspdb::runtime graspdb::io ${PCL_LIBRARIES} INCLUDES ${PCL_INCLUDE_DIRS})
# Recognition time against catalogue size (variants compiled at run time).
graspdb_add_benchmark(catalog_bench SOURCES catalog_bench.cc
                      LIBRARIES graspdb::sim graspdb::compiler graspdb::runtime)
# Grasp selection, reach planning (LBKPIECE1 beside RRTConnect) and IK beside KDL.
graspdb_add_benchmark(grasp_bench SOURCES grasp_bench.cc
                      LIBRARIES graspdb::report graspdb::sim graspdb::runtime ${orocos_kdl_LIBRARIES}
                      INCLUDES ${orocos_kdl_INCLUDE_DIRS})
graspdb_add_benchmark(pick_physics_bench SOURCES pick_physics_bench.cc LIBRARIES graspdb::sim graspdb::runtime)
# Whole picks on several threads sharing one database (issue 15): results
# against one thread, time per pick, throughput.
graspdb_add_benchmark(concurrency_bench SOURCES concurrency_bench.cc LIBRARIES graspdb::sim graspdb::runtime)
# A whole pick's latency by stage, with 1-50 artifacts (issue 16); --compare
# puts another build's figures beside this one's.
find_package(nlohmann_json 3 REQUIRED)
graspdb_add_benchmark(pick_latency_bench SOURCES pick_latency_bench.cc
                      LIBRARIES graspdb::report graspdb::sim graspdb::compiler graspdb::runtime nlohmann_json::nlohmann_json)
# Deadlines from 10 ms to 2 s on 50 simulated piles: how late each pick returns.
graspdb_add_benchmark(deadline_bench SOURCES deadline_bench.cc LIBRARIES graspdb::sim graspdb::runtime)
# The camera's pose corrected from the box on simulated piles: the error
# left after the check for injected errors, outcomes, time per scan.
graspdb_add_benchmark(camera_correction_bench SOURCES camera_correction_bench.cc LIBRARIES graspdb::sim)
