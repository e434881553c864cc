# graspdb::schema — the artifact format: value types, writer, validating
# reader, text/JSON dump and semantic diff. Depends on the standard library
# and Eigen only.
add_library(graspdb_schema
  src/checksum.cc
  src/codec.cc
  src/diff.cc
  src/dump.cc
  src/file_io.cc
  src/reader.cc
  src/types.cc
  src/writer.cc
)
add_library(graspdb::schema ALIAS graspdb_schema)
set_target_properties(graspdb_schema PROPERTIES EXPORT_NAME schema OUTPUT_NAME graspdb_schema)
target_include_directories(graspdb_schema PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(graspdb_schema PUBLIC Eigen3::Eigen)
target_compile_features(graspdb_schema PUBLIC cxx_std_17)
graspdb_target_defaults(graspdb_schema)
