# Installation and the exported package: find_package(graspdb) gives the
# libraries built (graspdb::schema, primitives, recognition, grasping,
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
