// `subdiv info`: JSON and text output against a brute-force count from the file's raw
// `v`/`f` lines, and --split-nonmanifold.
#include "cli_run.h"
#include "test_paths.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <sys/wait.h>

namespace {

using subdiv::test::CliRun;
using subdiv::test::subdiv_binary;

CliRun run(const std::string& args) { return subdiv::test::run_subdiv(args); }

struct Raw {
  int v = 0, e = 0, f = 0;
};
// Count `v` lines, `f` lines and distinct undirected edges of an OBJ with 1-based indices.
Raw raw_counts(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  Raw r;
  std::set<std::pair<int, int>> edges;
  while (std::getline(in, line)) {
    std::istringstream ls(line);
    std::string key;
    ls >> key;
    if (key == "v") ++r.v;
    if (key != "f") continue;
    ++r.f;
    std::vector<int> vs;
    std::string tok;
    while (ls >> tok) vs.push_back(std::stoi(tok.substr(0, tok.find('/'))));
    for (size_t i = 0; i < vs.size(); ++i) {
      int a = vs[i], b = vs[(i + 1) % vs.size()];
      edges.insert({std::min(a, b), std::max(a, b)});
    }
  }
  r.e = static_cast<int>(edges.size());
  return r;
}

}  // namespace

TEST(CliInfo, JsonCountsMatchBruteForce) {
  ASSERT_FALSE(subdiv_binary().empty()) << "the subdiv CLI is not built (target subdiv_cli)";
  for (const char* name : {"cube.obj", "torus_grid.obj", "genus2.obj", "plane_grid.obj", "ngons.obj"}) {
    const std::string path = subdiv::test::model(name);
    CliRun r = run("info --json '" + path + "'");
    ASSERT_EQ(r.status, 0) << name;
    auto j = nlohmann::json::parse(r.out);
    Raw raw = raw_counts(path);
    EXPECT_EQ(j["vertices"], raw.v) << name;
    EXPECT_EQ(j["edges"], raw.e) << name;
    EXPECT_EQ(j["faces"], raw.f) << name;
    EXPECT_EQ(j["euler_characteristic"], raw.v - raw.e + raw.f) << name;
    int faces_in_histogram = 0;
    for (auto& [k, n] : j["face_degrees"].items()) faces_in_histogram += n.get<int>();
    EXPECT_EQ(faces_in_histogram, raw.f) << name;
    EXPECT_EQ(j["manifold"], true);
  }
  auto torus = nlohmann::json::parse(run("info --json '" + subdiv::test::model("torus_grid.obj") + "'").out);
  EXPECT_EQ(torus["components"][0]["genus"], 1);
  auto genus2 = nlohmann::json::parse(run("info --json '" + subdiv::test::model("genus2.obj") + "'").out);
  EXPECT_EQ(genus2["components"][0]["genus"], 2);
  auto plane = nlohmann::json::parse(run("info --json '" + subdiv::test::model("plane_grid.obj") + "'").out);
  EXPECT_EQ(plane["boundary_loops"], 1);
  EXPECT_EQ(plane["bbox"]["min"][0], -1.0);
  EXPECT_EQ(plane["bbox"]["max"][1], 1.0);
}

TEST(CliInfo, TextOutput) {
  ASSERT_FALSE(subdiv_binary().empty()) << "the subdiv CLI is not built (target subdiv_cli)";
  CliRun r = run("info '" + subdiv::test::model("creased_cube.obj") + "'");
  ASSERT_EQ(r.status, 0);
  EXPECT_NE(r.out.find("vertices: 8"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("edges: 12"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("genus 0"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("creases: 5 edges (1 infinitely sharp), corners: 2"), std::string::npos) << r.out;
}

TEST(CliInfo, SplitNonmanifold) {
  ASSERT_FALSE(subdiv_binary().empty()) << "the subdiv CLI is not built (target subdiv_cli)";
  SUBDIV_REQUIRE_SHARED();
  const std::string path = subdiv::test::shared_dir() + "/models/opensubdiv/catmark_nonman_edge100.obj";
  EXPECT_EQ(run("info '" + path + "'").status, 1);
  CliRun r = run("info --json --split-nonmanifold '" + path + "'");
  ASSERT_EQ(r.status, 0);
  auto j = nlohmann::json::parse(r.out);
  // 100 quads use one edge, all in the same direction: all but the first get their own
  // copies of its 2 vertices.
  EXPECT_EQ(j["vertices"], 202 + 2 * 99);
  EXPECT_EQ(j["faces"], 100);
  EXPECT_EQ(j["components"].size(), 100u);
  EXPECT_FALSE(j["messages"].empty());
}
