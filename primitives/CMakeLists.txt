# graspdb::primitives — what the compiler and recognition share: primitive
# types, least-squares fits, detection with CGAL's Efficient RANSAC (known
# radii), the primitive graph, and the one camera and one box type.
find_package(CGAL REQUIRED)
# PCL's k-d tree (FLANN) behind PointIndex; no PCL io here (it pulls VTK).
find_package(PCL 1.10 REQUIRED COMPONENTS common kdtree)

# Internal glue for the libraries that run PCL's k-d tree searches
# (primitives, recognition) or mute its console (recognition, io): graspdb's
# own point types and a scoped quiet console. Build-time only, not installed.
add_library(graspdb_pcl_detail INTERFACE)
target_include_directories(graspdb_pcl_detail INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/detail)

graspdb_add_library(graspdb_primitives EXPORT_NAME primitives SOURCES
  src/camera.cc
  src/parallel.cc
  src/point_index.cc
  src/primitive_detection.cc
  src/primitive_fit.cc
  src/primitive_graph.cc
  src/transport_box.cc
)
find_package(Threads REQUIRED)
target_link_libraries(graspdb_primitives
  PUBLIC graspdb::schema Eigen3::Eigen
  PRIVATE Threads::Threads
  PRIVATE CGAL::CGAL ${PCL_LIBRARIES} $<BUILD_INTERFACE:graspdb_pcl_detail>)
target_include_directories(graspdb_primitives SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
# PointIndex instantiates PCL's k-d tree on graspdb's own point type,
# without OpenMP (detail/graspdb/detail/pcl_points.h), and binds its calls
# to those instantiations even in a program that loads PCL first.
set_source_files_properties(src/point_index.cc PROPERTIES COMPILE_DEFINITIONS PCL_NO_PRECOMPILE)
target_link_options(graspdb_primitives PRIVATE -Wl,-Bsymbolic-functions)
