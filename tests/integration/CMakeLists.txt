# Integration checks: committed databases are fresh, the installed package
# works for a consumer project, and graspdb_add_model rebuilds when it should.
add_test(NAME databases_are_fresh
  COMMAND ${CMAKE_COMMAND} -DBUILT=${PROJECT_BINARY_DIR}/databases -DCOMMITTED=${PROJECT_SOURCE_DIR}/databases
          "-DMODELS=${GRASPDB_SHIPPED_MODELS}" -P ${CMAKE_CURRENT_SOURCE_DIR}/check_databases.cmake)
set_tests_properties(databases_are_fresh PROPERTIES LABELS integration)

add_test(NAME cmake_export
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cmake_export_test.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/cmake_export ${CMAKE_CXX_COMPILER})
set_tests_properties(cmake_export PROPERTIES LABELS integration TIMEOUT 900)
