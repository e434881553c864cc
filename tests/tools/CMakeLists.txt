# Command-line behaviour of graspc, graspsim and grasprt: exit codes, one-line errors, no partial output.
set(cases
  compile_ok dump_stable dump_json verify_ok verify_corrupt diff_same diff_changed diff_error
  missing_mesh empty_mesh garbage_mesh wrong_units malformed_gripper no_primitive open_mesh
  unwritable_output keeps_old_output_on_error write_failure_keeps_outputs bad_option build_catalog)
foreach(case ${cases})
  add_test(NAME graspc_cli.${case}
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/graspc_cli_test.sh ${case}
            $<TARGET_FILE:graspc> ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/cli_${case})
  set_tests_properties(graspc_cli.${case} PROPERTIES LABELS tools TIMEOUT 120)
endforeach()

# graspsim: scene files, determinism, bad input.
set(sim_cases scene_files deterministic mesh_path unknown_model unreadable_mesh bad_counts too_many
              unwritable_output bad_option clear_tables clear_teleport_and_errors clear_bad_options)
foreach(case ${sim_cases})
  add_test(NAME graspsim_cli.${case}
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/graspsim_cli_test.sh ${case}
            $<TARGET_FILE:graspsim> ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/sim_${case})
  set_tests_properties(graspsim_cli.${case} PROPERTIES LABELS tools TIMEOUT 300)
endforeach()

# grasprt: result and primitive files, bad scans and artifacts, slimness.
set(rt_cases detect_contract deterministic primitives_db primitives_free_radii no_viewpoint unorganized
             empty_cloud all_nan too_large truncated_scan bad_artifacts keeps_old_output unwritable_output
             bad_option slim pick_contract pick_deterministic pick_no_grasp pick_bad_inputs)
foreach(case ${rt_cases})
  add_test(NAME grasprt_cli.${case}
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/grasprt_cli_test.sh ${case}
            $<TARGET_FILE:grasprt> $<TARGET_FILE:graspsim> ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/rt_${case})
  set_tests_properties(grasprt_cli.${case} PROPERTIES LABELS tools TIMEOUT 120)
endforeach()

# What the three tools share: --help with units and defaults, --version,
# --key=value, one line naming a bad option or value.
foreach(case help_everywhere version_everywhere key_value_form bad_value_names_the_option)
  add_test(NAME cli.${case}
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_common_test.sh ${case} $<TARGET_FILE:graspc> $<TARGET_FILE:grasprt>
            $<TARGET_FILE:graspsim> ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/common_${case})
  set_tests_properties(cli.${case} PROPERTIES LABELS tools TIMEOUT 120)
endforeach()

# The HTML reports: opened in headless Chromium (skipped, exit 77, only where
# it is not installed), deterministic, bad input, progress only on a terminal.
set(report_cases model_in_browser pick_in_browser clear_in_browser deterministic bad_artifact unwritable
                 progress_on_terminal_only)
foreach(case ${report_cases})
  add_test(NAME report.${case}
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/report_test.sh ${case} $<TARGET_FILE:graspc> $<TARGET_FILE:grasprt>
            $<TARGET_FILE:graspsim> ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/report_${case})
  set_tests_properties(report.${case} PROPERTIES LABELS tools TIMEOUT 600 SKIP_RETURN_CODE 77)
endforeach()
