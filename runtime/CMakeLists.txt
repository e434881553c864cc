# graspdb::runtime — what runs on the robot. Heavy dependencies (PCL, CGAL)
# are PRIVATE: a consumer needs only Eigen and graspdb's own headers.
find_package(PCL 1.10 REQUIRED COMPONENTS common kdtree)
find_package(CGAL REQUIRED)

graspdb_add_library(graspdb_runtime EXPORT_NAME runtime SOURCES
  src/database.cc
  src/point_index.cc
  src/primitive_detection.cc
  src/primitive_fit.cc
  src/primitive_graph.cc
)
target_link_libraries(graspdb_runtime
  PUBLIC graspdb::schema Eigen3::Eigen
  PRIVATE CGAL::CGAL ${PCL_LIBRARIES})
target_include_directories(graspdb_runtime SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
