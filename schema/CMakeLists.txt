# graspdb::schema — the artifact format: value types, writer, validating
# reader, text/JSON dump and semantic diff. Depends on the standard library
# and Eigen only.
graspdb_add_library(graspdb_schema EXPORT_NAME schema SOURCES
  src/checksum.cc
  src/codec.cc
  src/diff.cc
  src/dump.cc
  src/file_format.cc
  src/file_io.cc
  src/reader.cc
  src/types.cc
  src/writer.cc
)
target_link_libraries(graspdb_schema PUBLIC Eigen3::Eigen)
