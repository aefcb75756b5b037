// `subdiv render --shading prt`: relit images from the transfer (computed, cached, or read from
// `subdiv prt`'s file), and the refusals: a transfer of another mesh, a missing map.
#include "cli_run.h"
#include "gl_test_context.h"
#include "render/core/image.h"
#include "test_paths.h"

#include <gtest/gtest.h>
#include <stb_image_write.h>

#include <cmath>
#include <filesystem>

namespace {

using namespace subdiv;
namespace fs = std::filesystem;

std::string cli() { return test::subdiv_binary(); }

// A sky that is bright towards +x only: objects relit by it are lit on one side.
std::string write_sky(const std::string& dir) {
  const int w = 64, h = 32;
  std::vector<float> rgb(3 * w * h);
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i) {
      const double th = M_PI * (j + 0.5) / h, ph = 2 * M_PI * ((i + 0.5) / w - 0.5);
      const double x = std::sin(th) * std::sin(ph);
      const float v = float(0.05 + 4.0 * std::pow(std::max(0.0, x), 3.0));
      for (int c = 0; c < 3; ++c) rgb[3 * (j * w + i) + c] = v;
    }
  const std::string path = dir + "/sky.hdr";
  stbi_write_hdr(path.c_str(), w, h, 3, rgb.data());
  return path;
}

// Mean luminance of two boxes left and right of the image centre (on the object: a cube's
// limit surface, framed, fills the middle of the frame).
std::pair<double, double> halves(const render::Image& img) {
  auto box = [&](double x0, double x1) {
    double sum = 0;
    int n = 0;
    for (int y = int(0.45 * img.height); y < int(0.55 * img.height); ++y)
      for (int x = int(x0 * img.width); x < int(x1 * img.width); ++x, ++n) {
        const unsigned char* p = &img.rgba[4 * (size_t(y) * img.width + x)];
        sum += 0.2126 * p[0] + 0.7152 * p[1] + 0.0722 * p[2];
      }
    return sum / n;
  };
  return {box(0.30, 0.45), box(0.55, 0.70)};
}

TEST(RenderPrt, RelitByTheMapAndReusedFromTheCache) {
  SUBDIV_REQUIRE_GL();
  const std::string dir = test::temp_dir("render_prt"), sky = write_sky(dir);
  const std::string base = cli() + " render " + test::model("cube.obj") + " --size 96x96 --level 1 --camera 0,0,1 " +
                           "--env " + sky + " --shading prt --basis sh:4 --prt-samples 256 -q";
  auto r = test::run_shell(base + " --cache " + dir + "/c.prt -o " + dir + "/a.png", test::Stderr::Merge);
  ASSERT_EQ(r.status, 0) << r.out;
  ASSERT_TRUE(fs::exists(dir + "/c.prt"));
  // The camera looks down -z with +x to the right: the sky's bright side lights the right side.
  const auto [left, right] = halves(render::read_png(dir + "/a.png"));
  EXPECT_GT(right, left + 10) << left << " " << right;
  // Turning the map half a turn swaps the sides; the cache is reused (same mesh and settings).
  r = test::run_shell(base + " --cache " + dir + "/c.prt --env-rotation 180 -o " + dir + "/b.png", test::Stderr::Merge);
  ASSERT_EQ(r.status, 0) << r.out;
  const auto [left2, right2] = halves(render::read_png(dir + "/b.png"));
  EXPECT_GT(left2, right2 + 10) << left2 << " " << right2;
  fs::remove_all(dir);
}

// lights:N with a map: each light carries the map's radiance over its cell, turned by
// --env-rotation like the SH lighting: the bright side lights the right, half a turn the left.
TEST(RenderPrt, LightsFollowTheMapAndItsRotation) {
  SUBDIV_REQUIRE_GL();
  const std::string dir = test::temp_dir("render_prt_lights_map"), sky = write_sky(dir);
  const std::string base = cli() + " render " + test::model("cube.obj") + " --size 96x96 --level 1 --camera 0,0,1 " +
                           "--env " + sky + " --shading prt --basis lights:40 --light-intensity 0 --no-ground -q";
  ASSERT_EQ(test::run_shell(base + " -o " + dir + "/a.png").status, 0);
  ASSERT_EQ(test::run_shell(base + " --env-rotation 180 -o " + dir + "/b.png").status, 0);
  const auto [l, r] = halves(render::read_png(dir + "/a.png"));
  const auto [l2, r2] = halves(render::read_png(dir + "/b.png"));
  EXPECT_GT(r, l + 10) << l << " " << r;
  EXPECT_GT(l2, r2 + 10) << l2 << " " << r2;
  fs::remove_all(dir);
}

TEST(RenderPrt, LightsAndHaarBasesRender) {
  SUBDIV_REQUIRE_GL();
  const std::string dir = test::temp_dir("render_prt_bases"), sky = write_sky(dir);
  const std::string model = test::model("genus2.obj");
  for (const std::string& basis : {std::string("--basis lights:8"), "--basis haar:50 --haar-size 8 --env " + sky}) {
    const auto r =
        test::run_shell(cli() + " render " + model + " --size 64x64 --level 1 --shading prt --prt-samples 384 " +
                            basis + " -q -o " + dir + "/x.png",
                        test::Stderr::Merge);
    ASSERT_EQ(r.status, 0) << basis << "\n" << r.out;
    const auto [l, rr] = halves(render::read_png(dir + "/x.png"));
    EXPECT_GT(l + rr, 10.0) << basis;  // lit, not black
    fs::remove(dir + "/x.png");
  }
  fs::remove_all(dir);
}

TEST(RenderPrt, ForeignTransferAndMissingMapAreRefused) {
  const std::string dir = test::temp_dir("render_prt_bad"), out = dir + "/out.png";
  const std::string cube = test::model("cube.obj");
  ASSERT_EQ(test::run_shell(cli() + " prt " + test::model("tetrahedron.obj") + " --samples 64 -q -o " + dir + "/t.prt")
                .status,
            0);
  struct Case {
    std::string args, expect;
  };
  const std::string sky = write_sky(dir);
  for (const Case& c : {Case{"--shading prt", "needs --env"},
                        Case{"--shading prt --env " + sky + " --transfer " + dir + "/t.prt",
                             "computed for another surface"},
                        Case{"--shading prt --transfer " + dir + "/t.prt", "sh:5 (from " + dir + "/t.prt) needs --env"},
                        Case{"--shading prt --basis lights:4 --transfer " + dir + "/t.prt", "holds basis sh:5"},
                        Case{"--shading prt --env " + sky + " --transport unshadowed --transfer " + dir + "/t.prt",
                             "holds shadowed transport"},
                        Case{"--shading prt --basis lights:4 --transfer " + dir + "/none.prt", "none.prt"},
                        Case{"--shading prt --basis sh:0 --env x.hdr", "--basis"}}) {
    const auto r =
        test::run_shell(cli() + " render " + cube + " --size 16x16 -q -o " + out + " " + c.args, test::Stderr::Merge);
    EXPECT_EQ(r.status, 1) << c.args << ": " << r.out;
    EXPECT_NE(r.out.find(c.expect), std::string::npos) << c.args << ": " << r.out;
    EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << c.args << ": " << r.out;
    EXPECT_FALSE(fs::exists(out)) << c.args;
  }
  fs::remove_all(dir);
}

// `render --transfer FILE` takes the basis, transport and directions from the file: no --basis
// needed (the lights basis of the file here, the default being sh:5), and Haar terms may be
// fewer than the file holds. `prt` says the directions it used: a Haar cube rounds the asked
// count up to whole texels.
TEST(RenderPrt, TransferFileGivesTheBasis) {
  SUBDIV_REQUIRE_GL();
  const std::string dir = test::temp_dir("render_prt_file"), sky = write_sky(dir);
  const std::string cube = test::model("cube.obj");
  auto p = test::run_shell(cli() + " prt " + cube + " --level 1 --basis lights:6 --samples 64 -o " + dir + "/l.prt",
                           test::Stderr::Merge);
  ASSERT_EQ(p.status, 0) << p.out;
  EXPECT_NE(p.out.find("directions: 6 lights (spherical Fibonacci, one ray each)"), std::string::npos) << p.out;
  auto r = test::run_shell(cli() + " render " + cube + " --level 1 --size 48x48 --shading prt -q --transfer " + dir +
                               "/l.prt -o " + dir + "/l.png",
                           test::Stderr::Merge);
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_TRUE(fs::exists(dir + "/l.png"));
  auto h = test::run_shell(cli() + " prt " + cube + " --level 1 --basis haar:40 --haar-size 8 --samples 100 -o " + dir +
                               "/h.prt",
                           test::Stderr::Merge);
  ASSERT_EQ(h.status, 0) << h.out;
  // 6 x 8 x 8 = 384 texels: 100 asked directions become one a texel.
  EXPECT_NE(h.out.find("directions: 384 a vertex (1 in each texel of the 6 x 8 x 8 cube, seed 1; 100 asked)"),
            std::string::npos)
      << h.out;
  for (const std::string& basis : {std::string(""), std::string(" --basis haar:20")}) {
    auto hr = test::run_shell(cli() + " render " + cube + " --level 1 --size 48x48 --shading prt -q --env " + sky +
                                  basis + " --transfer " + dir + "/h.prt -o " + dir + "/h.png",
                              test::Stderr::Merge);
    EXPECT_EQ(hr.status, 0) << basis << ": " << hr.out;
  }
  auto more = test::run_shell(cli() + " render " + cube + " --level 1 --size 48x48 --shading prt -q --env " + sky +
                                  " --basis haar:385 --transfer " + dir + "/h.prt -o " + dir + "/x.png",
                              test::Stderr::Merge);
  EXPECT_EQ(more.status, 1) << more.out;
  EXPECT_NE(more.out.find("holds a 8x8 cube, 384 Haar terms"), std::string::npos) << more.out;
  fs::remove_all(dir);
}

// SIGTERM (as SIGINT) during the precompute: `prt` stops, says "interrupted, nothing written",
// exits 128 + the signal and leaves no file.
TEST(RenderPrt, InterruptedPrecomputeWritesNothing) {
  const std::string dir = test::temp_dir("render_prt_int"), out = dir + "/t.prt";
  const std::string cmd = cli() + " prt " + test::model("genus2.obj") + " --level 5 --samples 65536 -o " + out;
  auto r = test::run_shell("( " + cmd + " & pid=$!; sleep 1.5; kill -TERM $pid; wait $pid; echo \"rc=$?\" ) 2>&1",
                           test::Stderr::Merge);
  if (r.out.find("rc=0") != std::string::npos) GTEST_SKIP() << "the precompute finished within 1.5 s";
  EXPECT_NE(r.out.find("interrupted, nothing written"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("rc=143"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(out));
  fs::remove_all(dir);
}

// Automatic exposure in every PRT basis, as in the other modes (tests/render/gl/exposure_test.cpp
// for env shading): sh, haar, lights with a map and lights without one give object pixels in
// the range env shading of the same map gives (lights without a map: the default sky, as Phong
// shading has it), neither washed out nor flat. The ground is drawn (its pixels below the object
// differ from a --no-ground render).
TEST(RenderPrt, EveryBasisIsExposedLikeEnvShading) {
  SUBDIV_REQUIRE_GL();
  SUBDIV_REQUIRE_SHARED();
  const std::string dir = test::temp_dir("render_prt_exposure");
  const std::string base = cli() + " render " + test::model("cube.obj") + " --size 80x80 --level 2 -q --prt-samples 384";
  auto mean_of = [&](const std::string& args) {
    const std::string png = dir + "/e.png";
    const auto r = test::run_shell(base + " " + args + " -o " + png, test::Stderr::Merge);
    EXPECT_EQ(r.status, 0) << args << ": " << r.out;
    const auto [l, rr] = halves(render::read_png(png));
    return 0.5 * (l + rr);
  };
  struct Case {
    std::string args;
    double reference;
  };
  const double phong = mean_of("--shading phong");
  std::vector<Case> cases{{"--shading prt --basis lights:20", phong}};
  for (const char* name : {"studio_small_03_1k.hdr", "lebombo_1k.hdr"}) {
    const std::string map = " --env " + test::shared_dir() + "/envmaps/" + name;
    const double env = mean_of("--shading env" + map);
    for (const std::string basis : {"sh:4", "haar:60 --haar-size 8", "lights:20"})
      cases.push_back({"--shading prt --basis " + basis + map, env});
  }
  for (const Case& c : cases) {
    const double m = mean_of(c.args);
    std::printf("%s: object mean %.1f (reference %.1f)\n", c.args.c_str(), m, c.reference);
    EXPECT_GT(m, 50) << c.args;
    EXPECT_LT(m, 230) << c.args;  // env shading's own is 210 on lebombo's sunlit face
    EXPECT_NEAR(m, c.reference, 35) << c.args;
  }
  // The ground and its shadow: the bottom rows differ from a render without the ground.
  const std::string args = base + " --shading prt --basis lights:8 --camera 35,20,1";
  ASSERT_EQ(test::run_shell(args + " -o " + dir + "/g.png").status, 0);
  ASSERT_EQ(test::run_shell(args + " --no-ground -o " + dir + "/n.png").status, 0);
  const render::Image g = render::read_png(dir + "/g.png"), n = render::read_png(dir + "/n.png");
  size_t differ = 0;
  for (int y = int(0.85 * g.height); y < g.height; ++y)
    for (int x = 0; x < g.width; ++x) differ += g.at(x, y)[1] != n.at(x, y)[1];
  EXPECT_GT(differ, size_t(g.width) * size_t(0.1 * g.height)) << "no ground drawn in PRT mode";
  fs::remove_all(dir);
}

// Haar transfer files are bounded at the defaults: under 50 MB for a 100k-vertex surface
// (OpenSubdiv's 1,575-face car at the default level 2 has about 101k), i.e. under 496 bytes a
// vertex on Spot, shadowed, with the truncation and quantisation errors stated. Minutes of
// tracing on a 2-core machine: labelled long.
TEST(RenderPrtLong, HaarFileIsBoundedAtTheDefaults) {
  SUBDIV_REQUIRE_SHARED();
  const std::string dir = test::temp_dir("render_prt_haar_size"), out = dir + "/h.bin";
  const auto r = test::run_shell(cli() + " prt " + test::shared_dir() + "/models/meshes/spot_control_mesh.obj " +
                                     "--level 0 --basis haar:200 -o " + out,
                                 test::Stderr::Merge);
  ASSERT_EQ(r.status, 0) << r.out;
  size_t vertices = 0;
  double truncation = -1, quantisation = -1;
  ASSERT_EQ(std::sscanf(r.out.c_str() + r.out.find("vertices: "), "vertices: %zu", &vertices), 1) << r.out;
  const size_t at = r.out.find("truncation error ");
  ASSERT_NE(at, std::string::npos) << r.out;
  ASSERT_EQ(std::sscanf(r.out.c_str() + at, "truncation error %lf, quantisation error %lf", &truncation, &quantisation),
            2)
      << r.out;
  const double per_vertex = double(fs::file_size(out)) / double(vertices);
  std::printf("%zu vertices, %.0f bytes a vertex (%.1f MB at 101k vertices), truncation %.3g, quantisation %.3g\n",
              vertices, per_vertex, per_vertex * 101e3 / 1e6, truncation, quantisation);
  EXPECT_LT(per_vertex, 50e6 / 101e3);
  EXPECT_LT(truncation, 0.2);
  EXPECT_LT(quantisation, 0.02);
  fs::remove_all(dir);
}

}  // namespace
