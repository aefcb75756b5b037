// A build without the renderer (SUBDIV_BUILD_RENDER=OFF, as the sanitizer build in CI is) still
// has `render` and `sheet`: asking for them says why they cannot run, exits 1 and writes nothing.
// (With the renderer they are tested in tests/render/gl/render_cli_test.cpp.)
#include "cli_run.h"
#include "test_paths.h"

#include <gtest/gtest.h>

#include <filesystem>

namespace subdiv {
namespace {

TEST(CliNoRenderer, RenderAndSheetSayWhy) {
  if (SUBDIV_TEST_HAVE_RENDER) GTEST_SKIP() << "this build has the renderer (see render_cli_test)";
  const std::string dir = test::temp_dir("no_renderer"), cube = test::write_test_cube(dir);
  for (const std::string cmd : {"render", "sheet"}) {
    const std::string out = dir + "/" + cmd + ".png";
    const test::CliRun r = test::run_subdiv(cmd + " '" + cube + "' -o '" + out + "'", test::Stderr::Capture);
    EXPECT_EQ(r.status, 1) << cmd;
    EXPECT_NE(r.err.find("subdiv " + cmd + ": this build has no renderer"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("SUBDIV_BUILD_RENDER"), std::string::npos) << r.err;
    EXPECT_FALSE(std::filesystem::exists(out));
  }
  // The geometry commands are all there, `curvature` with its legend (render_core needs no GL).
  const test::CliRun c = test::run_subdiv("curvature '" + cube + "' --field willmore --grid 2 -o '" + dir + "/c.ply'");
  EXPECT_EQ(c.status, 0);
  EXPECT_TRUE(std::filesystem::exists(dir + "/c-legend.png"));
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace subdiv
