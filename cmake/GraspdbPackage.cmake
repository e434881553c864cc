# Installation, the exported CMake package, a pkg-config file for the
# runtime, and a Debian package (cpack -G DEB): find_package(graspdb) gives
# the libraries built (graspdb::schema, primitives, recognition, grasping,
# runtime, io, compiler, report, sim), graspdb::graspc and graspdb_add_model().
include(CMakePackageConfigHelpers)

set(graspdb_libraries graspdb_schema graspdb_primitives graspdb_recognition graspdb_grasping graspdb_runtime
                      graspdb_io graspdb_compiler)
foreach(optional graspdb_report graspdb_sim)
  if(TARGET ${optional})
    list(APPEND graspdb_libraries ${optional})
  endif()
endforeach()
set(graspdb_tools "")
foreach(tool graspc grasprt graspsim)
  if(TARGET ${tool})
    list(APPEND graspdb_tools ${tool})
  endif()
endforeach()

# graspdb_ompl wraps OMPL (which has no imported target): exported so that a
# static graspdb's consumer links OMPL too.
install(TARGETS ${graspdb_libraries} ${graspdb_tools} graspdb_ompl
  EXPORT graspdbTargets
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
foreach(lib schema primitives recognition grasping io compiler report sim)
  if(TARGET graspdb_${lib})
    install(DIRECTORY ${lib}/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  endif()
endforeach()
install(FILES schema/FORMAT.md DESTINATION ${CMAKE_INSTALL_DOCDIR})

# The shipped models, grippers, robots, worlds and compiled databases, and
# the JSON schemas of graspdb's files: where the tools look for their
# defaults (bin/../share/graspdb).
set(GRASPDB_INSTALL_DATADIR ${CMAKE_INSTALL_DATADIR}/graspdb)
install(DIRECTORY models/objects models/grippers models/robots models/worlds
        DESTINATION ${GRASPDB_INSTALL_DATADIR}/models)
install(FILES models/README.md DESTINATION ${GRASPDB_INSTALL_DATADIR}/models)
install(DIRECTORY databases/ DESTINATION ${GRASPDB_INSTALL_DATADIR}/databases FILES_MATCHING PATTERN "*.graspdb")
install(DIRECTORY docs/schemas/ DESTINATION ${GRASPDB_INSTALL_DATADIR}/schemas)

set(GRASPDB_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/graspdb)
install(EXPORT graspdbTargets NAMESPACE graspdb:: DESTINATION ${GRASPDB_CMAKE_DIR})
if(BUILD_SHARED_LIBS)
  set(GRASPDB_STATIC OFF)
else()
  set(GRASPDB_STATIC ON)
endif()
configure_package_config_file(cmake/graspdbConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/graspdbConfig.cmake
  INSTALL_DESTINATION ${GRASPDB_CMAKE_DIR}
  PATH_VARS GRASPDB_INSTALL_DATADIR)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/graspdbConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/graspdbConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/graspdbConfigVersion.cmake
  cmake/GraspdbModels.cmake DESTINATION ${GRASPDB_CMAKE_DIR})

# pkg-config for what a robot links: the runtime (recognition + grasping).
# Paths are relative to the .pc file, so the package can be moved.
file(RELATIVE_PATH GRASPDB_PC_TO_PREFIX "/prefix/${CMAKE_INSTALL_LIBDIR}/pkgconfig" "/prefix")
if(BUILD_SHARED_LIBS)
  set(GRASPDB_PC_PRIVATE "")
else()
  set(GRASPDB_PC_PRIVATE "Libs.private: -lompl -lfcl -lurdfdom_model -lconsole_bridge -lpcl_features -lpcl_filters \
-lpcl_registration -lpcl_search -lpcl_kdtree -lpcl_common -lflann_cpp -llz4 -lgmp -lstdc++")
endif()
configure_file(cmake/graspdb-runtime.pc.in ${CMAKE_CURRENT_BINARY_DIR}/graspdb-runtime.pc @ONLY)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/graspdb-runtime.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)

# cpack -G DEB: one package with the libraries, headers, CMake and
# pkg-config files, the tools built and the shipped data. Its dependencies
# on Debian's libraries come from dpkg-shlibdeps (dpkg-dev); the headers
# need Eigen's.
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME graspdb)
set(CPACK_PACKAGE_VENDOR "graspdb")
set(CPACK_PACKAGE_CONTACT "graspdb developers <graspdb@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "${PROJECT_DESCRIPTION}")
set(CPACK_PACKAGING_INSTALL_PREFIX "${CMAKE_INSTALL_PREFIX}")
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_STRIP_FILES ON)  # debug info stays in the build tree
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_DEPENDS "libeigen3-dev")
include(CPack)
