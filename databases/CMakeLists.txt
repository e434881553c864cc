# Compiles every model of models/objects/catalog.json into the build tree.
# The committed copies in this folder are checked against these by the test
# databases_are_fresh; `cmake --build build --target refresh_databases`
# copies them (and their text dumps) over the committed ones.
set(catalog "${PROJECT_SOURCE_DIR}/models/objects/catalog.json")
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${catalog}")
file(READ "${catalog}" catalog_json)
string(JSON gripper GET "${catalog_json}" gripper)
string(JSON count LENGTH "${catalog_json}" models)
math(EXPR last "${count} - 1")

set(GRASPDB_SHIPPED_MODELS "")
set(refresh_commands "")
foreach(i RANGE ${last})
  string(JSON name GET "${catalog_json}" models ${i} name)
  string(JSON mesh GET "${catalog_json}" models ${i} mesh)
  string(JSON units ERROR_VARIABLE no_units GET "${catalog_json}" models ${i} units)
  if(no_units)
    set(units m)
  endif()
  string(JSON kind ERROR_VARIABLE no_kind GET "${catalog_json}" models ${i} kind)
  if(no_kind)
    set(kind cad)
  endif()
  graspdb_add_model(database_${name}
    MODEL "${PROJECT_SOURCE_DIR}/models/objects/${mesh}"
    GRIPPER "${PROJECT_SOURCE_DIR}/models/objects/${gripper}"
    UNITS ${units}
    OUTPUT "${CMAKE_CURRENT_BINARY_DIR}/${name}.graspdb"
    DUMP "${CMAKE_CURRENT_BINARY_DIR}/${name}.graspdb.txt"
    NAME ${name}
    OPTIONS --mesh-kind ${kind})
  list(APPEND GRASPDB_SHIPPED_MODELS ${name})
  list(APPEND refresh_commands
    COMMAND ${CMAKE_COMMAND} -E copy "${CMAKE_CURRENT_BINARY_DIR}/${name}.graspdb" "${CMAKE_CURRENT_SOURCE_DIR}/${name}.graspdb"
    COMMAND ${CMAKE_COMMAND} -E copy "${CMAKE_CURRENT_BINARY_DIR}/${name}.graspdb.txt" "${CMAKE_CURRENT_SOURCE_DIR}/${name}.graspdb.txt")
endforeach()
set(GRASPDB_SHIPPED_MODELS ${GRASPDB_SHIPPED_MODELS} PARENT_SCOPE)

set(deps "")
foreach(name ${GRASPDB_SHIPPED_MODELS})
  list(APPEND deps database_${name})
endforeach()
add_custom_target(refresh_databases ${refresh_commands}
  DEPENDS ${deps}
  COMMENT "Copying freshly compiled artifacts and dumps into databases/")
