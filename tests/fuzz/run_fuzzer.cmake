# Runs the fuzzer on a fresh copy of the seed corpus for SECONDS seconds.
file(REMOVE_RECURSE "${WORK}")
file(MAKE_DIRECTORY "${WORK}")
file(GLOB seeds "${SEEDS}/*.graspdb")
file(COPY ${seeds} DESTINATION "${WORK}")
execute_process(
  COMMAND "${FUZZER}" -max_total_time=${SECONDS} -max_len=65536 -rss_limit_mb=2048 -print_final_stats=1 "${WORK}"
  RESULT_VARIABLE result
  OUTPUT_VARIABLE out ERROR_VARIABLE err)
string(REGEX MATCH "stat::number_of_executed_units: *[0-9]+" runs "${err}")
message(STATUS "fuzzer: ${runs}")
if(NOT result EQUAL 0)
  message(FATAL_ERROR "the artifact reader fuzzer failed (exit ${result}):\n${err}")
endif()
