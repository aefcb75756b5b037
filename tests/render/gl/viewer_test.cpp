// The viewer starts under Xvfb, renders, obeys scripted keys and quits on `q`.
#include "cli_run.h"
#include "render/core/image.h"
#include "test_paths.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

using namespace subdiv;
namespace fs = std::filesystem;

namespace {
bool have_xvfb() { return test::run_shell("command -v xvfb-run", test::Stderr::Merge).status == 0; }
// `timeout` guards against a viewer that ignores `q`: it would exit 124, not 0.
test::CliRun run_viewer(const std::string& args) {
  return test::run_shell("timeout 60 xvfb-run -a " + test::bin_dir() + "/subdiv-view " + args, test::Stderr::Merge);
}
}  // namespace

TEST(Viewer, RendersAndQuitsOnScriptedKey) {
  if (!have_xvfb()) GTEST_SKIP() << "xvfb-run is not installed: the GLFW viewer needs an X server";
  std::string dir = test::temp_dir("viewer"), cube = test::write_test_cube(dir);
  auto plain = run_viewer(cube + " --size 160x120 --keys q --screenshot " + dir + "/plain.png");
  if (plain.out.find("no window") != std::string::npos) GTEST_SKIP() << plain.out;
  ASSERT_EQ(plain.status, 0) << plain.out;
  auto wired = run_viewer(cube + " --size 160x120 --keys wq --screenshot " + dir + "/wire.png");
  ASSERT_EQ(wired.status, 0) << wired.out;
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
  if (r.out.find("no window") != std::string::npos) GTEST_SKIP() << r.out;
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_TRUE(fs::exists(dir + "/f.png"));
  fs::remove_all(dir);
}

// A key script without a quit key ends by itself (keys, then 3 frames: --stats counts them) and
// leaves its screenshot; a screenshot name that is not .png is refused before a window opens;
// --help lists the keys and mouse actions.
TEST(Viewer, KeyScriptEndsByItselfAndScreenshotsArePng) {
  if (!have_xvfb()) GTEST_SKIP() << "xvfb-run is not installed: the GLFW viewer needs an X server";
  std::string dir = test::temp_dir("viewer_script"), cube = test::write_test_cube(dir);
  auto r = run_viewer(cube + " --size 96x96 --keys +w --stats --screenshot " + dir + "/s.png");
  if (r.out.find("no window") != std::string::npos) GTEST_SKIP() << r.out;
  ASSERT_EQ(r.status, 0) << r.out;  // not the 124 of `timeout`
  EXPECT_TRUE(fs::exists(dir + "/s.png"));
  int frames = -1;
  const auto at = r.out.find("subdiv-view stats: frames ");
  if (at != std::string::npos) std::sscanf(r.out.c_str() + at, "subdiv-view stats: frames %d", &frames);
  EXPECT_EQ(frames, 5) << r.out;
  auto jpg = run_viewer(cube + " --size 96x96 --keys q --screenshot " + dir + "/s.jpg");
  EXPECT_EQ(jpg.status, 1);
  EXPECT_NE(jpg.out.find("screenshots are PNG"), std::string::npos) << jpg.out;
  EXPECT_FALSE(fs::exists(dir + "/s.jpg"));
  auto help = test::run_shell(test::bin_dir() + "/subdiv-view --help", test::Stderr::Merge);
  EXPECT_EQ(help.status, 0);
  for (const char* part : {"Keys:", "c cage", "q or Esc quit", "Mouse: left drag orbits", "wheel zooms"})
    EXPECT_NE(help.out.find(part), std::string::npos) << part;
  fs::remove_all(dir);
}

namespace {
struct ViewerStats {
  int frames = -1, interactive = -1, refined = -1, samples = -1, idle = -1;
};
ViewerStats parse_stats(const std::string& out) {
  ViewerStats s;
  auto at = out.find("subdiv-view stats:");
  if (at != std::string::npos)
    std::sscanf(out.c_str() + at,
                "subdiv-view stats: frames %d, interactive (1x) renders %d, refined (%dx) renders %d, idle frames %d",
                &s.frames, &s.interactive, &s.samples, &s.refined, &s.idle);
  return s;
}
}  // namespace

// Progressive anti-aliasing: a frame renders the scene only when the picture changed (at 1
// sample a pixel), the first unchanged frame renders it once at full MSAA, later unchanged
// frames render nothing. Scripted keys start at frame 0; '.' is a frame without a key.
//   frame 0 first image (1x), 1 'w' (1x), 2 still (4x), 3 idle, 4 'l' light (1x), 5 still (4x), 6-9 idle.
TEST(Viewer, RefinesOncePerStillPeriodAndIdlesAfter) {
  if (!have_xvfb()) GTEST_SKIP() << "xvfb-run is not installed: the GLFW viewer needs an X server";
  std::string dir = test::temp_dir("viewer_progressive"), cube = test::write_test_cube(dir);
  auto r = run_viewer(cube + " --size 96x96 --keys .w..l --frames 10 --stats --screenshot " + dir + "/p.png");
  if (r.out.find("no window") != std::string::npos) GTEST_SKIP() << r.out;
  ASSERT_EQ(r.status, 0) << r.out;
  ViewerStats s = parse_stats(r.out);
  EXPECT_EQ(s.frames, 10) << r.out;
  EXPECT_EQ(s.samples, 4) << r.out;
  EXPECT_EQ(s.interactive, 3) << r.out;  // the first frame, 'w', 'l'
  EXPECT_EQ(s.refined, 2) << r.out;      // one per still period; the screenshot reuses the last
  EXPECT_EQ(s.idle, 5) << r.out;         // frames 3, 6, 7, 8, 9: no scene render
  fs::remove_all(dir);
}

// The screenshot is a full-MSAA frame even when the last frame was a moving (1x) one: the
// same state saved right after a change and after idle frames gives the same image, and it
// differs from a one-sample render (--samples 1) along the silhouette.
TEST(Viewer, ScreenshotIsFullMsaa) {
  if (!have_xvfb()) GTEST_SKIP() << "xvfb-run is not installed: the GLFW viewer needs an X server";
  std::string dir = test::temp_dir("viewer_msaa"), cube = test::write_test_cube(dir);
  auto moving = run_viewer(cube + " --size 128x96 --keys .L --frames 2 --stats --screenshot " + dir + "/moving.png");
  if (moving.out.find("no window") != std::string::npos) GTEST_SKIP() << moving.out;
  ASSERT_EQ(moving.status, 0) << moving.out;
  ViewerStats s = parse_stats(moving.out);
  EXPECT_EQ(s.interactive, 2) << moving.out;
  EXPECT_EQ(s.refined, 1) << moving.out;  // rendered for the screenshot
  auto still = run_viewer(cube + " --size 128x96 --keys .L --frames 6 --screenshot " + dir + "/still.png");
  ASSERT_EQ(still.status, 0) << still.out;
  auto one =
      run_viewer(cube + " --size 128x96 --keys .L --frames 6 --samples 1 --stats --screenshot " + dir + "/one.png");
  ASSERT_EQ(one.status, 0) << one.out;
  ViewerStats o = parse_stats(one.out);  // 1 sample: every render is already final
  EXPECT_EQ(o.interactive, 0) << one.out;
  EXPECT_EQ(o.refined, 2) << one.out;
  EXPECT_EQ(o.idle, 4) << one.out;
  render::Image a = render::read_png(dir + "/moving.png"), b = render::read_png(dir + "/still.png"),
                c = render::read_png(dir + "/one.png");
  ASSERT_EQ(a.rgba.size(), b.rgba.size());
  ASSERT_EQ(a.rgba.size(), c.rgba.size());
  size_t differ_ab = 0, differ_ac = 0;
  for (size_t i = 0; i < a.rgba.size(); ++i) {
    differ_ab += std::abs(int(a.rgba[i]) - int(b.rgba[i])) > 2;
    differ_ac += std::abs(int(a.rgba[i]) - int(c.rgba[i])) > 8;
  }
  EXPECT_EQ(differ_ab, 0u);
  EXPECT_GT(differ_ac, 30u);  // anti-aliased edges
  fs::remove_all(dir);
}

// `subdiv-view --frames DIR` plays the iterates of `subdiv optimize --frames DIR`: k steps
// forward, j back, with curvature colours.
TEST(Viewer, PlaysTheFramesOfAFairingRun) {
  if (!have_xvfb()) GTEST_SKIP() << "xvfb-run is not installed: the GLFW viewer needs an X server";
  std::string dir = test::temp_dir("viewer_run");
  auto opt = test::run_shell(test::bin_dir() + "/subdiv optimize " + test::model("genus2.obj") +
                                 " --energy willmore=1 --max-iter 4 --allow-unconverged -q -o " + dir +
                                 "/out.obj --frames " + dir + "/frames",
                             test::Stderr::Merge);
  ASSERT_EQ(opt.status, 0) << opt.out;
  int n = 0;
  for (const auto& e : fs::directory_iterator(dir + "/frames")) n += e.path().extension() == ".obj";
  ASSERT_GE(n, 3);
  auto r =
      run_viewer("--frames " + dir + "/frames --size 160x120 --keys kkkjq --stats --screenshot " + dir + "/run.png");
  if (r.out.find("no window") != std::string::npos) GTEST_SKIP() << r.out;
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("showing frame 3 of " + std::to_string(n)), std::string::npos) << r.out;
  EXPECT_TRUE(fs::exists(dir + "/run.png"));
  auto bad = run_viewer("--frames " + dir + "/nothing-here --size 96x96 --keys q");
  EXPECT_EQ(bad.status, 1) << bad.out;
  EXPECT_NE(bad.out.find("not a folder"), std::string::npos) << bad.out;
  fs::remove_all(dir);
}

// PRT in the viewer: the precompute runs (synchronously in scripted runs) and the relit surface
// shows; the lights basis needs no map. A light turned by 'e' (environment rotation) does not
// apply to lights, so the picture stays; the image is lit, not black.
TEST(Viewer, PrtShadingRelightsTheSurface) {
  if (!have_xvfb()) GTEST_SKIP() << "xvfb-run is not installed: the GLFW viewer needs an X server";
  std::string dir = test::temp_dir("viewer_prt"), cube = test::write_test_cube(dir);
  auto r = run_viewer(cube + " --size 96x96 --shading prt --basis lights:6 --prt-samples 128 --frames 3 --screenshot " +
                      dir + "/prt.png");
  if (r.out.find("no window") != std::string::npos) GTEST_SKIP() << r.out;
  ASSERT_EQ(r.status, 0) << r.out;
  const render::Image img = render::read_png(dir + "/prt.png");
  const unsigned char* c = &img.rgba[4 * (size_t(img.height / 2) * img.width + img.width / 2)];
  EXPECT_GT(int(c[0]) + c[1] + c[2], 60) << "centre pixel " << int(c[0]) << "," << int(c[1]) << "," << int(c[2]);
  // A non-lights basis without a map is refused with one line.
  auto bad = run_viewer(cube + " --size 96x96 --shading prt --basis sh:3 --frames 1");
  EXPECT_EQ(bad.status, 1) << bad.out;
  EXPECT_NE(bad.out.find("needs --env"), std::string::npos) << bad.out;
  fs::remove_all(dir);
}
