cmake_minimum_required(VERSION 3.25)
# C is enabled because Debian's PCL config pulls in VTK, which needs it.
project(graspdb VERSION 0.1.0 LANGUAGES C CXX
        DESCRIPTION "Shape-primitive grasp databases: offline compiler and robot runtime")

option(BUILD_SHARED_LIBS "Build graspdb's libraries as shared objects (keeps heavy dependencies private)" ON)
option(GRASPDB_BUILD_TESTS "Build the test suite" ON)
option(GRASPDB_BUILD_BENCHMARKS "Build the benchmarks in bench/" ON)
option(GRASPDB_WERROR "Treat compiler warnings as errors (CI)" OFF)
option(GRASPDB_SANITIZE "Build everything with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(GRASPDB_SCHEMA_ONLY "Build only graspdb::schema and its tests (fuzzing, quick format work)" OFF)

include(GNUInstallDirs)
list(APPEND CMAKE_MODULE_PATH "${PROJECT_SOURCE_DIR}/cmake")
include(GraspdbBuildFlags)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()
# Installed tools find the installed libraries next to them.
set(CMAKE_INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")

find_package(Eigen3 3.3 REQUIRED NO_MODULE)

add_subdirectory(schema)
if(NOT GRASPDB_SCHEMA_ONLY)
  add_subdirectory(runtime)
  add_subdirectory(report)
  add_subdirectory(compiler)
  add_subdirectory(sim)
  add_subdirectory(models)
  include(GraspdbModels)
  add_subdirectory(databases)
endif()

if(GRASPDB_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(GRASPDB_BUILD_BENCHMARKS AND NOT GRASPDB_SCHEMA_ONLY)
  add_subdirectory(bench)
endif()

if(NOT GRASPDB_SCHEMA_ONLY)
  include(GraspdbPackage)
endif()
