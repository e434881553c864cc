# cmake -DINPUT=bundle.js -DOUTPUT=viewer_bundle.cc -P embed.cmake
# Writes the bundled viewer as a C++ string, for report/src/html_report.cc.
file(READ "${INPUT}" bundle)
string(TOLOWER "${bundle}" lower)
string(FIND "${lower}" "</script" script_end)
if(NOT script_end EQUAL -1)
  message(FATAL_ERROR "${INPUT}: contains '</script', which would end the page's <script> early")
endif()
string(FIND "${lower}" "<!--" comment_open)
if(NOT comment_open EQUAL -1)
  message(FATAL_ERROR "${INPUT}: contains '<!--', which changes how the page's <script> is parsed")
endif()
string(FIND "${bundle}" ")graspdb_viewer\"" delimiter)
if(NOT delimiter EQUAL -1)
  message(FATAL_ERROR "${INPUT}: contains the raw-string delimiter of ${OUTPUT}")
endif()
file(WRITE "${OUTPUT}.tmp"
  "// Generated from report/viewer by report/viewer/embed.cmake: do not edit.\n"
  "namespace graspdb::report::detail {\n"
  "extern const char kViewerBundle[];\n"
  "const char kViewerBundle[] = R\"graspdb_viewer(${bundle})graspdb_viewer\";\n"
  "}  // namespace graspdb::report::detail\n")
file(RENAME "${OUTPUT}.tmp" "${OUTPUT}")
