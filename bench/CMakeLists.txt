# Benchmarks (not part of ctest): see docs/BENCHMARKS.md for how to run them.
find_package(benchmark REQUIRED)

add_executable(compile_bench compile_bench.cc)
target_link_libraries(compile_bench PRIVATE graspdb::compiler)
target_include_directories(compile_bench PRIVATE ${PROJECT_SOURCE_DIR}/models)
target_compile_definitions(compile_bench PRIVATE GRASPDB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
graspdb_target_defaults(compile_bench)

add_executable(artifact_load_bench artifact_load_bench.cc)
target_link_libraries(artifact_load_bench PRIVATE graspdb::compiler benchmark::benchmark)
target_compile_definitions(artifact_load_bench PRIVATE GRASPDB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
graspdb_target_defaults(artifact_load_bench)

add_executable(scene_bench scene_bench.cc)
target_link_libraries(scene_bench PRIVATE graspdb::sim)
target_compile_definitions(scene_bench PRIVATE GRASPDB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
graspdb_target_defaults(scene_bench)

add_executable(recognition_bench recognition_bench.cc ppf_peer.cc)
target_link_libraries(recognition_bench PRIVATE graspdb::report graspdb::sim graspdb::runtime)
target_compile_definitions(recognition_bench PRIVATE GRASPDB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
graspdb_target_defaults(recognition_bench)
# The peer, OpenCV's surface_matching (libopencv-contrib-dev). Debian ships
# no CMake package for it without the whole of libopencv-dev: find it by hand.
find_path(OPENCV_INCLUDE_DIR opencv2/surface_matching.hpp PATH_SUFFIXES opencv4 REQUIRED)
find_library(OPENCV_SURFACE_MATCHING_LIBRARY opencv_surface_matching REQUIRED)
find_library(OPENCV_CORE_LIBRARY opencv_core REQUIRED)
target_include_directories(recognition_bench SYSTEM PRIVATE ${OPENCV_INCLUDE_DIR})
target_link_libraries(recognition_bench PRIVATE ${OPENCV_SURFACE_MATCHING_LIBRARY} ${OPENCV_CORE_LIBRARY})

# Real scans of ../shared/data: PCL reads the mOSD labels the runtime ignores.
find_package(PCL 1.13 REQUIRED COMPONENTS common io)
add_executable(real_scans_bench real_scans_bench.cc)
target_link_libraries(real_scans_bench PRIVATE graspdb::runtime graspdb::io ${PCL_LIBRARIES})
target_include_directories(real_scans_bench SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_compile_definitions(real_scans_bench PRIVATE GRASPDB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
graspdb_target_defaults(real_scans_bench)

# Recognition time against catalogue size (variants compiled at run time).
add_executable(catalog_bench catalog_bench.cc)
target_link_libraries(catalog_bench PRIVATE graspdb::sim graspdb::compiler graspdb::runtime)
target_compile_definitions(catalog_bench PRIVATE GRASPDB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
graspdb_target_defaults(catalog_bench)

# Grasp selection, reach planning (LBKPIECE1 beside RRTConnect) and IK beside
# KDL's ChainIkSolverPos_LMA (liborocos-kdl-dev).
find_package(orocos_kdl REQUIRED)
add_executable(grasp_bench grasp_bench.cc)
target_link_libraries(grasp_bench PRIVATE graspdb::report graspdb::sim graspdb::runtime ${orocos_kdl_LIBRARIES})
target_include_directories(grasp_bench SYSTEM PRIVATE ${orocos_kdl_INCLUDE_DIRS})
target_compile_definitions(grasp_bench PRIVATE GRASPDB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
graspdb_target_defaults(grasp_bench)

add_executable(pick_physics_bench pick_physics_bench.cc)
target_link_libraries(pick_physics_bench PRIVATE graspdb::sim graspdb::runtime)
target_compile_definitions(pick_physics_bench PRIVATE GRASPDB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
graspdb_target_defaults(pick_physics_bench)
