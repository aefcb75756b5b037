# apps: the `subdiv` CLI (one file per subcommand in cli/) and the `subdiv-view` viewer.
# The rendering commands (`render`, `sheet`: cmd_render, cmd_sheet, render_options) need the GL
# library `render`; without it (SUBDIV_BUILD_RENDER=OFF) cmd_no_renderer.cpp registers both
# names with a message that says why they cannot run. Every other command needs no GL:
# `curvature` links only render_core for its legend.
file(GLOB CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp)
set(CLI_GL_SOURCES_REGEX "/(cmd_render|cmd_sheet|render_options)\\.cpp$")
if(SUBDIV_BUILD_RENDER)
  list(FILTER CLI_SOURCES EXCLUDE REGEX "/cmd_no_renderer\\.cpp$")
else()
  list(FILTER CLI_SOURCES EXCLUDE REGEX "${CLI_GL_SOURCES_REGEX}")
endif()
add_executable(subdiv_cli ${CLI_SOURCES})
target_compile_definitions(subdiv_cli PRIVATE SUBDIV_VERSION="${PROJECT_VERSION}")
set_target_properties(subdiv_cli PROPERTIES OUTPUT_NAME subdiv RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
target_link_libraries(subdiv_cli PRIVATE mesh subdiv optimize render_core nlohmann_json::nlohmann_json)
if(TARGET CLI11::CLI11)
  target_link_libraries(subdiv_cli PRIVATE CLI11::CLI11)
endif()
if(SUBDIV_BUILD_RENDER)
  target_link_libraries(subdiv_cli PRIVATE render)
  file(GLOB VIEW_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/viewer/*.cpp)
  add_executable(subdiv_view ${VIEW_SOURCES})
  set_target_properties(subdiv_view PROPERTIES OUTPUT_NAME subdiv-view RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
  target_link_libraries(subdiv_view PRIVATE mesh subdiv render)
  if(TARGET CLI11::CLI11)
    target_link_libraries(subdiv_view PRIVATE CLI11::CLI11)
  endif()
endif()
