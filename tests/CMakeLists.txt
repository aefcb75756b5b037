# One GoogleTest executable per tests/<layer>/<name>_test.cpp, linked to that layer's library.
include(GoogleTest)
find_package(GTest REQUIRED)
# Paths reach the tests as compile-time defaults (test_paths.cpp); SUBDIV_SOURCE_DIR,
# SUBDIV_SHARED_DIR and SUBDIV_BIN_DIR in the environment override them.
function(subdiv_add_tests layer libs)
  file(GLOB TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${layer}/*_test.cpp)
  foreach(src ${TEST_SOURCES})
    get_filename_component(name ${src} NAME_WE)
    add_executable(${name} ${src} ${CMAKE_CURRENT_SOURCE_DIR}/test_paths.cpp)
    target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
    target_link_libraries(${name} PRIVATE ${libs} GTest::gtest GTest::gtest_main)
    target_compile_definitions(${name} PRIVATE
      SUBDIV_DEFAULT_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
      SUBDIV_DEFAULT_SHARED_DIR="${SUBDIV_SHARED_DIR}"
      SUBDIV_DEFAULT_BIN_DIR="${CMAKE_BINARY_DIR}/bin")
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
  endforeach()
endfunction()
subdiv_add_tests(mesh "mesh")
subdiv_add_tests(subdiv "subdiv;opensubdiv_cpu")
subdiv_add_tests(optimize "optimize;subdiv;mesh;Ceres::ceres")
subdiv_add_tests(apps "mesh;subdiv;opensubdiv_cpu;nlohmann_json::nlohmann_json")
if(SUBDIV_BUILD_RENDER)
  subdiv_add_tests(render "render;mesh;subdiv")
endif()
