// `subdiv render` and `subdiv sheet` end to end: images of the asked size, frames for
// --turntable, and bad input giving one line, exit 1 and no output file.
#include "cli_run.h"
#include "gl_test_context.h"
#include "render/image.h"
#include "test_paths.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

using namespace subdiv;
namespace fs = std::filesystem;

namespace {
std::string cli() { return subdiv::test::bin_dir() + "/subdiv"; }

double luminance_stddev(const render::Image& img) {
  double s = 0, s2 = 0, n = double(img.width) * img.height;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      double l = (img.at(x, y)[0] + img.at(x, y)[1] + img.at(x, y)[2]) / 3.0;
      s += l, s2 += l * l;
    }
  return std::sqrt(std::max(0.0, s2 / n - (s / n) * (s / n)));
}
}  // namespace

TEST(RenderCli, WritesPngOfRequestedSize) {
  SUBDIV_REQUIRE_GL();
  std::string dir = test::temp_dir("cli_size"), cube = test::write_test_cube(dir);
  auto r = test::run_command(cli() + " render " + cube + " -o " + dir + "/out.png --size 96x64 --level 2 --cage --wire");
  ASSERT_EQ(r.status, 0) << r.output;
  render::Image img = render::read_png(dir + "/out.png");
  EXPECT_EQ(img.width, 96);
  EXPECT_EQ(img.height, 64);
  EXPECT_GT(luminance_stddev(img), 5.0);
  fs::remove_all(dir);
}

TEST(RenderCli, ToleranceAndCurvatureRender) {
  SUBDIV_REQUIRE_GL();
  std::string dir = test::temp_dir("cli_tol"), cube = test::write_test_cube(dir);
  for (std::string args : {"--tolerance 0.01", "--tolerance 0.01 --shading curvature:gaussian",
                           "--level 1 --shading curvature:k1 --range -1,2"}) {
    auto r = test::run_command(cli() + " render " + cube + " -o " + dir + "/t.png --size 64x64 " + args);
    ASSERT_EQ(r.status, 0) << args << ": " << r.output;
    EXPECT_GT(luminance_stddev(render::read_png(dir + "/t.png")), 5.0) << args;
  }
  fs::remove_all(dir);
}

TEST(RenderCli, TurntableWritesNumberedFrames) {
  SUBDIV_REQUIRE_GL();
  std::string dir = test::temp_dir("cli_turn"), cube = test::write_test_cube(dir);
  auto r = test::run_command(cli() + " render " + cube + " -o " + dir + "/spin.png --size 48x48 --turntable 3");
  ASSERT_EQ(r.status, 0) << r.output;
  for (int i = 0; i < 3; ++i) EXPECT_TRUE(fs::exists(dir + "/spin_00" + std::to_string(i) + ".png"));
  EXPECT_FALSE(fs::exists(dir + "/spin_003.png"));
  // The camera turns: frames differ.
  auto a = render::read_png(dir + "/spin_000.png"), b = render::read_png(dir + "/spin_001.png");
  EXPECT_NE(a.rgba, b.rgba);
  fs::remove_all(dir);
}

TEST(RenderCli, BadInputGivesOneLineAndNoFile) {
  std::string dir = test::temp_dir("cli_bad"), cube = test::write_test_cube(dir), out = dir + "/out.png";
  struct Case { std::string args, expect; };
  for (const Case& c : {Case{"--size 12", "--size"}, Case{"--shading prt", "not available yet"},
                        Case{"--shading glass", "unknown shading"}, Case{"--shadows soft", "unknown shadow mode"},
                        Case{"--camera 1,2", "--camera"}, Case{"--tolerance 2", "--tolerance"}, Case{"--tolerance 0.01 --level 2", "excludes"},
                        Case{"--shading env", "--env"}, Case{"--level -1", "--level"}}) {
    auto r = test::run_command(cli() + " render " + cube + " -o " + out + " " + c.args);
    EXPECT_EQ(r.status, 1) << c.args << ": " << r.output;
    EXPECT_NE(r.output.find(c.expect), std::string::npos) << c.args << ": " << r.output;
    EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << c.args << ": " << r.output;
    EXPECT_FALSE(fs::exists(out)) << c.args;
  }
  auto r = test::run_command(cli() + " render " + dir + "/missing.obj -o " + out);
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.output.find("missing.obj"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(out));
  fs::remove_all(dir);
}

TEST(RenderCli, SheetHasSixPanels) {
  SUBDIV_REQUIRE_GL();
  std::string dir = test::temp_dir("cli_sheet"), cube = test::write_test_cube(dir);
  auto r = test::run_command(cli() + " sheet " + cube + " -o " + dir + "/sheet.png --tile 64");
  ASSERT_EQ(r.status, 0) << r.output;
  render::Image img = render::read_png(dir + "/sheet.png");
  EXPECT_EQ(img.width, 3 * 64);
  EXPECT_EQ(img.height, 2 * 64);
  // Every panel shows something (the object over a background).
  for (int p = 0; p < 6; ++p) {
    render::Image tile(64, 64);
    for (int y = 0; y < 64; ++y)
      for (int x = 0; x < 64; ++x) std::copy_n(img.at((p % 3) * 64 + x, (p / 3) * 64 + y), 4, tile.at(x, y));
    EXPECT_GT(luminance_stddev(tile), 5.0) << "panel " << p;
  }
  fs::remove_all(dir);
}
