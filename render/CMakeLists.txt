# render: OpenGL 4.5 core renderer (headless EGL and windowed GLFW). Placeholder until the renderer lands.
file(GLOB RENDER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(render STATIC ${RENDER_SOURCES})
target_include_directories(render PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(render PUBLIC mesh subdiv)
