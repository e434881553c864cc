cmake_minimum_required(VERSION 3.25)
# C is enabled because Debian's PCL config pulls in VTK, which needs it.
project(graspdb VERSION 0.2.0 LANGUAGES C CXX
        DESCRIPTION "Shape-primitive grasp databases: offline compiler and robot runtime")

option(BUILD_SHARED_LIBS "Build graspdb's libraries as shared objects (keeps heavy dependencies private)" ON)
option(GRASPDB_BUILD_APPS "Build the command-line tools graspc, grasprt, graspsim (and the shipped databases)" ON)
option(GRASPDB_BUILD_REPORT "Build graspdb::report, the HTML reports (needs Node.js and the viewer's npm packages)" ON)
option(GRASPDB_BUILD_SIM "Build graspdb::sim, the simulator and box-clearing experiment (needs MuJoCo)" ON)
option(GRASPDB_BUILD_TESTS "Build the test suite" ON)
option(GRASPDB_BUILD_UNIT_TESTS "With the test suite, also the unit tests of the libraries (label core)" ON)
option(GRASPDB_BUILD_BENCHMARKS "Build the benchmarks in bench/ (needs GRASPDB_BUILD_SIM)" ON)
option(GRASPDB_WERROR "Treat compiler warnings as errors (CI)" OFF)
option(GRASPDB_SANITIZE "Build everything with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(GRASPDB_SANITIZE_THREAD "Build everything with ThreadSanitizer (CI builds the concurrency test with it)" OFF)
option(GRASPDB_SCHEMA_ONLY "Build only graspdb::schema and its tests (fuzzing, quick format work)" OFF)

include(GNUInstallDirs)
list(APPEND CMAKE_MODULE_PATH "${PROJECT_SOURCE_DIR}/cmake")
include(GraspdbBuildFlags)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()
# Installed tools find the installed libraries next to them.
set(CMAKE_INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
# The tools find the shipped models the same way in the build tree as
# installed: in ../share/graspdb/ beside their own directory.
set(GRASPDB_BUILD_BINDIR "${PROJECT_BINARY_DIR}/bin")
set(GRASPDB_BUILD_DATADIR "${PROJECT_BINARY_DIR}/share/graspdb")

find_package(Eigen3 3.3 REQUIRED NO_MODULE)

# Libraries, each with one job; dependencies point one way (docs/ARCHITECTURE.md):
# schema <- primitives <- recognition <- grasping <- io; compiler <- primitives;
# report <- grasping, io; sim <- compiler, grasping, io (and report if built).
add_subdirectory(schema)
if(NOT GRASPDB_SCHEMA_ONLY)
  add_subdirectory(primitives)
  add_subdirectory(recognition)
  add_subdirectory(grasping)
  # graspdb::runtime: what a robot links, recognition and grasping.
  add_library(graspdb_runtime INTERFACE)
  add_library(graspdb::runtime ALIAS graspdb_runtime)
  set_target_properties(graspdb_runtime PROPERTIES EXPORT_NAME runtime)
  target_link_libraries(graspdb_runtime INTERFACE graspdb::recognition graspdb::grasping)
  add_subdirectory(io)
  add_subdirectory(compiler)
  if(GRASPDB_BUILD_REPORT)
    add_subdirectory(report)
  endif()
  if(GRASPDB_BUILD_SIM)
    add_subdirectory(sim)
  endif()
  if(GRASPDB_BUILD_APPS)
    add_subdirectory(apps)
    add_subdirectory(models)
    include(GraspdbModels)
    add_subdirectory(databases)
  endif()
endif()

if(GRASPDB_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(GRASPDB_BUILD_BENCHMARKS AND NOT GRASPDB_SCHEMA_ONLY)
  if(GRASPDB_BUILD_SIM AND GRASPDB_BUILD_REPORT)
    add_subdirectory(bench)
  else()
    message(STATUS "graspdb: benchmarks not built: they need GRASPDB_BUILD_SIM and GRASPDB_BUILD_REPORT")
  endif()
endif()

if(NOT GRASPDB_SCHEMA_ONLY)
  include(GraspdbPackage)
endif()
