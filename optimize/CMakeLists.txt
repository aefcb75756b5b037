# optimize: Ceres-driven energy minimisation over control points (area, Willmore, thin plate).
# No code yet: the target exists so the layer order (mesh <- subdiv <- optimize) is fixed in the build.
file(GLOB OPTIMIZE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(optimize STATIC ${OPTIMIZE_SOURCES})
target_include_directories(optimize PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(optimize PUBLIC subdiv)
