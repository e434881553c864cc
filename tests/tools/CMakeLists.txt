# Command-line behaviour of graspc, graspsim and grasprt: exit codes, one-line
# errors, no partial output, the JSON files against their schemas, and the
# HTML reports in a browser. Each case is one ctest test running
#   bash SCRIPT CASE TOOL... SOURCE_DIR WORK_DIR.
# graspdb_add_script_tests(<prefix> SCRIPT <file> TIMEOUT <s> TOOLS <paths...> CASES <names...>)
function(graspdb_add_script_tests prefix)
  cmake_parse_arguments(PARSE_ARGV 1 ARG "" "SCRIPT;TIMEOUT" "TOOLS;CASES")
  foreach(case ${ARG_CASES})
    add_test(NAME ${prefix}.${case}
      COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/${ARG_SCRIPT} ${case} ${ARG_TOOLS} ${PROJECT_SOURCE_DIR}
              ${CMAKE_CURRENT_BINARY_DIR}/${prefix}_${case})
    # 77: the report tests' browser is missing (setup.sh installs it).
    set_tests_properties(${prefix}.${case} PROPERTIES LABELS tools TIMEOUT ${ARG_TIMEOUT} SKIP_RETURN_CODE 77)
  endforeach()
endfunction()

graspdb_add_script_tests(graspc_cli SCRIPT graspc_cli_test.sh TIMEOUT 120 TOOLS $<TARGET_FILE:graspc>
  CASES compile_ok dump_stable dump_json verify_ok verify_corrupt diff_same diff_changed diff_error missing_mesh
        empty_mesh garbage_mesh wrong_units malformed_gripper no_primitive open_mesh unwritable_output
        keeps_old_output_on_error write_failure_keeps_outputs bad_option build_catalog shipped_inputs robot_meshes)

# graspsim: scene files, determinism, bad input.
graspdb_add_script_tests(graspsim_cli SCRIPT graspsim_cli_test.sh TIMEOUT 300 TOOLS $<TARGET_FILE:graspsim>
  CASES scene_files deterministic mesh_path unknown_model unreadable_mesh bad_counts too_many unwritable_output
        bad_option clear_tables clear_teleport_and_errors clear_bad_options)

# grasprt: result and primitive files, bad scans and artifacts, slimness.
graspdb_add_script_tests(grasprt_cli SCRIPT grasprt_cli_test.sh TIMEOUT 120
  TOOLS $<TARGET_FILE:grasprt> $<TARGET_FILE:graspsim>
  CASES detect_contract deterministic primitives_db primitives_free_radii no_viewpoint unorganized empty_cloud
        all_nan too_large truncated_scan bad_artifacts keeps_old_output unwritable_output bad_option slim
        pick_contract pick_deterministic pick_timeout pick_no_grasp pick_camera_check pick_bad_inputs)

# What the three tools share: --help with units and defaults, --version,
# --key=value, one line naming a bad option or value.
graspdb_add_script_tests(cli SCRIPT cli_common_test.sh TIMEOUT 120
  TOOLS $<TARGET_FILE:graspc> $<TARGET_FILE:grasprt> $<TARGET_FILE:graspsim>
  CASES help_everywhere version_everywhere key_value_form bad_value_names_the_option)

# The HTML reports: opened in headless Chromium (skipped, exit 77, only where
# it is not installed), deterministic, bad input, progress only on a terminal.
graspdb_add_script_tests(report SCRIPT report_test.sh TIMEOUT 600
  TOOLS $<TARGET_FILE:graspc> $<TARGET_FILE:grasprt> $<TARGET_FILE:graspsim>
  CASES model_in_browser pick_in_browser clear_in_browser deterministic bad_artifact unwritable
        progress_on_terminal_only)
# The browser tests are the longest here: started first (see tests/fuzz/).
set_tests_properties(report.clear_in_browser report.pick_in_browser report.model_in_browser PROPERTIES COST 15)
# A clearing run and a pick with their reports in the browser, and a clearing
# run on a terminal: 28-52 s each under ASan, where graspsim's clear and
# grasprt's pick run in their own CLI cases too; at full speed in stage 1
# (scripts/test.sh).
set_tests_properties(report.clear_in_browser report.pick_in_browser report.progress_on_terminal_only
                     PROPERTIES LABELS "tools;costly")
# The determinism of each tool's output files and the catalogue build (every
# shipped model compiled; the compiler runs under ASan in compile_ok and in
# compiler_test's CompilesDeterministically): results, not memory, and 7-24 s
# each under ASan, so in stage 1 with the other determinism tests.
set_tests_properties(graspc_cli.build_catalog grasprt_cli.deterministic grasprt_cli.pick_deterministic
                     graspsim_cli.deterministic report.deterministic PROPERTIES LABELS "tools;determinism")
# The clearing table's contract (results, 14 s under ASan, where
# clear_teleport_and_errors runs a clearing too): at full speed in stage 1.
set_tests_properties(graspsim_cli.clear_tables PROPERTIES LABELS "tools;costly")
# The result files' contracts (detect and pick against their schemas:
# results, 7-11 s each under ASan, where the same detect and pick run in
# the refusal cases): at full speed in stage 1.
set_tests_properties(grasprt_cli.detect_contract grasprt_cli.pick_contract PROPERTIES LABELS "tools;costly")
