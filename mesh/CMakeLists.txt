# mesh: OpenMesh-based polygon mesh, crease/corner/hole tags, OBJ/OFF/PLY I/O, topology queries.
file(GLOB MESH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(mesh STATIC ${MESH_SOURCES})
target_include_directories(mesh PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(mesh PUBLIC openmesh_core Eigen3::Eigen)
subdiv_library_pch(mesh)
