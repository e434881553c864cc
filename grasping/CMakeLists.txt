# graspdb::grasping — from recognised objects to a timed plan: the height
# map, grasp candidates and their pruning stages, exact collision checks
# (FCL), the robot model (urdfdom), IK, reach, lift and carry planning (OMPL)
# and time parameterisation, behind one call, Pick.
find_package(fcl REQUIRED)
find_package(urdfdom REQUIRED)
# urdfdom reports through console_bridge, which has no CMake package on Debian.
find_library(CONSOLE_BRIDGE_LIBRARY console_bridge REQUIRED)
find_package(ompl REQUIRED)
# OMPL 1.5 has no imported target: graspdb wraps it (exported with graspdb,
# so a static consumer links it too).
if(NOT TARGET graspdb_ompl)
  add_library(graspdb_ompl INTERFACE)
  target_include_directories(graspdb_ompl SYSTEM INTERFACE ${OMPL_INCLUDE_DIRS})
  target_link_libraries(graspdb_ompl INTERFACE ${OMPL_LIBRARIES})
endif()

graspdb_add_library(graspdb_grasping EXPORT_NAME grasping SOURCES
  src/collision_world.cc
  src/height_map.cc
  src/inverse_kinematics.cc
  src/pick.cc
  src/pick_diagnosis.cc
  src/push.cc
  src/reach_planning.cc
  src/robot_collision_file.cc
  src/robot_model.cc
  src/trajectory.cc
)
target_link_libraries(graspdb_grasping
  PUBLIC graspdb::recognition graspdb::primitives graspdb::schema Eigen3::Eigen
  PRIVATE graspdb_ompl fcl urdfdom::urdfdom_model ${CONSOLE_BRIDGE_LIBRARY})
