# libFuzzer targets (clang only): configure a build folder of their own with
#   cmake -S . -B build-fuzz -DCMAKE_CXX_COMPILER=clang++ -DSUBDIV_BUILD_FUZZ=ON
# (scripts/fuzz.sh does that and runs them). SUBDIV_BUILD_FUZZ compiles every library with
# -fsanitize=fuzzer-no-link,address,undefined (top-level CMakeLists.txt); the targets link the
# fuzzer's main. Seeds: models/, tests/data/ and fuzz/seeds/<target>/; regression inputs of
# past findings: fuzz/regressions/<target>/ (see docs/ROBUSTNESS.md).
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "SUBDIV_BUILD_FUZZ needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++")
endif()

function(subdiv_add_fuzzer name)
  add_executable(${name} ${ARGN})
  target_include_directories(${name} PRIVATE ${CMAKE_SOURCE_DIR})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz)
endfunction()

subdiv_add_fuzzer(fuzz_obj fuzz_obj.cpp)
target_link_libraries(fuzz_obj PRIVATE mesh)
subdiv_add_fuzzer(fuzz_off fuzz_off.cpp)
target_link_libraries(fuzz_off PRIVATE mesh)
subdiv_add_fuzzer(fuzz_ply fuzz_ply.cpp)
target_link_libraries(fuzz_ply PRIVATE mesh)

# The loader's own file, not the whole renderer (no OpenGL needed).
subdiv_add_fuzzer(fuzz_hdr fuzz_hdr.cpp ${CMAKE_SOURCE_DIR}/render/core/env_map.cpp)
target_link_libraries(fuzz_hdr PRIVATE Eigen3::Eigen TBB::tbb)

subdiv_add_fuzzer(fuzz_samples fuzz_samples.cpp ${CMAKE_SOURCE_DIR}/apps/cli/sample_csv.cpp)
target_link_libraries(fuzz_samples PRIVATE mesh subdiv)
if(TARGET CLI11::CLI11)
  target_link_libraries(fuzz_samples PRIVATE CLI11::CLI11)
endif()

# Every command's option setup, with main() renamed so that the fuzzer's main is the entry point.
file(GLOB FUZZ_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/apps/cli/*.cpp)
if(SUBDIV_BUILD_RENDER)
  list(FILTER FUZZ_CLI_SOURCES EXCLUDE REGEX "/cmd_no_renderer\\.cpp$")
else()
  list(FILTER FUZZ_CLI_SOURCES EXCLUDE REGEX "/(cmd_render|cmd_sheet|render_options)\\.cpp$")
endif()
subdiv_add_fuzzer(fuzz_cli fuzz_cli.cpp ${FUZZ_CLI_SOURCES})
set_source_files_properties(${CMAKE_SOURCE_DIR}/apps/cli/main.cpp
                            PROPERTIES COMPILE_DEFINITIONS "main=subdiv_cli_main")
target_compile_definitions(fuzz_cli PRIVATE SUBDIV_VERSION="${PROJECT_VERSION}")
target_link_libraries(fuzz_cli PRIVATE mesh subdiv optimize nlohmann_json::nlohmann_json)
if(TARGET CLI11::CLI11)
  target_link_libraries(fuzz_cli PRIVATE CLI11::CLI11)
endif()
target_link_libraries(fuzz_cli PRIVATE render_core)
if(SUBDIV_BUILD_RENDER)
  target_link_libraries(fuzz_cli PRIVATE render)
endif()
