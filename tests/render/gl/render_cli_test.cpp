// `subdiv render` and `subdiv sheet` end to end: images of the asked size, frames for
// --turntable, and bad input giving one line, exit 1 and no output file.
#include "cli_run.h"
#include "gl_test_context.h"
#include "render/core/image.h"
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
  auto r = test::run_shell(cli() + " render " + cube + " -o " + dir + "/out.png --size 96x64 --level 2 --cage --wire",
                           test::Stderr::Merge);
  ASSERT_EQ(r.status, 0) << r.out;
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
    auto r =
        test::run_shell(cli() + " render " + cube + " -o " + dir + "/t.png --size 64x64 " + args, test::Stderr::Merge);
    ASSERT_EQ(r.status, 0) << args << ": " << r.out;
    EXPECT_GT(luminance_stddev(render::read_png(dir + "/t.png")), 5.0) << args;
  }
  fs::remove_all(dir);
}

TEST(RenderCli, TurntableWritesNumberedFrames) {
  SUBDIV_REQUIRE_GL();
  std::string dir = test::temp_dir("cli_turn"), cube = test::write_test_cube(dir);
  auto r = test::run_shell(cli() + " render " + cube + " -o " + dir + "/spin.png --size 48x48 --turntable 3",
                           test::Stderr::Merge);
  ASSERT_EQ(r.status, 0) << r.out;
  for (int i = 0; i < 3; ++i) EXPECT_TRUE(fs::exists(dir + "/spin_00" + std::to_string(i) + ".png"));
  EXPECT_FALSE(fs::exists(dir + "/spin_003.png"));
  // The camera turns: frames differ.
  auto a = render::read_png(dir + "/spin_000.png"), b = render::read_png(dir + "/spin_001.png");
  EXPECT_NE(a.rgba, b.rgba);
  fs::remove_all(dir);
}

TEST(RenderCli, BadInputGivesOneLineAndNoFile) {
  std::string dir = test::temp_dir("cli_bad"), cube = test::write_test_cube(dir), out = dir + "/out.png";
  struct Case {
    std::string args, expect;
  };
  for (const Case& c :
       {Case{"--size 12", "--size"}, Case{"--shading prt", "needs --env"}, Case{"--shading glass", "unknown shading"},
        Case{"--shadows soft", "unknown shadow mode"}, Case{"--camera 1,2", "--camera"},
        Case{"--tolerance 2", "--tolerance"}, Case{"--tolerance 0.01 --level 2", "excludes"},
        Case{"--shading env", "--env"}, Case{"--level -1", "--level"}}) {
    auto r = test::run_shell(cli() + " render " + cube + " -o " + out + " " + c.args, test::Stderr::Merge);
    EXPECT_EQ(r.status, 1) << c.args << ": " << r.out;
    EXPECT_NE(r.out.find(c.expect), std::string::npos) << c.args << ": " << r.out;
    EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << c.args << ": " << r.out;
    EXPECT_FALSE(fs::exists(out)) << c.args;
  }
  auto r = test::run_shell(cli() + " render " + dir + "/missing.obj -o " + out, test::Stderr::Merge);
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.out.find("missing.obj"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(out));
  fs::remove_all(dir);
}

TEST(RenderCli, SheetHasSixPanels) {
  SUBDIV_REQUIRE_GL();
  std::string dir = test::temp_dir("cli_sheet"), cube = test::write_test_cube(dir);
  auto r = test::run_shell(cli() + " sheet " + cube + " -o " + dir + "/sheet.png --tile 64", test::Stderr::Merge);
  ASSERT_EQ(r.status, 0) << r.out;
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

// One curvature vocabulary (subdiv/tessellate/curvature_field.h): every field renders, on a
// linear or log scale and any colour map, and the contact sheet takes every field too (the
// colour bar's band at the right edge: tests/render/gl/legend_margin_test.cpp).
TEST(RenderCli, EveryCurvatureFieldRenders) {
  SUBDIV_REQUIRE_GL();
  std::string dir = test::temp_dir("cli_fields"), cube = test::write_test_cube(dir);
  for (const std::string field : {"mean", "gauss", "k1", "k2", "maxabs", "willmore", "conformal"}) {
    for (const std::string extra : {"", " --log --map magma"}) {
      const std::string out = dir + "/" + field + ".png";
      auto r = test::run_shell(
          cli() + " render " + cube + " -o " + out + " --size 96x96 --level 1 --shading curvature:" + field + extra,
          test::Stderr::Merge);
      ASSERT_EQ(r.status, 0) << field << extra << ": " << r.out;
      render::Image img = render::read_png(out);
      EXPECT_GT(luminance_stddev(img), 5.0) << field << extra;
      EXPECT_NE(r.out.find("colour range ["), std::string::npos) << r.out;  // says the range it used
      EXPECT_NE(r.out.find("wrote " + out + " (96 x 96)"), std::string::npos) << r.out;
    }
  }
  // An explicit range in either spelling is the range used, and is said so.
  for (const std::string range : {"0.5,2", "0.5:2"}) {
    auto r = test::run_shell(cli() + " render " + cube + " -o " + dir + "/r.png --size 64x64 --level 1 " +
                                 "--shading curvature:maxabs --range " + range,
                             test::Stderr::Merge);
    ASSERT_EQ(r.status, 0) << r.out;
    EXPECT_NE(r.out.find("colour range [0.5, 2]"), std::string::npos) << r.out;
  }
  auto bad = test::run_shell(cli() + " render " + cube + " -o " + dir + "/x.png --shading curvature:nope",
                             test::Stderr::Merge);
  EXPECT_EQ(bad.status, 1);
  EXPECT_NE(bad.out.find("mean, gauss, k1, k2, maxabs, willmore, conformal"), std::string::npos) << bad.out;
  auto sheet = test::run_shell(cli() + " sheet " + cube + " -o " + dir + "/sheet.png --tile 48 --field willmore",
                               test::Stderr::Merge);
  EXPECT_EQ(sheet.status, 0) << sheet.out;
  EXPECT_NE(sheet.out.find("wrote " + dir + "/sheet.png (144 x 96, 6 panels)"), std::string::npos) << sheet.out;
  auto ranged = test::run_shell(cli() + " sheet " + cube + " -o " + dir + "/sheet2.png --tile 48 --range 0,1 -q",
                                test::Stderr::Merge);
  EXPECT_EQ(ranged.status, 0) << ranged.out;
  EXPECT_EQ(ranged.out, "");
  auto bad_range = test::run_shell(cli() + " sheet " + cube + " -o " + dir + "/sheet3.png --tile 48 --range 1,0",
                                   test::Stderr::Merge);
  EXPECT_EQ(bad_range.status, 1);
  EXPECT_NE(bad_range.out.find("--range: expected MIN < MAX"), std::string::npos) << bad_range.out;
  EXPECT_FALSE(fs::exists(dir + "/sheet3.png"));
  fs::remove_all(dir);
}

// --percentile P (as `curvature` has it): the automatic range is the [P, 100 - P] percentiles by
// area over the limit surface, said so; a larger P gives a narrower range on the same model; bad
// values and --percentile with --range are refused with one line naming the option, exit 1, no
// image. The sheet takes it too.
TEST(RenderCli, PercentileSetsTheAutomaticRange) {
  SUBDIV_REQUIRE_GL();
  std::string dir = test::temp_dir("cli_percentile");
  const std::string model = test::model("creased_cube.obj");
  auto range_hi = [&](const std::string& extra, std::string& out) {
    auto r = test::run_shell(cli() + " render " + model + " -o " + dir + "/p.png --size 64x64 --shading curvature:mean" +
                                 extra,
                             test::Stderr::Merge);
    out = r.out;
    EXPECT_EQ(r.status, 0) << extra << ": " << r.out;
    double lo = 0, hi = 0;
    const size_t at = r.out.find("colour range [");
    if (at == std::string::npos || std::sscanf(r.out.c_str() + at, "colour range [%lf, %lf]", &lo, &hi) != 2) return 0.0;
    EXPECT_DOUBLE_EQ(lo, -hi) << "a signed field's range is symmetric";
    return hi;
  };
  std::string out1, out10, out0;
  const double hi1 = range_hi("", out1), hi10 = range_hi(" --percentile 10", out10), hi0 = range_hi(" --percentile 0", out0);
  EXPECT_NE(out1.find("percentiles 1 to 99 by area over the limit surface"), std::string::npos) << out1;
  EXPECT_NE(out10.find("percentiles 10 to 90 by area over the limit surface"), std::string::npos) << out10;
  EXPECT_GT(hi1, 0.0);
  EXPECT_LT(hi10, hi1);
  EXPECT_GE(hi0, hi1);
  for (const std::string& bad : std::vector<std::string>{" --percentile 50", " --percentile -1", " --percentile abc", " --percentile nan",
                                " --percentile 5 --range -1,1"}) {
    const std::string png = dir + "/bad.png";
    auto r = test::run_shell(cli() + " render " + model + " -o " + png + " --size 32x32 --shading curvature:mean" + bad,
                             test::Stderr::Merge);
    EXPECT_EQ(r.status, 1) << bad << ": " << r.out;
    EXPECT_NE(r.out.find("--percentile"), std::string::npos) << bad << ": " << r.out;
    EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << bad << ": " << r.out;
    EXPECT_FALSE(fs::exists(png)) << bad;
    auto s = test::run_shell(cli() + " sheet " + model + " -o " + png + " --tile 32" + bad, test::Stderr::Merge);
    EXPECT_EQ(s.status, 1) << bad << ": " << s.out;
    EXPECT_NE(s.out.find("--percentile"), std::string::npos) << bad << ": " << s.out;
    EXPECT_FALSE(fs::exists(png)) << bad;
  }
  auto sheet = test::run_shell(cli() + " sheet " + model + " -o " + dir + "/s.png --tile 48 --percentile 5 -q",
                               test::Stderr::Merge);
  EXPECT_EQ(sheet.status, 0) << sheet.out;
  EXPECT_TRUE(fs::exists(dir + "/s.png"));
  fs::remove_all(dir);
}
