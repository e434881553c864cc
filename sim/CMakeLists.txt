# graspdb::sim — test and benchmark worlds: physics-settled piles in a
# transport box (MuJoCo), a simulated Kinect (own CPU z-buffer), ground
# truth, picks executed in physics, the independent check of a plan and the
# box-clearing experiment (with its HTML report when graspdb::report is built).
find_package(mujoco REQUIRED)
find_package(fcl REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

graspdb_add_library(graspdb_sim EXPORT_NAME sim SOURCES
  src/depth_render.cc
  src/box_clearing.cc
  src/kinect_noise.cc
  src/motion_check.cc
  src/object_model.cc
  src/pick_execution.cc
  src/push_execution.cc
  src/physics.cc
  src/scan_io.cc
  src/scene.cc
  src/world.cc
)
target_link_libraries(graspdb_sim
  PUBLIC graspdb::compiler graspdb::grasping graspdb::recognition graspdb::io graspdb::primitives graspdb::schema
  PRIVATE mujoco::mujoco nlohmann_json::nlohmann_json fcl $<BUILD_INTERFACE:graspdb_json_detail>)
if(GRASPDB_BUILD_REPORT)
  target_sources(graspdb_sim PRIVATE src/clear_report.cc)
  target_link_libraries(graspdb_sim PUBLIC graspdb::report)
endif()
