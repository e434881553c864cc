# Integration checks: committed databases are fresh, the installed package
# works for a consumer project, libraries include only what they may depend
# on, and the runtime loads no heavy library it must not.
if(GRASPDB_BUILD_APPS)
  add_test(NAME databases_are_fresh
    COMMAND ${CMAKE_COMMAND} -DBUILT=${PROJECT_BINARY_DIR}/databases -DCOMMITTED=${PROJECT_SOURCE_DIR}/databases
            "-DMODELS=${GRASPDB_SHIPPED_MODELS}" -P ${CMAKE_CURRENT_SOURCE_DIR}/check_databases.cmake)
  set_tests_properties(databases_are_fresh PROPERTIES LABELS integration)
endif()

if(GRASPDB_BUILD_APPS AND GRASPDB_BUILD_SIM)
  add_test(NAME cmake_export
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cmake_export_test.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR}
            ${CMAKE_CURRENT_BINARY_DIR}/cmake_export ${CMAKE_CXX_COMPILER} $<TARGET_FILE:graspsim>)
  set_tests_properties(cmake_export PROPERTIES LABELS integration TIMEOUT 900 COST 20)
endif()

find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME layering
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_layering.py ${PROJECT_SOURCE_DIR})
set_tests_properties(layering PROPERTIES LABELS integration)

if(BUILD_SHARED_LIBS)
  add_test(NAME runtime_is_slim
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/runtime_is_slim.sh $<TARGET_FILE:graspdb_recognition>
            $<TARGET_FILE:graspdb_grasping>)
  set_tests_properties(runtime_is_slim PROPERTIES LABELS integration)
endif()
