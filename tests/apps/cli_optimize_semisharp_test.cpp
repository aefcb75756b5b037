// Fairing on semi-sharp models (issue 21, requirement 4): the fixed quadrature follows the same
// sub-patch decomposition as `integrate`, so the two agree on creased shapes, the run exits 0,
// lowers the target energy as `integrate` measures it, and keeps every tag.
// Before: smooth on catmark_cube_creases1 saw thin plate 931.6 in its quadrature against 913.5
// from integrate (2%), halved the cube's area and stopped with quadrature_mismatch.
#include "cli_run.h"
#include "mesh/mesh_io.h"
#include "test_paths.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>
#include <string>

namespace test = subdiv::test;

namespace {

int tag_count(const std::string& path) {
  subdiv::ReadOptions ro;
  ro.warn = [](const std::string&) {};
  const subdiv::Mesh m = subdiv::read_mesh(path, ro);
  int n = 0;
  for (double s : m.edge_sharpness) n += s > 0;
  for (double s : m.vertex_sharpness) n += s > 0;
  return n;
}

void smooth_keeps_tags_and_lowers(const std::string& name) {
  const std::string in = test::shared_dir() + "/models/opensubdiv/" + name + ".obj";
  const std::string dir = test::temp_dir("optimize_semisharp_" + name);
  const std::string out = dir + "/out.obj", rep = dir + "/r.json";
  const test::CliRun r =
      test::run_subdiv("smooth '" + in + "' -q -o " + out + " --report " + rep, test::Stderr::Capture);
  ASSERT_EQ(r.status, 0) << name << ": " << r.out << r.err;
  std::ifstream f(rep);
  const auto j = nlohmann::json::parse(f);
  const auto& before = j["energies_before"];
  const auto& after = j["energies_after"];
  EXPECT_TRUE(before["converged"].get<bool>()) << name;
  EXPECT_TRUE(after["converged"].get<bool>()) << name;
  EXPECT_LT(after["thinplate"].get<double>(), before["thinplate"].get<double>()) << name;
  // The fixed quadrature (order 4 per sub-patch) against integrate, both on the input: 6e-5 on
  // cube_creases1, 2.4e-4 on pyramid_creases0 (was 2e-2 on cube_creases1).
  const double q = j["quadrature"]["terms_before"]["thinplate"].get<double>();
  const double e = before["thinplate"].get<double>();
  EXPECT_LE(std::abs(q - e), 5e-4 * std::abs(e)) << name << ": quadrature " << q << ", integrate " << e;
  EXPECT_EQ(j["status"].get<std::string>(), "converged") << name;
  EXPECT_EQ(tag_count(out), tag_count(in)) << name;
  // Area stays (fidelity holds the shape): within 1% of the input's.
  EXPECT_NEAR(after["area"].get<double>(), before["area"].get<double>(), 1e-2 * before["area"].get<double>());
}

}  // namespace

TEST(CliOptimizeSemiSharp, SmoothOnCreasedCubesKeepsTagsAndLowersTheEnergy) {
  SUBDIV_REQUIRE_SHARED();
  SUBDIV_SKIP_UNDER_SANITIZERS("two fairing runs on iterated faces; fairing runs instrumented in CliOptimize");
  smooth_keeps_tags_and_lowers("catmark_cube_creases1");
  smooth_keeps_tags_and_lowers("catmark_pyramid_creases0");
}
