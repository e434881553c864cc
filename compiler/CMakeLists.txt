# graspdb::compiler — mesh import, sampling, model primitives and graph (with
# the runtime's detection and graph code), symmetries, grasps, pruning.
find_package(assimp REQUIRED)
find_package(CGAL REQUIRED)
find_package(fcl REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(OpenSSL REQUIRED COMPONENTS Crypto)

graspdb_add_library(graspdb_compiler EXPORT_NAME compiler SOURCES
  src/catalog.cc
  src/compile.cc
  src/distance_grid.cc
  src/grasp_pruning.cc
  src/grasp_sampling.cc
  src/gripper_file.cc
  src/mesh.cc
  src/mesh_query.cc
  src/surface_sampling.cc
  src/symmetry.cc
)
target_link_libraries(graspdb_compiler
  PUBLIC graspdb::runtime graspdb::schema
  PRIVATE assimp::assimp CGAL::CGAL fcl nlohmann_json::nlohmann_json OpenSSL::Crypto)
target_compile_definitions(graspdb_compiler PRIVATE GRASPDB_VERSION="${PROJECT_VERSION}")

add_executable(graspc tools/graspc.cc)
add_executable(graspdb::graspc ALIAS graspc)
target_link_libraries(graspc PRIVATE graspdb::compiler graspdb::report)
target_compile_definitions(graspc PRIVATE GRASPDB_VERSION="${PROJECT_VERSION}")
graspdb_target_defaults(graspc)
