# graspdb_add_model(<name> MODEL <mesh> GRIPPER <gripper.json>
#                   [NAME <model name>] [UNITS m|cm|mm|in | SCALE <s>] [OUTPUT <file.graspdb>]
#                   [DUMP <file.txt>] [OPTIONS <graspc compile options>...])
#
# Compiles a grasp database at build time with graspc. Creates a target
# <name> (built by default); the artifact's meta.name is NAME (default <name>) and sets its GRASPDB_ARTIFACT property to the
# artifact's path. The artifact is rebuilt when the mesh, the gripper file,
# the options, graspc or graspdb's libraries change.
include_guard(GLOBAL)

function(graspdb_add_model name)
  cmake_parse_arguments(PARSE_ARGV 1 ARG "" "MODEL;GRIPPER;NAME;UNITS;SCALE;OUTPUT;DUMP" "OPTIONS")
  if(ARG_UNPARSED_ARGUMENTS)
    message(FATAL_ERROR "graspdb_add_model(${name}): unknown arguments ${ARG_UNPARSED_ARGUMENTS}")
  endif()
  if(NOT ARG_MODEL OR NOT ARG_GRIPPER)
    message(FATAL_ERROR "graspdb_add_model(${name}) needs MODEL and GRIPPER")
  endif()
  if(ARG_UNITS AND ARG_SCALE)
    message(FATAL_ERROR "graspdb_add_model(${name}): give UNITS or SCALE, not both")
  endif()
  if(NOT TARGET graspdb::graspc)
    message(FATAL_ERROR "graspdb_add_model(${name}): graspdb::graspc is not available")
  endif()
  get_filename_component(model "${ARG_MODEL}" ABSOLUTE)
  get_filename_component(gripper "${ARG_GRIPPER}" ABSOLUTE)
  if(ARG_OUTPUT)
    get_filename_component(output "${ARG_OUTPUT}" ABSOLUTE BASE_DIR "${CMAKE_CURRENT_BINARY_DIR}")
  else()
    set(output "${CMAKE_CURRENT_BINARY_DIR}/${name}.graspdb")
  endif()

  set(model_name "${name}")
  if(ARG_NAME)
    set(model_name "${ARG_NAME}")
  endif()
  set(args compile "${model}" --gripper "${gripper}" --name "${model_name}" -o "${output}" --quiet)
  if(ARG_UNITS)
    list(APPEND args --units "${ARG_UNITS}")
  endif()
  if(ARG_SCALE)
    list(APPEND args --scale "${ARG_SCALE}")
  endif()
  set(outputs "${output}")
  if(ARG_DUMP)
    get_filename_component(dump "${ARG_DUMP}" ABSOLUTE BASE_DIR "${CMAKE_CURRENT_BINARY_DIR}")
    list(APPEND args --dump "${dump}")
    list(APPEND outputs "${dump}")
  endif()
  list(APPEND args ${ARG_OPTIONS})

  # The command line goes into a file that is rewritten only when it
  # changes: generators that do not track command lines (Makefiles) still
  # rebuild the artifact when an option changes.
  string(REPLACE ";" "\n" args_text "${args}")
  set(stamp "${CMAKE_CURRENT_BINARY_DIR}/graspdb_${name}.args")
  file(GENERATE OUTPUT "${stamp}" CONTENT "${args_text}\n")

  add_custom_command(
    OUTPUT ${outputs}
    COMMAND graspdb::graspc ${args}
    DEPENDS "${model}" "${gripper}" "${stamp}" graspdb::graspc $<TARGET_FILE:graspdb::graspc>
            $<TARGET_FILE:graspdb::compiler> $<TARGET_FILE:graspdb::primitives> $<TARGET_FILE:graspdb::schema>
    COMMENT "graspdb: compiling ${name}"
    VERBATIM)
  add_custom_target(${name} ALL DEPENDS ${outputs})
  set_target_properties(${name} PROPERTIES GRASPDB_ARTIFACT "${output}")
endfunction()
