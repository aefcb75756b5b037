# Example programs that use subdiv as a library (docs/API.md). Standalone against an install:
#   cmake -S examples -B build-examples -DCMAKE_PREFIX_PATH=<prefix> && cmake --build build-examples
# or from a parent project after add_subdirectory(<subdiv> subdiv), where the targets exist already.
# scripts/test_package.sh builds them both ways and checks their output against the CLI's.
cmake_minimum_required(VERSION 3.20)
project(subdiv_examples LANGUAGES CXX)
if(NOT TARGET subdiv::subdiv)
  find_package(subdiv CONFIG REQUIRED)
endif()

add_executable(refine_file refine_file.cpp)          # refine a file and write it
target_link_libraries(refine_file PRIVATE subdiv::core)
add_executable(evaluate_points evaluate_points.cpp)  # exact P, N, K, H at (face, u, v)
target_link_libraries(evaluate_points PRIVATE subdiv::core)
add_executable(fair_cage fair_cage.cpp)              # Willmore fairing, energies before/after
target_link_libraries(fair_cage PRIVATE subdiv::subdiv)
foreach(t refine_file evaluate_points fair_cage)
  target_compile_features(${t} PRIVATE cxx_std_17)
endforeach()
