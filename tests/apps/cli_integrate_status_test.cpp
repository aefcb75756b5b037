// `subdiv integrate` exit status and report on piecewise-smooth limits: the creased cube (an
// infinitely sharp crease and corner of sharpness 10) has curvature concentrated on its crease
// curves, so the smooth Gauss-Bonnet residual is reported as not applicable; an integral that
// is not finite or did not converge gives exit 3 with the reason, or 0 with --allow-unconverged.
#include "cli_run.h"
#include "test_paths.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>


using namespace subdiv;

TEST(CliIntegrateStatus, SharpFeaturesAndConvergence) {
  ASSERT_FALSE(test::subdiv_binary().empty());
  const std::string cube = "'" + test::model("creased_cube.obj") + "'";
  const test::CliRun r = test::run_subdiv("integrate " + cube + " --tol 1e-6 --json", test::Stderr::Capture);
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_TRUE(j["gauss_bonnet_residual"].is_null()) << r.out;
  // The sharpness-10 corner makes H^2 and k1^2+k2^2 diverge (about 6e29 with an error estimate of
  // 20 %): before, this printed "converged: no" and exited 0.
  EXPECT_FALSE(j["converged"].get<bool>()) << r.out;
  EXPECT_EQ(r.status, 3) << r.err;
  EXPECT_NE(r.err.find("not converged"), std::string::npos) << r.err;
  EXPECT_NE(j["unconverged_reason"].get<std::string>().find("H2 has error estimate"), std::string::npos) << r.out;
  EXPECT_EQ(test::run_subdiv("integrate " + cube + " --tol 1e-6 --json --allow-unconverged").status, 0);
  const test::CliRun text = test::run_subdiv("integrate " + cube + " --tol 1e-6 --allow-unconverged");
  EXPECT_NE(text.out.find("gauss-bonnet residual: not applicable"), std::string::npos) << text.out;
  // A smooth closed mesh converges: exit 0 and a residual.
  const test::CliRun smooth = test::run_subdiv("integrate '" + test::model("cube.obj") + "' --tol 1e-10 --json");
  EXPECT_EQ(smooth.status, 0);
  EXPECT_LE(nlohmann::json::parse(smooth.out)["gauss_bonnet_residual"].get<double>(), 1e-9);
}
