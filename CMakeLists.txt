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

option(SUBDIV_BUILD_TESTS "Build the GoogleTest suite" ON)
option(SUBDIV_BUILD_BENCH "Build the benchmarks" ON)
option(SUBDIV_BUILD_RENDER "Build the OpenGL renderer, render CLI and viewer" ON)

# --- third-party (Debian packages; see scripts/deps.txt) ---
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenMesh REQUIRED)
find_package(Threads REQUIRED)
find_package(TBB REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 QUIET CONFIG)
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
add_subdirectory(mesh)
add_subdirectory(subdiv)
add_subdirectory(optimize)
if(SUBDIV_BUILD_RENDER)
  add_subdirectory(render)
endif()
add_subdirectory(apps)

if(SUBDIV_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(SUBDIV_BUILD_BENCH)
  add_subdirectory(bench)
endif()
