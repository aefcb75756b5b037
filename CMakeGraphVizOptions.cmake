# Options of `cmake --graphviz` for docs/images/architecture.png (scripts/architecture_graph.sh):
# the project's libraries and programs and the packages they link; tests, benchmarks and fuzz
# targets (one per file) are left out.
set(GRAPHVIZ_GRAPH_NAME "subdiv")
set(GRAPHVIZ_GENERATE_PER_TARGET FALSE)
set(GRAPHVIZ_GENERATE_DEPENDERS FALSE)
set(GRAPHVIZ_IGNORE_TARGETS ".*_test$" ".*_bench$" "^fuzz_.*" "GTest::.*" "benchmark::.*" "Threads::Threads"
    "openmesh_core" "opensubdiv_cpu" "OpenMeshTools" "Eigen3::Eigen" "TBB::tbb" "glm::glm" "nlohmann_json::nlohmann_json"
    "CLI11::CLI11" "-l.*" "/usr/.*" "PkgConfig::.*" "embree" "Ceres::ceres" "OpenMeshCore" "CGAL.*" "Boost::.*"
    "gflags" "glog::glog")
