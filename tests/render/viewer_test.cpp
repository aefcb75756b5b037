// The viewer starts under Xvfb, renders, obeys scripted keys and quits on `q`.
#include "cli_run.h"
#include "render/image.h"
#include "test_paths.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

using namespace subdiv;
namespace fs = std::filesystem;

namespace {
bool have_xvfb() { return test::run_command("command -v xvfb-run").status == 0; }
// `timeout` guards against a viewer that ignores `q`: it would exit 124, not 0.
test::RunResult run_viewer(const std::string& args) {
  return test::run_command("timeout 60 xvfb-run -a " + test::bin_dir() + "/subdiv-view " + args);
}
}  // namespace

TEST(Viewer, RendersAndQuitsOnScriptedKey) {
  if (!have_xvfb()) GTEST_SKIP() << "xvfb-run is not installed: the GLFW viewer needs an X server";
  std::string dir = test::temp_dir("viewer"), cube = test::write_test_cube(dir);
  auto plain = run_viewer(cube + " --size 160x120 --keys q --screenshot " + dir + "/plain.png");
  if (plain.output.find("no window") != std::string::npos) GTEST_SKIP() << plain.output;
  ASSERT_EQ(plain.status, 0) << plain.output;
  auto wired = run_viewer(cube + " --size 160x120 --keys wq --screenshot " + dir + "/wire.png");
  ASSERT_EQ(wired.status, 0) << wired.output;
  render::Image a = render::read_png(dir + "/plain.png"), b = render::read_png(dir + "/wire.png");
  EXPECT_EQ(a.width, 160);
  EXPECT_EQ(a.height, 120);
  // The `w` key turned the wireframe on: dark lines appear on the object.
  size_t changed = 0;
  for (size_t i = 0; i < a.rgba.size(); i += 4) changed += std::abs(int(a.rgba[i]) - int(b.rgba[i])) > 40;
  EXPECT_GT(changed, 100u);
  fs::remove_all(dir);
}

TEST(Viewer, FrameLimitStops) {
  if (!have_xvfb()) GTEST_SKIP() << "xvfb-run is not installed: the GLFW viewer needs an X server";
  std::string dir = test::temp_dir("viewer_frames"), cube = test::write_test_cube(dir);
  auto r = run_viewer(cube + " --size 96x96 --frames 3 --screenshot " + dir + "/f.png");
  if (r.output.find("no window") != std::string::npos) GTEST_SKIP() << r.output;
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_TRUE(fs::exists(dir + "/f.png"));
  fs::remove_all(dir);
}
