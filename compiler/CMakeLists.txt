# graspdb::compiler — mesh import, sampling, model primitives and graph (with
# graspdb::primitives' detection and graph code, the same as recognition's),
# symmetries, grasps, self-collision pruning. It links no OMPL or urdfdom.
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
  PUBLIC graspdb::primitives graspdb::schema
  PRIVATE assimp::assimp CGAL::CGAL fcl nlohmann_json::nlohmann_json OpenSSL::Crypto)
target_compile_definitions(graspdb_compiler PRIVATE GRASPDB_VERSION="${PROJECT_VERSION}")
