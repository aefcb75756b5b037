# subdiv_test_support: what the tests and the benchmarks share.
#   test_paths   the source, shared-material and binary folders (compile-time defaults;
#                SUBDIV_SOURCE_DIR, SUBDIV_SHARED_DIR, SUBDIV_BIN_DIR override them)
#   cli_run.h    the one runner of the CLI/viewer from tests (popen, exit status, stderr)
#   test_mesh.h  small meshes built in code
#   far_refiner  OpenSubdiv Far refiners for our meshes (the oracle of tests, the rival of benchmarks)
add_library(subdiv_test_support STATIC test_paths.cpp far_refiner.cpp
            test_paths.h cli_run.h test_mesh.h far_refiner.h)
target_include_directories(subdiv_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(subdiv_test_support PUBLIC mesh opensubdiv_cpu)
target_compile_definitions(subdiv_test_support PRIVATE
  SUBDIV_DEFAULT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  SUBDIV_DEFAULT_SHARED_DIR="${SUBDIV_SHARED_DIR}"
  SUBDIV_DEFAULT_BIN_DIR="${PROJECT_BINARY_DIR}/bin")
