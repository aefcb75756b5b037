# apps: the `subdiv` CLI (one file per subcommand in cli/) and the `subdiv-view` viewer.
# The rendering commands (`render`, `sheet`: cmd_render, cmd_sheet, render_options) need the GL
# library `render`; without it (SUBDIV_HAVE_RENDER off) cmd_no_renderer.cpp registers both
# names with a message that says why they cannot run. Every other command needs no GL:
# `curvature` links only render_core for its legend.
file(GLOB CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp)
set(CLI_GL_SOURCES_REGEX "/(cmd_render|cmd_sheet|render_options)\\.cpp$")
if(SUBDIV_HAVE_RENDER)
  list(FILTER CLI_SOURCES EXCLUDE REGEX "/cmd_no_renderer\\.cpp$")
else()
  list(FILTER CLI_SOURCES EXCLUDE REGEX "${CLI_GL_SOURCES_REGEX}")
endif()
# The commands are one object library, linked whole (each registers itself from a static
# initialiser, which a static library would drop) into `subdiv` and into the option-parsing
# fuzzer (fuzz/), so that a build with both compiles them once. CLI11 and nlohmann/json are
# precompiled: they are most of each command's compile time.
list(FILTER CLI_SOURCES EXCLUDE REGEX "/main\\.cpp$")
# The JSON documents of `info --json` and `integrate --json` (report_json.cpp): a library of their
# own, shared with the Python module (python/), so that both give the same keys and values.
# integral_verdict (the one rule for "not converged") goes with it: the Python module says the same.
list(FILTER CLI_SOURCES EXCLUDE REGEX "/(report_json|integral_verdict)\\.cpp$")
add_library(subdiv_report_json STATIC cli/report_json.cpp cli/report_json.h cli/integral_verdict.cpp
                                      cli/integral_verdict.h)
target_link_libraries(subdiv_report_json PUBLIC mesh subdiv nlohmann_json::nlohmann_json)
add_library(subdiv_commands OBJECT ${CLI_SOURCES})
target_link_libraries(subdiv_commands PUBLIC mesh subdiv optimize render_prt subdiv_report_json
                      nlohmann_json::nlohmann_json)
if(TARGET CLI11::CLI11)
  target_link_libraries(subdiv_commands PUBLIC CLI11::CLI11)
endif()
option(SUBDIV_CLI_PCH "Precompiled CLI11 / json header for the commands (faster builds)" ON)
if(SUBDIV_CLI_PCH)
  target_precompile_headers(subdiv_commands PRIVATE <CLI/CLI.hpp> <nlohmann/json.hpp> <mesh/mesh.h> <string>
                            <vector>)
endif()
add_executable(subdiv_cli cli/main.cpp)
target_compile_definitions(subdiv_cli PRIVATE SUBDIV_VERSION="${PROJECT_VERSION}")
set_target_properties(subdiv_cli PROPERTIES OUTPUT_NAME subdiv RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
target_link_libraries(subdiv_cli PRIVATE subdiv_commands)
if(SUBDIV_HAVE_RENDER)
  target_link_libraries(subdiv_commands PUBLIC render)
endif()
if(SUBDIV_HAVE_RENDER AND (SUBDIV_BUILD_VIEWER OR SUBDIV_BUILD_TESTS))
  file(GLOB VIEW_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/viewer/*.cpp)
  add_executable(subdiv_view ${VIEW_SOURCES})
  set_target_properties(subdiv_view PROPERTIES OUTPUT_NAME subdiv-view RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
  target_link_libraries(subdiv_view PRIVATE mesh subdiv render)
  if(TARGET CLI11::CLI11)
    target_link_libraries(subdiv_view PRIVATE CLI11::CLI11)
  endif()
endif()
