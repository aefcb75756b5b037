cmake_minimum_required(VERSION 3.20)
project(subdiv LANGUAGES CXX C VERSION 0.1.0)

# Usable as a sub-project (add_subdirectory / FetchContent, docs/API.md): paths are relative to this
# project's own folders (PROJECT_SOURCE_DIR, never CMAKE_SOURCE_DIR), no cache variable is forced,
# and the tests, benchmarks, fuzzers, CLI and viewer are built by default only at the top level.
if(NOT DEFINED PROJECT_IS_TOP_LEVEL)  # CMake < 3.21
  if(CMAKE_SOURCE_DIR STREQUAL PROJECT_SOURCE_DIR)
    set(PROJECT_IS_TOP_LEVEL ON)
  else()
    set(PROJECT_IS_TOP_LEVEL OFF)
  endif()
endif()
if(PROJECT_IS_TOP_LEVEL AND NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type")
endif()
# The libraries can go into a shared object (the Python module, a user's plug-in): PIC unless the
# user or a parent project chose otherwise.
if(NOT DEFINED CMAKE_POSITION_INDEPENDENT_CODE)
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
endif()
# -fPIC alone makes GCC assume that every global function may be interposed at run time, which
# stops inlining across them: the code, and the rounding of some sums, then differ from a non-PIC
# build (measured: GaussBonnetTerms.CornerSectorShapesClose's K error estimate on
# catmark_inf_crease1 became inf, its residual 5.01e-10 instead of 5.16e-10). Our libraries are
# static and never interposed; with this flag the PIC build computes what the non-PIC one did.
if(CMAKE_POSITION_INDEPENDENT_CODE AND CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  add_compile_options(-fno-semantic-interposition)
endif()
include(GNUInstallDirs)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
add_compile_options(-Wall -Wextra)
# GCC 12 reports -Wmaybe-uninitialized inside OpenMesh's PropertyT<T>::push_back (a value-initialised
# T() inlined into std::vector) from every file that adds mesh elements: a known false positive of
# that compiler, about 400 lines of noise in a fresh build, and no pragma can reach it (the location
# is in <bits/new_allocator.h>, included before any of our headers). Off for GCC; clang's
# -Wuninitialized / -Wsometimes-uninitialized still check our code in the sanitizer build.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  add_compile_options(-Wno-maybe-uninitialized)
endif()
# CI builds with SUBDIV_STRICT: every warning below is an error in our code (third-party headers
# are included as system headers and stay quiet).
option(SUBDIV_STRICT "Warnings as errors: -Wall -Wextra -Wshadow -pedantic -Werror" OFF)
if(SUBDIV_STRICT)
  add_compile_options(-Wshadow -pedantic -Werror)
endif()

option(SUBDIV_BUILD_TESTS "Build the GoogleTest suite" ${PROJECT_IS_TOP_LEVEL})
option(SUBDIV_BUILD_BENCH "Build the benchmarks" ${PROJECT_IS_TOP_LEVEL})
option(SUBDIV_BUILD_APPS "Build the `subdiv` CLI" ${PROJECT_IS_TOP_LEVEL})
option(SUBDIV_BUILD_RENDER "Build the OpenGL renderer and its CLI commands (off when its dependencies are absent)" ON)
option(SUBDIV_BUILD_VIEWER "Build the viewer subdiv-view (needs the renderer)" ${PROJECT_IS_TOP_LEVEL})
option(SUBDIV_INSTALL "Generate the install rules (headers, libraries, CMake package)" ON)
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
# The libraries need Eigen (header-only, not in their public headers), OpenMesh (mesh/mesh.h), TBB
# and Ceres (optimize, linked PRIVATE). OpenSubdiv is the oracle of the tests and the rival of the
# benchmarks only: looked for only when they are built.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenMesh REQUIRED)
find_package(Threads REQUIRED)
find_package(TBB REQUIRED)
find_package(Ceres REQUIRED)
if(SUBDIV_BUILD_TESTS OR SUBDIV_BUILD_BENCH)
  # OpenSubdiv's CMake config is broken in Debian (names a static lib that is not shipped).
  find_library(OSD_CPU_LIBRARY osdCPU REQUIRED)
  find_path(OSD_INCLUDE_DIR opensubdiv/far/topologyRefiner.h REQUIRED)
  add_library(opensubdiv_cpu INTERFACE)
  target_link_libraries(opensubdiv_cpu INTERFACE ${OSD_CPU_LIBRARY})
  target_include_directories(opensubdiv_cpu SYSTEM INTERFACE ${OSD_INCLUDE_DIR})
endif()

# OpenMesh's imported targets differ across versions; wrap them.
add_library(openmesh_core INTERFACE)
if(TARGET OpenMeshCore)
  target_link_libraries(openmesh_core INTERFACE OpenMeshCore OpenMeshTools)
else()
  target_link_libraries(openmesh_core INTERFACE ${OPENMESH_LIBRARIES})
  target_include_directories(openmesh_core SYSTEM INTERFACE ${OPENMESH_INCLUDE_DIRS})
endif()
target_compile_definitions(openmesh_core INTERFACE _USE_MATH_DEFINES)

set(SUBDIV_SHARED_DIR "${PROJECT_SOURCE_DIR}/../shared" CACHE PATH "Shared read-only models and env maps")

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
# render_core and render_prt (no GL) whenever the CLI, the tests or the renderer need them; the GL
# library `render` with SUBDIV_BUILD_RENDER when its dependencies are present (cmake/render_deps.cmake).
include(${PROJECT_SOURCE_DIR}/cmake/render_deps.cmake)
if(SUBDIV_BUILD_APPS OR SUBDIV_BUILD_TESTS OR SUBDIV_BUILD_BENCH OR SUBDIV_BUILD_FUZZ OR SUBDIV_HAVE_RENDER)
  add_subdirectory(render)
endif()
# The Python module (python/): ON by default at the top level when pybind11 and Python are found.
# The sanitizer build turns it off (scripts/asan_build.sh: an ASan runtime cannot be preloaded
# into the interpreter in CI).
set(_subdiv_python_default OFF)
if(PROJECT_IS_TOP_LEVEL AND NOT SUBDIV_SANITIZE AND NOT SUBDIV_BUILD_FUZZ)
  find_package(Python3 QUIET COMPONENTS Interpreter Development.Module)
  if(Python3_FOUND)
    set(PYBIND11_FINDPYTHON ON)
    find_package(pybind11 CONFIG QUIET)
    if(pybind11_FOUND)
      set(_subdiv_python_default ON)
    endif()
  endif()
endif()
option(SUBDIV_BUILD_PYTHON "Build the Python module subdiv (pybind11, numpy)" ${_subdiv_python_default})
if(SUBDIV_BUILD_PYTHON)
  find_package(Python3 REQUIRED COMPONENTS Interpreter Development.Module)
  set(PYBIND11_FINDPYTHON ON)
  find_package(pybind11 CONFIG REQUIRED)
endif()
if(SUBDIV_BUILD_APPS OR SUBDIV_BUILD_TESTS OR SUBDIV_BUILD_FUZZ OR SUBDIV_BUILD_PYTHON)
  find_package(nlohmann_json 3 REQUIRED)
  find_package(CLI11 QUIET CONFIG)
  add_subdirectory(apps)
endif()
if(SUBDIV_BUILD_TESTS)
  enable_testing()
endif()
if(SUBDIV_BUILD_PYTHON)
  add_subdirectory(python)
endif()
# The umbrella target subdiv::subdiv (everything built) and the install rules (cmake/subdiv_install.cmake).
add_library(subdiv_all INTERFACE)
set_target_properties(subdiv_all PROPERTIES EXPORT_NAME subdiv)
target_link_libraries(subdiv_all INTERFACE mesh subdiv optimize)
if(TARGET render)
  target_link_libraries(subdiv_all INTERFACE render)
endif()
add_library(subdiv::subdiv ALIAS subdiv_all)
if(SUBDIV_INSTALL)
  include(${PROJECT_SOURCE_DIR}/cmake/subdiv_install.cmake)
endif()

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
