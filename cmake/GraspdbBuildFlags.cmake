# One set of compile flags for every graspdb target (libraries, tools, tests):
# Eigen users must agree on alignment, and sanitizers must cover everything.
add_library(graspdb_build_flags INTERFACE)
target_compile_features(graspdb_build_flags INTERFACE cxx_std_17)
target_compile_options(graspdb_build_flags INTERFACE -Wall -Wextra -Wpedantic -Wno-sign-compare)
# Link only what is used: PCL's config hands every component VTK's libraries,
# and a library that names them must not load them (graspdb::runtime loads
# no VTK; a test checks it).
target_link_options(graspdb_build_flags INTERFACE -Wl,--as-needed)
if(GRASPDB_WERROR)
  target_compile_options(graspdb_build_flags INTERFACE -Werror)
endif()
if(GRASPDB_SANITIZE)
  target_compile_options(graspdb_build_flags INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer
                                                       -fno-sanitize-recover=undefined)
  target_link_options(graspdb_build_flags INTERFACE -fsanitize=address,undefined)
  # Under ASan Eigen stops trusting malloc's alignment and allocates with its
  # own offset scheme, while Debian's OMPL, PCL and FCL (built without ASan)
  # use plain malloc and free: memory allocated on one side and freed on the
  # other is a "bad free" (seen in OMPL's random linear projection). glibc's
  # and ASan's malloc both return 16-byte-aligned blocks on x86-64, Eigen's
  # SSE alignment, so both sides agree again with this.
  target_compile_definitions(graspdb_build_flags INTERFACE EIGEN_MALLOC_ALREADY_ALIGNED=1)
endif()

if(GRASPDB_SANITIZE_THREAD)
  if(GRASPDB_SANITIZE)
    message(FATAL_ERROR "GRASPDB_SANITIZE and GRASPDB_SANITIZE_THREAD exclude each other (one build each)")
  endif()
  target_compile_options(graspdb_build_flags INTERFACE -fsanitize=thread -fno-omit-frame-pointer)
  target_link_options(graspdb_build_flags INTERFACE -fsanitize=thread)
endif()

# graspdb_target_defaults(<target>): the flags above, privately.
function(graspdb_target_defaults target)
  target_link_libraries(${target} PRIVATE $<BUILD_INTERFACE:graspdb_build_flags>)
  set_target_properties(${target} PROPERTIES CXX_EXTENSIONS OFF)
endfunction()

# graspdb_add_library(<target> EXPORT_NAME <name> SOURCES ...): a graspdb
# library with its public headers in include/, the ALIAS graspdb::<name>
# and the flags above.
function(graspdb_add_library target)
  cmake_parse_arguments(PARSE_ARGV 1 ARG "" "EXPORT_NAME" "SOURCES")
  add_library(${target} ${ARG_SOURCES})
  add_library(graspdb::${ARG_EXPORT_NAME} ALIAS ${target})
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${ARG_EXPORT_NAME})
  # 0.x: any minor release may change the ABI, so the soname carries it.
  if(PROJECT_VERSION)
    set_target_properties(${target} PROPERTIES VERSION ${PROJECT_VERSION}
                                               SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
  endif()
  target_include_directories(${target} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_compile_features(${target} PUBLIC cxx_std_17)
  graspdb_target_defaults(${target})
endfunction()
