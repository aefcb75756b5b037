# Install rules and the exported CMake package (docs/API.md):
#   <prefix>/include/subdiv/{mesh,subdiv,optimize,render}/...   public headers (no internal/ ones)
#   <prefix>/lib/libmesh.a ...                                   the static libraries (PIC)
#   <prefix>/lib/cmake/subdiv/subdivConfig.cmake (+ Version, Targets)
# exporting subdiv::mesh, subdiv::core, subdiv::optimize, subdiv::render (when built) and
# subdiv::subdiv (all of them). A client: find_package(subdiv CONFIG REQUIRED) and
# target_link_libraries(app PRIVATE subdiv::subdiv).
include(CMakePackageConfigHelpers)
set(SUBDIV_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/subdiv CACHE STRING "Where subdivConfig.cmake is installed")
set(_inc ${CMAKE_INSTALL_INCLUDEDIR}/subdiv)

# Public headers: every header of the library folders except those in an internal/ folder.
foreach(_dir mesh subdiv optimize)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/${_dir} DESTINATION ${_inc} COMPONENT subdiv_dev
          FILES_MATCHING PATTERN "*.h" PATTERN "internal" EXCLUDE)
endforeach()
set(_targets openmesh_core mesh subdiv optimize subdiv_all)
if(SUBDIV_HAVE_RENDER AND TARGET render)
  foreach(_dir core prt gl)
    install(DIRECTORY ${PROJECT_SOURCE_DIR}/render/${_dir} DESTINATION ${_inc}/render COMPONENT subdiv_dev
            FILES_MATCHING PATTERN "*.h" PATTERN "internal" EXCLUDE)
  endforeach()
  list(APPEND _targets render_core render_prt render)
endif()
install(TARGETS ${_targets} EXPORT subdivTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT subdiv_dev
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT subdiv_dev
        INCLUDES DESTINATION ${_inc})
install(EXPORT subdivTargets NAMESPACE subdiv:: DESTINATION ${SUBDIV_INSTALL_CMAKEDIR} COMPONENT subdiv_dev)

set(SUBDIV_CONFIG_HAVE_RENDER ${SUBDIV_HAVE_RENDER})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/subdivConfig.cmake.in
  ${PROJECT_BINARY_DIR}/cmake/subdivConfig.cmake INSTALL_DESTINATION ${SUBDIV_INSTALL_CMAKEDIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/cmake/subdivConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/cmake/subdivConfig.cmake ${PROJECT_BINARY_DIR}/cmake/subdivConfigVersion.cmake
        DESTINATION ${SUBDIV_INSTALL_CMAKEDIR} COMPONENT subdiv_dev)

# The CLI and the viewer (the Python module's subdiv.render runs the CLI).
if(TARGET subdiv_cli)
  install(TARGETS subdiv_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT apps)
endif()
if(TARGET subdiv_view)
  install(TARGETS subdiv_view RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT apps)
endif()
