# graspdb::recognition — an in-memory scan in, recognised objects out:
# preprocessing (PCL), primitives with the models' radii, the scene graph,
# matching, poses, verification against the depth image, ICP (PCL), ranking;
# and the camera's pose checked against the transport box in each scan.
# Takes clouds in memory: files are graspdb::io's.
find_package(PCL 1.10 REQUIRED COMPONENTS common kdtree search features filters registration)

graspdb_add_library(graspdb_recognition EXPORT_NAME recognition SOURCES
  src/camera_correction.cc
  src/database.cc
  src/icp_refinement.cc
  src/model_matching.cc
  src/preprocess.cc
  src/recognition.cc
  src/scan_cloud.cc
  src/scene_primitives.cc
  src/verification.cc
)
target_link_libraries(graspdb_recognition
  PUBLIC graspdb::primitives graspdb::schema Eigen3::Eigen
  PRIVATE ${PCL_LIBRARIES} $<BUILD_INTERFACE:graspdb_pcl_detail>)
target_include_directories(graspdb_recognition SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
# Calls bind to graspdb's own OpenMP-free instantiations of FLANN's search
# functions, even in a program that loads PCL first.
target_link_options(graspdb_recognition PRIVATE -Wl,-Bsymbolic-functions)

# PCL's ICP instantiates Eigen::umeyama on float matrices, where g++ 12 warns
# about a vector load it cannot prove in bounds, and Eigen's
# Levenberg-Marquardt, where it sees a use after free that is not there
# (both known false positives).
set_source_files_properties(src/icp_refinement.cc PROPERTIES COMPILE_OPTIONS "-Wno-array-bounds;-Wno-use-after-free")
# The files that run PCL's k-d tree searches instantiate PCL's templates
# themselves, on point types of their own, without OpenMP
# (primitives/detail/graspdb/detail/pcl_points.h).
set_source_files_properties(src/preprocess.cc src/icp_refinement.cc PROPERTIES COMPILE_DEFINITIONS PCL_NO_PRECOMPILE)
