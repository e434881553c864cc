# graspdb::runtime — what runs on the robot. Heavy dependencies (PCL, CGAL)
# are PRIVATE: a consumer needs only Eigen and graspdb's own headers.
find_package(PCL 1.10 REQUIRED COMPONENTS common kdtree search io features filters registration)
find_package(nlohmann_json 3 REQUIRED)
find_package(CGAL REQUIRED)

graspdb_add_library(graspdb_runtime EXPORT_NAME runtime SOURCES
  src/database.cc
  src/icp_refinement.cc
  src/model_matching.cc
  src/point_index.cc
  src/preprocess.cc
  src/primitive_detection.cc
  src/primitive_fit.cc
  src/primitive_graph.cc
  src/recognition.cc
  src/scan.cc
)
target_link_libraries(graspdb_runtime
  PUBLIC graspdb::schema Eigen3::Eigen
  PRIVATE CGAL::CGAL ${PCL_LIBRARIES})
target_include_directories(graspdb_runtime SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})

add_executable(grasprt tools/grasprt.cc)
# graspdb_report is defined later (report/), so by its target name, not its alias.
target_link_libraries(grasprt PRIVATE graspdb::runtime graspdb_report nlohmann_json::nlohmann_json)
graspdb_target_defaults(grasprt)

# PCL's ICP instantiates Eigen::umeyama on float matrices, where g++ 12 warns
# about a vector load it cannot prove in bounds, and Eigen's
# Levenberg-Marquardt, where it sees a use after free that is not there
# (both known false positives).
set_source_files_properties(src/icp_refinement.cc PROPERTIES COMPILE_OPTIONS "-Wno-array-bounds;-Wno-use-after-free")

# The files that run PCL's k-d tree searches instantiate PCL's templates
# themselves, on point types of their own, without OpenMP (src/pcl_points.h).
set_source_files_properties(src/point_index.cc src/preprocess.cc src/icp_refinement.cc
  PROPERTIES COMPILE_DEFINITIONS PCL_NO_PRECOMPILE)

# Our calls bind to our own OpenMP-free instantiations of FLANN's search
# functions (src/pcl_points.h), even in a program that loads PCL first.
target_link_options(graspdb_runtime PRIVATE -Wl,-Bsymbolic-functions)

# Grasping: robot descriptions (urdfdom), reach planning (OMPL 1.5, which has
# no imported target, so it is wrapped here).
find_package(urdfdom REQUIRED)
find_package(ompl REQUIRED)
if(NOT TARGET graspdb_ompl)
  add_library(graspdb_ompl INTERFACE)
  target_include_directories(graspdb_ompl SYSTEM INTERFACE ${OMPL_INCLUDE_DIRS})
  target_link_libraries(graspdb_ompl INTERFACE ${OMPL_LIBRARIES})
endif()
target_sources(graspdb_runtime PRIVATE
  src/collision_world.cc
  src/height_map.cc
  src/inverse_kinematics.cc
  src/pick.cc
  src/pick_world.cc
  src/reach_planning.cc
  src/robot_model.cc
)
# urdfdom reports through console_bridge, which has no CMake package on Debian.
find_library(CONSOLE_BRIDGE_LIBRARY console_bridge REQUIRED)
# FCL: exact primitive distances where the robot's bounding spheres meet.
find_package(fcl REQUIRED)
target_link_libraries(graspdb_runtime PRIVATE graspdb_ompl urdfdom::urdfdom_model ${CONSOLE_BRIDGE_LIBRARY}
                                              nlohmann_json::nlohmann_json fcl)
