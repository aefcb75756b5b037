// `subdiv integrate`: the CLI's JSON against independent references: Gauss-Bonnet
// (2 pi chi), and area/volume of a finely refined limit mesh (brute force, polygon sums).
#include "cli_run.h"
#include "test_paths.h"

#include "mesh/mesh_io.h"
#include "subdiv/refine/refine.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sys/wait.h>

namespace {

using subdiv::test::CliRun;

CliRun run_integrate(const std::string& args) {
  return subdiv::test::run_subdiv("integrate " + args, subdiv::test::Stderr::Merge);
}

// Area and enclosed volume of the level-K limit mesh, fan-triangulated.
void refined_area_volume(const std::string& path, int level, double& area, double& volume) {
  subdiv::Polygons p = subdiv::refine_uniform(subdiv::read_mesh(path), level, {true});
  area = volume = 0;
  for (size_t f = 0; f < p.n_faces(); ++f) {
    const int* v = &p.face_vertices[p.face_offsets[f]];
    const auto& a = p.points[v[0]];
    for (int i = 1; i + 1 < p.face_size(f); ++i) {
      const auto& b = p.points[v[i]];
      const auto& c = p.points[v[i + 1]];
      double e1[3], e2[3], n[3];
      for (int k = 0; k < 3; ++k) e1[k] = b[k] - a[k], e2[k] = c[k] - a[k];
      n[0] = e1[1] * e2[2] - e1[2] * e2[1];
      n[1] = e1[2] * e2[0] - e1[0] * e2[2];
      n[2] = e1[0] * e2[1] - e1[1] * e2[0];
      area += 0.5 * std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
      volume += (a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) +
                 a[2] * (b[0] * c[1] - b[1] * c[0])) /
                6.0;
    }
  }
}

class CliIntegrate : public ::testing::Test {
 protected:
  void SetUp() override {
    if (subdiv::test::subdiv_binary().empty()) GTEST_SKIP() << "subdiv binary not built at " << subdiv::test::bin_dir();
  }
};

TEST_F(CliIntegrate, GaussBonnetAndBruteForceAreaVolume) {
  for (const char* name : {"cube.obj", "torus_grid.obj", "genus2.obj"}) {
    SCOPED_TRACE(name);
    const std::string path = subdiv::test::model(name);
    CliRun r = run_integrate("'" + path + "' --tol 1e-10 --json");
    ASSERT_EQ(r.status, 0) << r.out;
    auto j = nlohmann::json::parse(r.out);
    const int chi = j["euler_characteristic"].get<int>();
    const double K = j["integrals"]["K"]["value"].get<double>();
    EXPECT_NEAR(K, 2 * M_PI * chi, 1e-9);
    EXPECT_LE(j["gauss_bonnet_residual"].get<double>(), 1e-9);
    EXPECT_TRUE(j["closed"].get<bool>());
    // Brute force: the level-6 limit mesh's polygons converge to the limit surface with
    // error O(h^2); at 4^6 quads per face the relative gap is well under 1e-3.
    double area = 0, volume = 0;
    refined_area_volume(path, 6, area, volume);
    EXPECT_NEAR(j["integrals"]["area"]["value"].get<double>() / area, 1.0, 1e-3);
    EXPECT_NEAR(j["integrals"]["volume"]["value"].get<double>() / volume, 1.0, 1e-3);
    // The polygons are inscribed (slightly inside/smaller) for these convex-ish meshes: the
    // exact values must not be below the refined ones by more than rounding.
    EXPECT_GT(j["integrals"]["area"]["value"].get<double>(), area * (1 - 1e-9));
  }
}

TEST_F(CliIntegrate, BadInputIsOneLineAndExitOne) {
  CliRun r = run_integrate("'" + subdiv::test::model("no_such_mesh.obj") + "'");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.out.find("no_such_mesh.obj"), std::string::npos) << r.out;
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << r.out;
  r = run_integrate("'" + subdiv::test::model("cube.obj") + "' --tol -1");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.out.find("--tol"), std::string::npos) << r.out;
}

}  // namespace
