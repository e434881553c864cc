# graspdb::runtime — what runs on the robot. Heavy dependencies (PCL, CGAL)
# are PRIVATE: a consumer needs only Eigen and graspdb's own headers.
find_package(PCL 1.10 REQUIRED COMPONENTS common kdtree)
find_package(CGAL REQUIRED)

add_library(graspdb_runtime
  src/database.cc
  src/point_index.cc
  src/primitive_detection.cc
  src/primitive_fit.cc
  src/primitive_graph.cc
)
add_library(graspdb::runtime ALIAS graspdb_runtime)
set_target_properties(graspdb_runtime PROPERTIES EXPORT_NAME runtime OUTPUT_NAME graspdb_runtime)
target_include_directories(graspdb_runtime PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(graspdb_runtime
  PUBLIC graspdb::schema Eigen3::Eigen
  PRIVATE CGAL::CGAL ${PCL_LIBRARIES})
target_include_directories(graspdb_runtime SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
graspdb_target_defaults(graspdb_runtime)
