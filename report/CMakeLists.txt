# graspdb::report — what a person looks at: self-contained HTML reports (a
# three.js viewer bundled into the page at build time) of models, picks and
# box clearing, and progress lines for long work on a terminal.
find_package(nlohmann_json 3 REQUIRED)

# The viewer: three.js from the npm registry (pinned in viewer/package-lock.json,
# installed by scripts/setup.sh), bundled with esbuild into one script.
set(GRASPDB_VIEWER_MODULES "${CMAKE_CURRENT_SOURCE_DIR}/viewer/node_modules")
find_program(GRASPDB_NODE node)
if(NOT GRASPDB_NODE OR NOT EXISTS "${GRASPDB_VIEWER_MODULES}/three/package.json"
   OR NOT EXISTS "${GRASPDB_VIEWER_MODULES}/.bin/esbuild")
  message(FATAL_ERROR "graspdb's report viewer needs Node.js and the npm packages in report/viewer: "
                      "run scripts/setup.sh (it runs `npm ci` there)")
endif()
set(viewer_bundle "${CMAKE_CURRENT_BINARY_DIR}/viewer.bundle.js")
set(viewer_source "${CMAKE_CURRENT_BINARY_DIR}/viewer_bundle.cc")
add_custom_command(
  OUTPUT "${viewer_bundle}"
  # .bin/esbuild is the native binary or a node script, as npm's install scripts left it.
  COMMAND "${GRASPDB_VIEWER_MODULES}/.bin/esbuild" viewer.js --bundle --minify
          --format=iife --target=es2020 --log-level=warning "--outfile=${viewer_bundle}"
  DEPENDS viewer/viewer.js viewer/package-lock.json
  WORKING_DIRECTORY "${CMAKE_CURRENT_SOURCE_DIR}/viewer"
  COMMENT "Bundling the report viewer (three.js, esbuild)"
  VERBATIM)
add_custom_command(
  OUTPUT "${viewer_source}"
  COMMAND "${CMAKE_COMMAND}" "-DINPUT=${viewer_bundle}" "-DOUTPUT=${viewer_source}" -P
          "${CMAKE_CURRENT_SOURCE_DIR}/viewer/embed.cmake"
  DEPENDS "${viewer_bundle}" viewer/embed.cmake
  VERBATIM)

graspdb_add_library(graspdb_report EXPORT_NAME report SOURCES
  src/drawing.cc
  src/html_report.cc
  src/model_report.cc
  src/pick_report.cc
  src/progress.cc
  "${viewer_source}"
)
target_link_libraries(graspdb_report
  PUBLIC graspdb::grasping graspdb::recognition graspdb::schema Eigen3::Eigen
  PRIVATE nlohmann_json::nlohmann_json)
