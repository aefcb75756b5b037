# libFuzzer targets (clang only): configure a build folder of their own with
#   cmake -S . -B build-asan -DCMAKE_CXX_COMPILER=clang++ -DSUBDIV_BUILD_FUZZ=ON
# (scripts/asan_build.sh does that; scripts/fuzz.sh runs them). SUBDIV_BUILD_FUZZ compiles everything with
# -fsanitize=address,undefined (top-level CMakeLists.txt) and the parsing code below with
# libFuzzer's coverage hooks too; the targets link the fuzzer's main. Seeds: models/,
# tests/data/ and fuzz/seeds/<target>/; regression inputs of past findings:
# fuzz/regressions/<target>/ (see docs/ROBUSTNESS.md).
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "SUBDIV_BUILD_FUZZ needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++")
endif()

# Coverage feedback for the code the fuzzers parse with (see the top-level CMakeLists.txt).
foreach(t mesh subdiv_commands)
  target_compile_options(${t} PRIVATE -fsanitize=fuzzer-no-link)
endforeach()

function(subdiv_add_fuzzer name)
  add_executable(${name} ${ARGN})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer-no-link)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/fuzz)
endfunction()

subdiv_add_fuzzer(fuzz_obj fuzz_obj.cpp)
target_link_libraries(fuzz_obj PRIVATE mesh)
subdiv_add_fuzzer(fuzz_off fuzz_off.cpp)
target_link_libraries(fuzz_off PRIVATE mesh)
subdiv_add_fuzzer(fuzz_ply fuzz_ply.cpp)
target_link_libraries(fuzz_ply PRIVATE mesh)
subdiv_add_fuzzer(fuzz_ply_read fuzz_ply_read.cpp)
target_link_libraries(fuzz_ply_read PRIVATE mesh)

# The loader's own file, not the whole renderer (no OpenGL needed).
subdiv_add_fuzzer(fuzz_hdr fuzz_hdr.cpp ${PROJECT_SOURCE_DIR}/render/core/env_map.cpp)
target_link_libraries(fuzz_hdr PRIVATE Eigen3::Eigen TBB::tbb)

subdiv_add_fuzzer(fuzz_samples fuzz_samples.cpp ${PROJECT_SOURCE_DIR}/apps/cli/sample_csv.cpp)
target_link_libraries(fuzz_samples PRIVATE mesh subdiv)
if(TARGET CLI11::CLI11)
  target_link_libraries(fuzz_samples PRIVATE CLI11::CLI11)
endif()

# Every command's option setup (the commands' object library, apps/CMakeLists.txt), with
# main() renamed so that the fuzzer's main is the entry point.
subdiv_add_fuzzer(fuzz_cli fuzz_cli.cpp ${PROJECT_SOURCE_DIR}/apps/cli/main.cpp)
set_source_files_properties(${PROJECT_SOURCE_DIR}/apps/cli/main.cpp TARGET_DIRECTORY fuzz_cli
                            PROPERTIES COMPILE_DEFINITIONS "main=subdiv_cli_main")
target_compile_definitions(fuzz_cli PRIVATE SUBDIV_VERSION="${PROJECT_VERSION}")
target_link_libraries(fuzz_cli PRIVATE subdiv_commands)
