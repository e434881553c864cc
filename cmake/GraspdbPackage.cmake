# Installation and the exported package: find_package(graspdb) gives
# graspdb::schema, graspdb::runtime, graspdb::report, graspdb::compiler, graspdb::sim, graspdb::graspc and
# graspdb_add_model().
include(CMakePackageConfigHelpers)

install(TARGETS graspdb_schema graspdb_runtime graspdb_report graspdb_compiler graspdb_sim graspc grasprt graspsim
  EXPORT graspdbTargets
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY schema/include/ runtime/include/ report/include/ compiler/include/ sim/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(FILES schema/FORMAT.md DESTINATION ${CMAKE_INSTALL_DOCDIR})

set(GRASPDB_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/graspdb)
install(EXPORT graspdbTargets NAMESPACE graspdb:: DESTINATION ${GRASPDB_CMAKE_DIR})
# Static libraries carry their private dependencies into the link line, so
# the package must find them too; shared ones keep them to themselves.
if(BUILD_SHARED_LIBS)
  set(GRASPDB_PRIVATE_DEPENDENCIES "")
else()
  set(GRASPDB_PRIVATE_DEPENDENCIES "PCL;CGAL;assimp;fcl;OpenSSL")
endif()
configure_package_config_file(cmake/graspdbConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/graspdbConfig.cmake
  INSTALL_DESTINATION ${GRASPDB_CMAKE_DIR})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/graspdbConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/graspdbConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/graspdbConfigVersion.cmake
  cmake/GraspdbModels.cmake DESTINATION ${GRASPDB_CMAKE_DIR})
