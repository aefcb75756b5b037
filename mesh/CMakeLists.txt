# mesh: OpenMesh-based polygon mesh, crease/corner/hole tags, OBJ/OFF/PLY I/O, topology queries.
file(GLOB MESH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(mesh STATIC ${MESH_SOURCES})
add_library(subdiv::mesh ALIAS mesh)
# Include root: this project's root in the build tree, <prefix>/include/subdiv once installed.
target_include_directories(mesh PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
                           $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/subdiv>)
# OpenMesh is in the public headers (mesh/mesh.h); Eigen is not (header-only: the build tree's
# tests and internal headers use it, an installed client does not need it).
target_link_libraries(mesh PUBLIC openmesh_core $<BUILD_INTERFACE:Eigen3::Eigen>)
subdiv_library_pch(mesh)
