// The viewer starts under Xvfb, renders, obeys scripted input and quits on `q`; scripted
// input reaches it through the same callbacks as typed keys (so text fields take the keyboard),
// clicks pick the exact limit surface, screenshots have a name, a size and optionally the panel,
// the full-MSAA refine waits for the picture to be still, and the cage shows the crease tags.
#include "cli_run.h"
#include "mesh/mesh_io.h"
#include "render/core/image.h"
#include "subdiv/eval/differential.h"
#include "subdiv/eval/limit_eval.h"
#include "test_paths.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>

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
  int frames = -1, interactive = -1, refined = -1, samples = -1, idle = -1, waiting = -1;
};
ViewerStats parse_stats(const std::string& out) {
  ViewerStats s;
  auto at = out.find("subdiv-view stats:");
  if (at != std::string::npos)
    std::sscanf(out.c_str() + at,
                "subdiv-view stats: frames %d, interactive (1x) renders %d, refined (%dx) renders %d, idle frames %d, "
                "waiting frames %d",
                &s.frames, &s.interactive, &s.samples, &s.refined, &s.idle, &s.waiting);
  return s;
}
}  // namespace

// Progressive anti-aliasing: a frame renders the scene only when the picture changed (at 1
// sample a pixel); once it has been still for 0.15 s (3 scripted frames of 50 ms) it renders it
// once at full MSAA; later unchanged frames render nothing. Scripted keys start at frame 0; '.'
// is a frame without a key.
//   frame 0 first image (1x), 1 'w' (1x), 2-3 waiting, 4 still for 3 frames (4x), 5 idle,
//   6 'l' light (1x), 7-8 waiting, 9 (4x), 10-11 idle.
TEST(Viewer, RefinesOncePerStillPeriodAndIdlesAfter) {
  if (!have_xvfb()) GTEST_SKIP() << "xvfb-run is not installed: the GLFW viewer needs an X server";
  std::string dir = test::temp_dir("viewer_progressive"), cube = test::write_test_cube(dir);
  auto r = run_viewer(cube + " --size 96x96 --keys .w....l --frames 12 --stats --screenshot " + dir + "/p.png");
  if (r.out.find("no window") != std::string::npos) GTEST_SKIP() << r.out;
  ASSERT_EQ(r.status, 0) << r.out;
  ViewerStats s = parse_stats(r.out);
  EXPECT_EQ(s.frames, 12) << r.out;
  EXPECT_EQ(s.samples, 4) << r.out;
  EXPECT_EQ(s.interactive, 3) << r.out;  // the first frame, 'w', 'l'
  EXPECT_EQ(s.refined, 2) << r.out;      // one per still period; the screenshot reuses the last
  EXPECT_EQ(s.waiting, 4) << r.out;      // frames 2, 3, 7, 8: still, not yet for long enough
  EXPECT_EQ(s.idle, 3) << r.out;         // frames 5, 10, 11: no scene render
  fs::remove_all(dir);
}

// A slow drag (a change every other frame, 100 ms apart) never refines mid-drag: the 4x render
// comes once, 0.15 s after the last change.
TEST(Viewer, SlowDragDoesNotRefineMidDrag) {
  if (!have_xvfb()) GTEST_SKIP() << "xvfb-run is not installed: the GLFW viewer needs an X server";
  std::string dir = test::temp_dir("viewer_drag"), cube = test::write_test_cube(dir);
  auto r = run_viewer(cube + " --size 96x96 --keys l.l.l.l --frames 12 --stats");
  if (r.out.find("no window") != std::string::npos) GTEST_SKIP() << r.out;
  ASSERT_EQ(r.status, 0) << r.out;
  ViewerStats s = parse_stats(r.out);
  EXPECT_EQ(s.interactive, 4) << r.out;  // frames 0, 2, 4, 6
  EXPECT_EQ(s.refined, 1) << r.out;      // frame 9
  EXPECT_EQ(s.waiting, 5) << r.out;      // frames 1, 3, 5, 7, 8
  EXPECT_EQ(s.idle, 2) << r.out;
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
  auto still = run_viewer(cube + " --size 128x96 --keys .L --frames 8 --screenshot " + dir + "/still.png");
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

namespace {
// Four Willmore iterations of genus2 with their frames in DIR/frames.
test::CliRun fairing_frames(const std::string& dir) {
  return test::run_shell(test::bin_dir() + "/subdiv optimize " + test::model("genus2.obj") +
                             " --energy willmore=1 --force --max-iter 4 --allow-unconverged -q -o " + dir + "/out.obj --frames " +
                             dir + "/frames",
                         test::Stderr::Merge);
}
}  // namespace

// `subdiv-view --frames DIR` plays the iterates of `subdiv optimize --frames DIR`: k steps
// forward, j back, with curvature colours.
TEST(Viewer, PlaysTheFramesOfAFairingRun) {
  if (!have_xvfb()) GTEST_SKIP() << "xvfb-run is not installed: the GLFW viewer needs an X server";
  std::string dir = test::temp_dir("viewer_run");
  const test::CliRun opt = fairing_frames(dir);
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

// Playing a run in curvature shading: the colour range is the union of every frame's own
// automatic range (that `subdiv render` prints for the frame), so no frame saturates, and the
// run says so ("all frames"); the status counts frames from 1 as the slider does.
TEST(Viewer, RunColourRangeIsTheUnionOfItsFrames) {
  if (!have_xvfb()) GTEST_SKIP() << "xvfb-run is not installed: the GLFW viewer needs an X server";
  std::string dir = test::temp_dir("viewer_run_range");
  const test::CliRun opt = fairing_frames(dir);
  ASSERT_EQ(opt.status, 0) << opt.out;
  double lo = 1e300, hi = -1e300;
  int n = 0;
  for (const auto& e : fs::directory_iterator(dir + "/frames")) {
    if (e.path().extension() != ".obj") continue;
    ++n;
    auto r = test::run_shell(test::bin_dir() + "/subdiv render " + e.path().string() + " -o " + dir +
                                 "/f.png --size 32x32 --shading curvature:mean",
                             test::Stderr::Merge);
    ASSERT_EQ(r.status, 0) << r.out;
    double a = 0, b = 0;
    ASSERT_EQ(std::sscanf(r.out.c_str() + r.out.find("colour range ["), "colour range [%lf, %lf]", &a, &b), 2) << r.out;
    lo = std::min(lo, a), hi = std::max(hi, b);
  }
  ASSERT_GE(n, 3);
  auto r = run_viewer("--frames " + dir + "/frames --shading curvature:mean --size 160x120 --keys kkq --stats");
  if (r.out.find("no window") != std::string::npos) GTEST_SKIP() << r.out;
  ASSERT_EQ(r.status, 0) << r.out;
  double a = 0, b = 0;
  const size_t at = r.out.find("colour range [");
  ASSERT_NE(at, std::string::npos) << r.out;
  ASSERT_EQ(std::sscanf(r.out.c_str() + at, "colour range [%lf, %lf]", &a, &b), 2) << r.out;
  EXPECT_NEAR(a, lo, 1e-5 * std::abs(lo)) << r.out;
  EXPECT_NEAR(b, hi, 1e-5 * std::abs(hi)) << r.out;
  EXPECT_NE(r.out.find("(all frames)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("showing frame 3 of " + std::to_string(n)), std::string::npos) << r.out;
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

namespace {
// Pixels whose RGB differ by more than `tol` in any channel, within columns [x0, x1).
size_t differing_pixels(const render::Image& a, const render::Image& b, int x0, int x1, int tol = 12) {
  size_t n = 0;
  for (int y = 0; y < std::min(a.height, b.height); ++y)
    for (int x = std::max(x0, 0); x < std::min({x1, a.width, b.width}); ++x)
      for (int c = 0; c < 3; ++c)
        if (std::abs(int(a.at(x, y)[c]) - int(b.at(x, y)[c])) > tol) {
          ++n;
          break;
        }
  return n;
}

// The values of the viewer's "subdiv-view pick: face F u U v V position X Y Z normal X Y Z K . H .
// k1 . k2 ." line (the n-th one).
struct PrintedPick {
  bool found = false;
  int face = -1;
  double u = 0, v = 0, p[3] = {0, 0, 0}, n[3] = {0, 0, 0}, K = 0, H = 0, k1 = 0, k2 = 0;
};
PrintedPick parse_pick(const std::string& out, int nth = 0) {
  PrintedPick r;
  size_t at = 0;
  for (int i = 0; i <= nth; ++i) {
    at = out.find("subdiv-view pick: face ", i == 0 ? 0 : at + 1);
    if (at == std::string::npos) return r;
  }
  const int got =
      std::sscanf(out.c_str() + at,
                  "subdiv-view pick: face %d u %lf v %lf position %lf %lf %lf normal %lf %lf %lf K %lf "
                  "H %lf k1 %lf k2 %lf",
                  &r.face, &r.u, &r.v, &r.p[0], &r.p[1], &r.p[2], &r.n[0], &r.n[1], &r.n[2], &r.K, &r.H, &r.k1, &r.k2);
  r.found = got == 13;
  return r;
}
}  // namespace

// Focus: the open popup's text field takes the keyboard from the key that opened it. Shortcut
// letters typed into it (w: wireframe, q: quit) become part of the path, not commands: the
// viewer opens DIR/wq.obj, runs its 10 frames and shows it without a wireframe.
TEST(Viewer, TextFieldsTakeTheKeyboard) {
  if (!have_xvfb()) GTEST_SKIP() << "xvfb-run is not installed: the GLFW viewer needs an X server";
  std::string dir = test::temp_dir("viewer_focus"), cube = test::write_test_cube(dir);
  fs::copy_file(test::model("tetrahedron.obj"), dir + "/wq.obj");
  auto typed = run_viewer(cube + " --size 160x120 --quit-after 10 --stats --keys \"o[type:" + dir +
                          "/]wq[type:.obj][enter]\" --screenshot " + dir + "/typed.png");
  if (typed.out.find("no window") != std::string::npos) GTEST_SKIP() << typed.out;
  ASSERT_EQ(typed.status, 0) << typed.out;
  EXPECT_NE(typed.out.find("opened " + dir + "/wq.obj"), std::string::npos) << typed.out;
  EXPECT_EQ(parse_stats(typed.out).frames, 10) << typed.out;  // q did not quit
  auto direct = run_viewer(dir + "/wq.obj --size 160x120 --quit-after 10 --screenshot " + dir + "/direct.png");
  ASSERT_EQ(direct.status, 0) << direct.out;
  const render::Image a = render::read_png(dir + "/typed.png"), b = render::read_png(dir + "/direct.png");
  EXPECT_EQ(differing_pixels(a, b, 0, a.width, 2), 0u);  // the same picture: w did not turn the wire on
  // Esc leaves the popup without quitting; then q quits (exit 0 well before the frame limit).
  auto esc = run_viewer(cube + " --size 160x120 --quit-after 1000 --stats --keys \"o.[esc]..q\"");
  ASSERT_EQ(esc.status, 0) << esc.out;
  const ViewerStats s = parse_stats(esc.out);
  EXPECT_GE(s.frames, 6) << esc.out;
  EXPECT_LT(s.frames, 20) << esc.out;
  fs::remove_all(dir);
}

// Picking: a scripted click at the centre of the part of the window the panel leaves free hits
// the cube's limit surface there (the view is framed in that part) and prints the exact values
// at the picked (face, u, v): the same as the evaluator's. Clicks on the background miss; a click
// on the panel does not pick.
TEST(Viewer, ClickPicksTheExactLimitSurface) {
  if (!have_xvfb()) GTEST_SKIP() << "xvfb-run is not installed: the GLFW viewer needs an X server";
  std::string dir = test::temp_dir("viewer_pick");
  const std::string cube = test::model("creased_cube.obj");  // the display frame is the file's (+y up, +z front)
  // 640 x 360 with the 330-pixel panel: the view fills x in [330, 640), centre 485.
  auto r = run_viewer(cube +
                      " --size 640x360 --up y --keys \"[click:485,180][click:335,180][click:636,180]"
                      "[click:100,100][click:485,180]\"");
  if (r.out.find("no window") != std::string::npos) GTEST_SKIP() << r.out;
  ASSERT_EQ(r.status, 0) << r.out;
  const PrintedPick p = parse_pick(r.out);
  ASSERT_TRUE(p.found) << r.out;
  const Mesh mesh = read_mesh(cube);
  const LimitEvaluator eval(mesh);
  const LimitPoint lp = eval.evaluate(p.face, p.u, p.v);
  const Differential d = differential(lp);
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(p.p[k], lp.P[k], 1e-12) << k;
    EXPECT_NEAR(p.n[k], d.normal[k], 1e-12) << k;
  }
  EXPECT_NEAR(p.K, d.K, 1e-9 * (1 + std::abs(d.K)));
  EXPECT_NEAR(p.H, d.H, 1e-9 * (1 + std::abs(d.H)));
  EXPECT_NEAR(p.k1, d.k1, 1e-9 * (1 + std::abs(d.k1)));
  EXPECT_NEAR(p.k2, d.k2, 1e-9 * (1 + std::abs(d.k2)));
  EXPECT_GT(d.normal[2], 0.5);  // the front (+z) side faces the default three-quarter view
  size_t misses = 0, at = 0;
  while ((at = r.out.find("subdiv-view pick: none", at)) != std::string::npos) ++misses, ++at;
  EXPECT_EQ(misses, 2u) << r.out;  // the free area's left and right edges: background
  EXPECT_NE(r.out.find("is on the panel"), std::string::npos) << r.out;
  const PrintedPick again = parse_pick(r.out, 1);  // the same pixel picks the same point
  ASSERT_TRUE(again.found) << r.out;
  EXPECT_EQ(again.face, p.face);
  EXPECT_EQ(again.u, p.u);
  fs::remove_all(dir);
}

// Screenshots: --screenshot-size sets the size; --screenshot-ui includes the panel (the left
// part then differs from the image without it); the help overlay (h) shows in it; p never
// overwrites (subdiv-view-001.png, then -002); bad sizes and names are refused with one line.
TEST(Viewer, ScreenshotsWithNameSizeAndPanel) {
  if (!have_xvfb()) GTEST_SKIP() << "xvfb-run is not installed: the GLFW viewer needs an X server";
  std::string dir = test::temp_dir("viewer_shots"), cube = test::write_test_cube(dir);
  const std::string bin = test::bin_dir() + "/subdiv-view ";
  auto sized =
      run_viewer(cube + " --size 320x240 --keys . --screenshot " + dir + "/sized.png --screenshot-size 200x150");
  if (sized.out.find("no window") != std::string::npos) GTEST_SKIP() << sized.out;
  ASSERT_EQ(sized.status, 0) << sized.out;
  const render::Image s = render::read_png(dir + "/sized.png");
  EXPECT_EQ(s.width, 200);
  EXPECT_EQ(s.height, 150);
  auto plain = run_viewer(cube + " --size 640x360 --keys . --screenshot " + dir + "/plain.png");
  auto ui = run_viewer(cube + " --size 640x360 --keys . --screenshot " + dir + "/ui.png --screenshot-ui");
  auto help = run_viewer(cube + " --size 640x360 --keys h --screenshot " + dir + "/help.png --screenshot-ui");
  ASSERT_EQ(plain.status, 0) << plain.out;
  ASSERT_EQ(ui.status, 0) << ui.out;
  ASSERT_EQ(help.status, 0) << help.out;
  const render::Image a = render::read_png(dir + "/plain.png"), b = render::read_png(dir + "/ui.png"),
                      c = render::read_png(dir + "/help.png");
  ASSERT_EQ(b.width, 640);
  ASSERT_EQ(b.height, 360);
  EXPECT_GT(differing_pixels(a, b, 0, 320), 320u * 360 / 2);  // the panel covers the left
  EXPECT_GT(differing_pixels(b, c, 330, 640), 2000u);         // the help window over the view
  // p saves the next free numbered name in the current folder, never overwriting.
  auto p =
      test::run_shell("timeout 60 xvfb-run -a " + bin + cube + " --size 96x96 --keys p.p", test::Stderr::Merge, dir);
  ASSERT_EQ(p.status, 0) << p.out;
  EXPECT_TRUE(fs::exists(dir + "/subdiv-view-001.png")) << p.out;
  EXPECT_TRUE(fs::exists(dir + "/subdiv-view-002.png")) << p.out;
  for (const std::string& bad : {std::string(" --screenshot x.png --screenshot-size 10x10"),
                                 std::string(" --screenshot-ui"), std::string(" --screenshot x.bmp")}) {
    auto r = test::run_shell(bin + cube + bad, test::Stderr::Merge);
    EXPECT_EQ(r.status, 1) << bad << ": " << r.out;
    EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << r.out;
  }
  fs::remove_all(dir);
}

// The cage shows the tags: the creased cube's semi-sharp creases (cyan) and its infinitely sharp
// edge (magenta) appear with `c`; an untagged cube's cage has neither colour. Upside down (--up -y) the
// sharp edge is on top, in view; `g` hides the ground.
TEST(Viewer, CageHighlightsCreasesAndCorners) {
  if (!have_xvfb()) GTEST_SKIP() << "xvfb-run is not installed: the GLFW viewer needs an X server";
  std::string dir = test::temp_dir("viewer_tags"), cube = test::write_test_cube(dir);
  auto tagged =
      run_viewer(test::model("creased_cube.obj") + " --up -y --size 200x160 --keys cg --screenshot " + dir + "/t.png");
  if (tagged.out.find("no window") != std::string::npos) GTEST_SKIP() << tagged.out;
  ASSERT_EQ(tagged.status, 0) << tagged.out;
  auto plain = run_viewer(cube + " --up -y --size 200x160 --keys cg --screenshot " + dir + "/p.png");
  ASSERT_EQ(plain.status, 0) << plain.out;
  auto count = [](const render::Image& img, bool cyan) {
    size_t n = 0;
    for (int y = 0; y < img.height; ++y)
      for (int x = 0; x < img.width; ++x) {
        const int r = img.at(x, y)[0], g = img.at(x, y)[1], b = img.at(x, y)[2];
        n += cyan ? (b > r + 70 && g > r + 40) : (r > g + 70 && b > g + 50);
      }
    return n;
  };
  const render::Image t = render::read_png(dir + "/t.png"), p = render::read_png(dir + "/p.png");
  EXPECT_GT(count(t, true), 20u);
  EXPECT_GT(count(t, false), 5u);
  EXPECT_EQ(count(p, true), 0u);
  EXPECT_EQ(count(p, false), 0u);
  fs::remove_all(dir);
}
