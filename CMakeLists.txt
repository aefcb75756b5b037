cmake_minimum_required(VERSION 3.20)
project(subdiv LANGUAGES CXX C VERSION 0.1.0)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
add_compile_options(-Wall -Wextra)
# CI builds with SUBDIV_STRICT: every warning below is an error in our code (third-party headers
# are included as system headers and stay quiet).
option(SUBDIV_STRICT "Warnings as errors: -Wall -Wextra -Wshadow -pedantic -Werror" OFF)
if(SUBDIV_STRICT)
  # maybe-uninitialized stays a warning: GCC 12 reports it inside OpenMesh's PropertyT<T>::push_back
  # (a value-initialised T() inlined into std::vector), a known false positive of that compiler.
  add_compile_options(-Wshadow -pedantic -Werror -Wno-error=maybe-uninitialized)
endif()

option(SUBDIV_BUILD_TESTS "Build the GoogleTest suite" ON)
option(SUBDIV_BUILD_BENCH "Build the benchmarks" ON)
option(SUBDIV_BUILD_RENDER "Build the OpenGL renderer, render CLI and viewer" ON)
# Hardening builds (docs/ROBUSTNESS.md): each in a build folder of its own.
option(SUBDIV_SANITIZE "Build everything with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(SUBDIV_BUILD_FUZZ "Build the libFuzzer targets in fuzz/ (clang; implies the sanitizers)" OFF)
if(SUBDIV_SANITIZE OR SUBDIV_BUILD_FUZZ)
  # Line tables only: enough for symbolised sanitizer reports, much cheaper to compile than -g.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    set(SUBDIV_SANITIZER_DEBUG -gline-tables-only)
  else()
    set(SUBDIV_SANITIZER_DEBUG -g1)
  endif()
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer
                      ${SUBDIV_SANITIZER_DEBUG})
  add_link_options(-fsanitize=address,undefined)
endif()
# SUBDIV_BUILD_FUZZ: libFuzzer's coverage hooks (-fsanitize=fuzzer-no-link) go only into the code
# the fuzzers parse with (fuzz/CMakeLists.txt: mesh I/O, the commands' option parsing), not into
# the numeric libraries, whose every comparison would otherwise call a hook: the same build
# runs the sanitizer test suite (scripts/asan_build.sh), at ASan speed rather than 2-3x below it.

# --- third-party (Debian packages; see scripts/deps.txt) ---
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenMesh REQUIRED)
find_package(Threads REQUIRED)
find_package(TBB REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 QUIET CONFIG)
find_package(Ceres REQUIRED)
# OpenSubdiv's CMake config is broken in Debian (names a static lib that is not shipped).
find_library(OSD_CPU_LIBRARY osdCPU REQUIRED)
find_path(OSD_INCLUDE_DIR opensubdiv/far/topologyRefiner.h REQUIRED)
add_library(opensubdiv_cpu INTERFACE)
target_link_libraries(opensubdiv_cpu INTERFACE ${OSD_CPU_LIBRARY})
target_include_directories(opensubdiv_cpu SYSTEM INTERFACE ${OSD_INCLUDE_DIR})

# OpenMesh's imported targets differ across versions; wrap them.
add_library(openmesh_core INTERFACE)
if(TARGET OpenMeshCore)
  target_link_libraries(openmesh_core INTERFACE OpenMeshCore OpenMeshTools)
else()
  target_link_libraries(openmesh_core INTERFACE ${OPENMESH_LIBRARIES})
  target_include_directories(openmesh_core SYSTEM INTERFACE ${OPENMESH_INCLUDE_DIRS})
endif()
target_compile_definitions(openmesh_core INTERFACE _USE_MATH_DEFINES)

set(SUBDIV_SHARED_DIR "${CMAKE_SOURCE_DIR}/../shared" CACHE PATH "Shared read-only models and env maps")

# --- libraries, one per folder, one-way deps: mesh <- subdiv <- optimize; render uses mesh+subdiv ---
# One precompiled header for each library (OpenMesh through mesh/mesh.h, Eigen's core, the
# standard library): they are parsed by nearly every source file, and CI builds twice.
option(SUBDIV_LIB_PCH "Precompiled headers for the libraries (faster builds)" ON)
function(subdiv_library_pch target)
  if(SUBDIV_LIB_PCH)
    target_precompile_headers(${target} PRIVATE <mesh/mesh.h> <Eigen/Core> <algorithm> <cmath> <memory> <string>
                              <vector>)
  endif()
endfunction()

add_subdirectory(mesh)
add_subdirectory(subdiv)
add_subdirectory(optimize)
add_subdirectory(render)  # render_core always; the GL library `render` with SUBDIV_BUILD_RENDER
add_subdirectory(apps)

if(SUBDIV_BUILD_FUZZ)
  add_subdirectory(fuzz)
endif()
if(SUBDIV_BUILD_TESTS OR SUBDIV_BUILD_BENCH)
  add_subdirectory(tests/support)  # subdiv_test_support: shared by tests and benchmarks
endif()
if(SUBDIV_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(SUBDIV_BUILD_BENCH)
  add_subdirectory(bench)
endif()
