// `subdiv integrate` exit status and report on piecewise-smooth limits: the creased cube (an
// infinitely sharp crease and corner of sharpness 10) gets the generalised Gauss-Bonnet terms
// (kg along both sides of the crease, corner angles); an integral that is not finite or did not
// converge gives exit 3 with the reason naming the faces (and the vertex whose corner angle did
// not converge), or 0 with --allow-unconverged.
#include "cli_run.h"
#include "test_paths.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>

using namespace subdiv;

TEST(CliIntegrateStatus, SharpFeaturesAndConvergence) {
  ASSERT_FALSE(test::subdiv_binary().empty());
  const std::string cube = "'" + test::model("creased_cube.obj") + "'";
  const test::CliRun r = test::run_subdiv("integrate " + cube + " --tol 1e-6 --json", test::Stderr::Capture);
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_TRUE(j["gauss_bonnet_residual"].is_number()) << r.out;
  const auto& gb = j["gauss_bonnet"];
  EXPECT_EQ(gb["crease_edges"].get<int>(), 1) << r.out;   // edge 0-4
  EXPECT_EQ(gb["dart_vertices"].get<int>(), 1) << r.out;  // its end at vertex 4
  EXPECT_EQ(gb["chi_pieces"].get<int>(), 1) << r.out;     // chi 2 - chi(G) 1: a slit sphere
  EXPECT_NEAR(gb["two_pi_chi"].get<double>(), 2 * M_PI, 1e-15);
  EXPECT_NEAR(gb["total"].get<double>(),
              gb["int_K_dA"].get<double>() + gb["int_kg_ds_creases"].get<double>() +
                  gb["int_kg_ds_boundary"].get<double>() + gb["corner_angles"].get<double>(),
              1e-12);
  // The corner's angle comes from the sector eigen-analysis (one piece corner). The surface
  // integrals do not converge: H^2 and k1^2+k2^2 diverge at the sharpness-10 corner (before,
  // this printed "converged: no" and exited 0), and int K dA is not resolved in the corner's
  // middle face (its ring tiles fold): both said, with where. So the identity does not close
  // either, and gauss_bonnet.converged says so with the residual.
  EXPECT_FALSE(gb["converged"].get<bool>()) << r.out;
  ASSERT_FALSE(gb["unconverged"].empty()) << r.out;
  EXPECT_NE(gb["unconverged"].back().get<std::string>().find("residual"), std::string::npos) << r.out;
  EXPECT_EQ(gb["sector_wedges"].get<int>(), 1) << r.out;
  EXPECT_FALSE(j["converged"].get<bool>()) << r.out;
  EXPECT_EQ(r.status, 3) << r.err;
  EXPECT_NE(r.err.find("not converged"), std::string::npos) << r.err;
  const std::string why = j["unconverged_reason"].get<std::string>();
  EXPECT_NE(why.find("H2 has error estimate"), std::string::npos) << r.out;
  EXPECT_NE(why.find("K has error estimate"), std::string::npos) << r.out;
  EXPECT_NE(why.find("largest at face 0"), std::string::npos) << why;  // where: a face at the corner
  EXPECT_NE(why.find("do not shrink (the integral diverges at the vertex)"), std::string::npos) << why;
  EXPECT_EQ(test::run_subdiv("integrate " + cube + " --tol 1e-6 --json --allow-unconverged").status, 0);
  const test::CliRun text = test::run_subdiv("integrate " + cube + " --tol 1e-6 --allow-unconverged");
  EXPECT_EQ(text.status, 0);
  EXPECT_NE(text.out.find("int kg ds, creases (2 sides):"), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("2 pi chi(pieces):"), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("converged: no: "), std::string::npos) << text.out;
  // A smooth closed mesh converges: exit 0 and a residual.
  const test::CliRun smooth = test::run_subdiv("integrate '" + test::model("cube.obj") + "' --tol 1e-10 --json");
  EXPECT_EQ(smooth.status, 0);
  EXPECT_LE(nlohmann::json::parse(smooth.out)["gauss_bonnet_residual"].get<double>(), 1e-9);
}

// A flat open grid (interpolateboundary edge-only, the default: smooth corners): the identity
// closes (exit 0) with the boundary term alone, the boundary being a closed convex plane curve
// whose tangent turns once: int kg ds = 2 pi, int K dA = 0, no corner.
TEST(CliIntegrateStatus, OpenSurfaceGaussBonnetTerms) {
  const test::CliRun r = test::run_subdiv("integrate '" + test::model("plane_grid.obj") + "' --tol 1e-10 --json");
  ASSERT_EQ(r.status, 0) << r.out;
  const auto gb = nlohmann::json::parse(r.out)["gauss_bonnet"];
  EXPECT_EQ(gb["boundary_edges"].get<int>(), 16);
  EXPECT_EQ(gb["chi_pieces"].get<int>(), 1);
  EXPECT_NEAR(gb["int_kg_ds_boundary"].get<double>(), 2 * M_PI, 1e-10);
  EXPECT_NEAR(gb["int_K_dA"].get<double>(), 0.0, 1e-12);
  EXPECT_EQ(gb["corner_angles"].get<double>(), 0.0);
  EXPECT_LE(gb["residual"].get<double>(), 1e-9) << r.out;
}

// Work that does not converge stops at a stated budget: --max-evaluations caps the limit-surface
// evaluations, the report says the budget was reached (exit 3, budget_reached in the JSON) and
// the error estimates cover what was left unrefined (they are not small).
TEST(CliIntegrateStatus, EvaluationBudgetStopsAndSaysSo) {
  ASSERT_FALSE(test::subdiv_binary().empty());
  const std::string body = "'" + test::model("panel_body.obj") + "'";
  const test::CliRun r =
      test::run_subdiv("integrate " + body + " --max-evaluations 200000 --json", test::Stderr::Capture);
  EXPECT_EQ(r.status, 3) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_TRUE(j["budget_reached"].get<bool>());
  EXPECT_LE(j["evaluation_points"].get<long>(), 200000 + 2000000);  // patches in flight finish a square
  EXPECT_NE(j["unconverged_reason"].get<std::string>().find("evaluation budget (--max-evaluations) was reached"),
            std::string::npos);
  EXPECT_GT(j["integrals"]["area"]["error_estimate"].get<double>(), 1e-3);
  const test::CliRun bad = test::run_subdiv("integrate " + body + " --max-evaluations 10", test::Stderr::Capture);
  EXPECT_EQ(bad.status, 1);
  EXPECT_NE(bad.err.find("--max-evaluations"), std::string::npos) << bad.err;
}
