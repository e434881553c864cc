# graspdb::sim — test and benchmark worlds: physics-settled piles in a
# transport box (MuJoCo), a simulated Kinect (own CPU z-buffer), ground truth.
find_package(mujoco REQUIRED)
find_package(PNG REQUIRED)
find_package(fcl REQUIRED)
find_package(PCL 1.10 REQUIRED COMPONENTS common io)
find_package(nlohmann_json 3 REQUIRED)

graspdb_add_library(graspdb_sim EXPORT_NAME sim SOURCES
  src/depth_render.cc
  src/box_clearing.cc
  src/clear_report.cc
  src/kinect_noise.cc
  src/motion_check.cc
  src/object_model.cc
  src/pick_execution.cc
  src/physics.cc
  src/scan_io.cc
  src/scene.cc
  src/world.cc
)
target_link_libraries(graspdb_sim
  PUBLIC graspdb::compiler graspdb::report graspdb::runtime graspdb::schema
  PRIVATE mujoco::mujoco PNG::PNG ${PCL_LIBRARIES} nlohmann_json::nlohmann_json fcl)
target_include_directories(graspdb_sim SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})

add_executable(graspsim tools/graspsim.cc)
target_link_libraries(graspsim PRIVATE graspdb::sim)
target_compile_definitions(graspsim PRIVATE GRASPDB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
graspdb_target_defaults(graspsim)
