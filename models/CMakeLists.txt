# The generator of the shipped object models (models/README.md says how to
# run it). The generated meshes are committed: they are the compiler's input.
add_executable(graspdb_make_models tools/make_models.cc)
target_link_libraries(graspdb_make_models PRIVATE graspdb::compiler)
graspdb_target_defaults(graspdb_make_models)
