# One GoogleTest executable per tests/<part>/<name>_test.cpp, linked to that part's library and
# to subdiv_test_support (tests/support: paths, the one CLI runner, small test meshes, the
# OpenSubdiv oracle builders; the benchmarks link it too).
#
# CTest labels: `unit` (no GPU stack needed), `gl` (render/gl: an OpenGL context, llvmpipe is
# enough) and `long` (test suites named *Long: minutes each, left out of CI and of
# scripts/test.sh; `ctest -L long` runs them).
include(GoogleTest)
find_package(GTest REQUIRED)


# Each part's tests share one precompiled header (GoogleTest, the Mesh with OpenMesh, the standard
# library): its first test builds it, the others reuse it (same libraries, so the same flags).
option(SUBDIV_TEST_PCH "Precompiled header for the tests (faster builds)" ON)
# The test drivers are compiled at -O1 whatever the build type: they are half of the build's
# files and their own loops are light; the libraries they test keep the build type's flags.
set(SUBDIV_TEST_OPT_FLAGS "-O1" CACHE STRING "Optimisation flags of the test drivers")
function(subdiv_add_tests part label libs)
  file(GLOB TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/*_test.cpp)
  set(pch_owner "")
  foreach(src ${TEST_SOURCES})
    get_filename_component(name ${src} NAME_WE)
    add_executable(${name} ${src})
    target_compile_options(${name} PRIVATE ${SUBDIV_TEST_OPT_FLAGS})
    if(SUBDIV_TEST_PCH)
      if(pch_owner)
        target_precompile_headers(${name} REUSE_FROM ${pch_owner})
      else()
        target_precompile_headers(${name} PRIVATE <gtest/gtest.h> <mesh/mesh.h> <algorithm> <cmath> <filesystem>
                                  <fstream> <string> <vector>)
        set(pch_owner ${name})
      endif()
    endif()
    target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/${part})
    target_link_libraries(${name} PRIVATE ${libs} subdiv_test_support GTest::gtest GTest::gtest_main)
    if(SUBDIV_HAVE_RENDER)
      target_compile_definitions(${name} PRIVATE SUBDIV_TEST_HAVE_RENDER=1)
    else()
      target_compile_definitions(${name} PRIVATE SUBDIV_TEST_HAVE_RENDER=0)
    endif()
    set(props LABELS ${label})
    if(name STREQUAL "viewer_test")  # xvfb-run -a: concurrent servers race over their lock files
      list(APPEND props RESOURCE_LOCK xvfb)
    endif()
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 TEST_FILTER "-*Long.*" PROPERTIES ${props})
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 TEST_FILTER "*Long.*" PROPERTIES LABELS long)
  endforeach()
endfunction()
subdiv_add_tests(mesh unit "mesh")
subdiv_add_tests(subdiv unit "subdiv;opensubdiv_cpu")
subdiv_add_tests(optimize unit "optimize;subdiv;mesh;Ceres::ceres")
subdiv_add_tests(apps unit "mesh;subdiv;render_prt;opensubdiv_cpu;nlohmann_json::nlohmann_json")
subdiv_add_tests(render/core unit "render_core;mesh;subdiv")
subdiv_add_tests(render/prt unit "render_prt;render_core;mesh;subdiv")
if(SUBDIV_HAVE_RENDER)
  subdiv_add_tests(render/gl gl "render;mesh;subdiv")
endif()
