// Equirect loading, direction mapping, lookup, rotation, downsampling and GL cube-map faces.
#include "render/core/env_map.h"
#include "test_paths.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>

using namespace subdiv::render;

namespace {
constexpr double kPi = 3.14159265358979323846;
const char* kMaps[] = {"lebombo_1k.hdr", "studio_small_03_1k.hdr", "venice_sunset_1k.hdr"};

// A smooth, asymmetric test radiance (every channel differs along x, y and z).
Eigen::Vector3f smooth_radiance(const Eigen::Vector3d& w) {
  return Eigen::Vector3f(1.5f + float(w.x()) + 0.3f * float(w.y()), 2.0f + float(w.y() * w.z()),
                         1.2f + 0.8f * float(w.z()) - 0.2f * float(w.x() * w.x()));
}
EnvMap make_map(int w, int h) {
  EnvMap m;
  m.width = w, m.height = h;
  m.rgb.assign(size_t(w) * h * 3, 0.0f);
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i) m.set_texel(i, j, smooth_radiance(equirect_texel_direction(w, h, i, j)));
  return m;
}

// GL 4.5 table 8.19 the way GL reads it: major axis -> face, then (sc, tc, ma) -> (s, t).
struct FaceST {
  int face;
  double s, t;
};
FaceST gl_cube_lookup(const Eigen::Vector3d& r) {
  const double ax = std::abs(r.x()), ay = std::abs(r.y()), az = std::abs(r.z());
  int face;
  double sc, tc, ma;
  if (ax >= ay && ax >= az) {
    face = r.x() > 0 ? 0 : 1, ma = ax;
    sc = r.x() > 0 ? -r.z() : r.z(), tc = -r.y();
  } else if (ay >= az) {
    face = r.y() > 0 ? 2 : 3, ma = ay;
    sc = r.x(), tc = r.y() > 0 ? r.z() : -r.z();
  } else {
    face = r.z() > 0 ? 4 : 5, ma = az;
    sc = r.z() > 0 ? r.x() : -r.x(), tc = -r.y();
  }
  return {face, 0.5 * (sc / ma + 1.0), 0.5 * (tc / ma + 1.0)};
}
}  // namespace

TEST(EnvMap, LoadsTheSharedHdrMaps) {
  SUBDIV_REQUIRE_SHARED();
  for (const char* name : kMaps) {
    const EnvMap m = load_env_map(subdiv::test::shared_dir() + "/envmaps/" + name);
    EXPECT_EQ(m.width, 1024) << name;
    EXPECT_EQ(m.height, 512) << name;
    ASSERT_EQ(m.rgb.size(), size_t(1024) * 512 * 3);
    float lo = 1e30f, hi = 0.0f;
    for (float v : m.rgb) {
      ASSERT_TRUE(std::isfinite(v)) << name;
      lo = std::min(lo, v), hi = std::max(hi, v);
    }
    EXPECT_GE(lo, 0.0f) << name;
    EXPECT_GT(hi, 1.0f) << name << ": a float HDR map should exceed 1 somewhere";
  }
}

TEST(EnvMap, BadFilesThrowNamingTheFile) {
  const std::string missing = "/nonexistent/dir/nothing_here.hdr";
  try {
    load_env_map(missing);
    FAIL() << "no exception for a missing file";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(missing), std::string::npos) << e.what();
  }
  const std::string corrupt = (std::filesystem::temp_directory_path() / "subdiv_env_map_test_corrupt.hdr").string();
  {
    std::ofstream f(corrupt, std::ios::binary);
    f << "#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 64 +X 128\n" << std::string(40, '\x02');
  }
  try {
    load_env_map(corrupt);
    FAIL() << "no exception for a truncated file";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(corrupt), std::string::npos) << e.what();
  }
  std::filesystem::remove(corrupt);
}

TEST(EnvMap, EquirectConventions) {
  auto near = [](const Eigen::Vector3d& a, const Eigen::Vector3d& b) { return (a - b).norm() < 1e-12; };
  EXPECT_TRUE(near(equirect_direction(0.5, 0.5), {0, 0, -1}));
  EXPECT_TRUE(near(equirect_direction(0.75, 0.5), {1, 0, 0}));
  EXPECT_TRUE(near(equirect_direction(0.25, 0.5), {-1, 0, 0}));
  EXPECT_TRUE(near(equirect_direction(0.0, 0.5), {0, 0, 1}));
  EXPECT_TRUE(near(equirect_direction(0.3, 0.0), {0, 1, 0}));
  EXPECT_TRUE(near(equirect_direction(0.3, 1.0), {0, -1, 0}));
  std::mt19937 rng(7);
  std::normal_distribution<double> g;
  for (int k = 0; k < 200; ++k) {
    const Eigen::Vector3d w = Eigen::Vector3d(g(rng), g(rng), g(rng)).normalized();
    const Eigen::Vector2d uv = equirect_uv(w);
    EXPECT_TRUE(uv.x() >= 0 && uv.x() <= 1 && uv.y() >= 0 && uv.y() <= 1);
    EXPECT_LT((equirect_direction(uv.x(), uv.y()) - w).norm(), 1e-12);
  }
}

TEST(EnvMap, TexelSolidAnglesAreExact) {
  const int W = 64, H = 32;
  double total = 0;
  for (int j = 0; j < H; ++j) {
    // Midpoint integration of sin(theta) over the row, independently of the closed form.
    double ref = 0;
    const int steps = 2000;
    for (int k = 0; k < steps; ++k) ref += std::sin(kPi * (j + (k + 0.5) / steps) / H);
    ref *= (kPi / H / steps) * (2 * kPi / W);
    EXPECT_NEAR(equirect_texel_solid_angle(W, H, j), ref, 1e-9);
    total += W * equirect_texel_solid_angle(W, H, j);
  }
  EXPECT_NEAR(total, 4 * kPi, 1e-12);
}

TEST(EnvMap, BilinearLookupHitsTexelsAndInterpolates) {
  const EnvMap m = make_map(32, 16);
  for (int j : {0, 5, 15})
    for (int i : {0, 7, 31}) {
      const Eigen::Vector3f got = sample_equirect(m, equirect_texel_direction(32, 16, i, j));
      EXPECT_LT((got - m.texel(i, j)).norm(), 1e-5f) << i << " " << j;
    }
  // Halfway between columns 31 and 0 (the u seam) and between rows 4 and 5.
  const Eigen::Vector3f mid = sample_equirect(m, equirect_direction(1.0, 5.0 / 16));
  const Eigen::Vector3f ref = 0.25f * (m.texel(31, 4) + m.texel(0, 4) + m.texel(31, 5) + m.texel(0, 5));
  EXPECT_LT((mid - ref).norm(), 1e-5f);
}

TEST(EnvMap, RotationAboutUp) {
  const int W = 64, H = 32;
  EnvMap m = make_map(W, H);
  const EnvMap full = rotate_about_up(m, 2 * kPi);
  for (size_t k = 0; k < m.rgb.size(); ++k) ASSERT_NEAR(full.rgb[k], m.rgb[k], 1e-5f);

  // A single bright texel: +90 degrees (counter-clockwise from above) moves it W/4 columns left
  // and to the direction R_y(90) d.
  std::fill(m.rgb.begin(), m.rgb.end(), 0.0f);
  const int i0 = 40, j0 = 11;
  m.set_texel(i0, j0, {5, 6, 7});
  const EnvMap r = rotate_about_up(m, kPi / 2);
  const int i1 = i0 - W / 4;
  EXPECT_LT((r.texel(i1, j0) - Eigen::Vector3f(5, 6, 7)).norm(), 1e-4f);
  double elsewhere = 0;
  for (int j = 0; j < H; ++j)
    for (int i = 0; i < W; ++i)
      if (i != i1 || j != j0) elsewhere += r.texel(i, j).norm();
  EXPECT_LT(elsewhere, 1e-3);
  const Eigen::Vector3d d = equirect_texel_direction(W, H, i0, j0);
  const Eigen::Vector3d rd(d.z(), d.y(), -d.x());  // R_y(90 deg) d
  EXPECT_LT((equirect_texel_direction(W, H, i1, j0) - rd).norm(), 1e-12);
}

TEST(EnvMap, DownsampleKeepsTheIntegral) {
  const EnvMap m = make_map(128, 64);
  const EnvMap d = downsample(m, 4);
  ASSERT_EQ(d.width, 32);
  ASSERT_EQ(d.height, 16);
  auto integral = [](const EnvMap& e) {
    Eigen::Vector3d s = Eigen::Vector3d::Zero();
    for (int j = 0; j < e.height; ++j)
      for (int i = 0; i < e.width; ++i)
        s += equirect_texel_solid_angle(e.width, e.height, j) * e.texel(i, j).cast<double>();
    return s;
  };
  EXPECT_LT((integral(d) - integral(m)).norm(), 1e-5 * integral(m).norm());
  EXPECT_THROW(downsample(m, 3), std::invalid_argument);
}

TEST(CubeMap, TexelDirectionsFollowTheGlTable) {
  const int N = 16;
  for (int face = 0; face < 6; ++face)
    for (int j : {0, 3, N / 2, N - 1})
      for (int i : {0, 5, N / 2, N - 1}) {
        const FaceST f = gl_cube_lookup(cube_texel_direction(face, N, i, j));
        EXPECT_EQ(f.face, face);
        EXPECT_NEAR(f.s, (i + 0.5) / N, 1e-12);
        EXPECT_NEAR(f.t, (j + 0.5) / N, 1e-12);
      }
  // Face centres are the six axes in GL order.
  const Eigen::Vector3d axes[6] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  for (int face = 0; face < 6; ++face) EXPECT_LT((cube_direction(face, 0.5, 0.5) - axes[face]).norm(), 1e-15);
  // Texel (0, 0), the first one uploaded, sits in this cube corner (worked out by hand from
  // the table: s = t = 0 means sc = tc = -1).
  const Eigen::Vector3d first_corner[6] = {{1, 1, 1}, {-1, 1, -1}, {-1, 1, -1}, {-1, -1, 1}, {-1, 1, 1}, {1, 1, -1}};
  for (int face = 0; face < 6; ++face) {
    const double angle = std::acos(cube_texel_direction(face, N, 0, 0).dot(first_corner[face].normalized()));
    EXPECT_LT(angle, 1.0 / N) << "face " << face;
  }
}

TEST(CubeMap, TexelSolidAnglesSumToTheSphere) {
  const int N = 8;
  double total = 0;
  for (int j = 0; j < N; ++j)
    for (int i = 0; i < N; ++i) total += 6 * cube_texel_solid_angle(N, i, j);
  EXPECT_NEAR(total, 4 * kPi, 1e-12);
  // Brute force for a corner texel: dA cos / r^2 on the plane z = 1 is dx dy / r^3.
  const int steps = 400;
  double ref = 0;
  for (int b = 0; b < steps; ++b)
    for (int a = 0; a < steps; ++a) {
      const double x = -1 + 2.0 / N * (a + 0.5) / steps, y = -1 + 2.0 / N * (b + 0.5) / steps;
      ref += std::pow(x * x + y * y + 1, -1.5);
    }
  ref *= std::pow(2.0 / N / steps, 2);
  EXPECT_NEAR(cube_texel_solid_angle(N, 0, 0), ref, 1e-6 * ref);
}

TEST(CubeMap, FacesSampleTheEquirectRadianceInTheirDirection) {
  EnvMap m = make_map(256, 128);
  if (!subdiv::test::shared_dir().empty())
    m = load_env_map(subdiv::test::shared_dir() + "/envmaps/venice_sunset_1k.hdr");
  const int N = 32;
  const CubeMap cube = to_cube_map(m, {N, 1});
  const CubeMap odd = to_cube_map(m, {N + 1, 1});
  const Eigen::Vector3d axes[6] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  for (int face = 0; face < 6; ++face) {
    // Corners and the four texels around the centre; their directions are the GL ones (checked
    // against gl_cube_lookup above and here).
    for (int j : {0, N / 2 - 1, N / 2, N - 1})
      for (int i : {0, N / 2 - 1, N / 2, N - 1}) {
        const Eigen::Vector3d d = cube_texel_direction(face, N, i, j);
        ASSERT_EQ(gl_cube_lookup(d).face, face);
        const Eigen::Vector3f ref = sample_equirect(m, d);
        EXPECT_LT((cube.texel(face, i, j) - ref).norm(), 1e-5f * (1 + ref.norm()));
      }
    // The axis itself (odd face size: a texel centre on it). At the poles, +-Y, u is arbitrary
    // (atan2 of signed zeros), so only the four horizontal axes have a unique lookup.
    if (face == 2 || face == 3) continue;
    const Eigen::Vector3f c = odd.texel(face, N / 2, N / 2), ref = sample_equirect(m, axes[face]);
    EXPECT_LT((c - ref).norm(), 1e-5f * (1 + ref.norm())) << "face " << face;
  }
}

TEST(CubeMap, DownsampleKeepsTheIntegral) {
  const CubeMap cube = to_cube_map(make_map(128, 64), {16, 2});
  const CubeMap half = downsample(cube);
  ASSERT_EQ(half.size, 8);
  auto integral = [](const CubeMap& c) {
    Eigen::Vector3d s = Eigen::Vector3d::Zero();
    for (int f = 0; f < 6; ++f)
      for (int j = 0; j < c.size; ++j)
        for (int i = 0; i < c.size; ++i) s += cube_texel_solid_angle(c.size, i, j) * c.texel(f, i, j).cast<double>();
    return s;
  };
  EXPECT_LT((integral(half) - integral(cube)).norm(), 1e-5 * integral(cube).norm());
  // The smooth map is well resolved: the cube integral matches the analytic sphere integral of
  // smooth_radiance: 4 pi (1.5, 2, 1.2 - 0.2 / 3).
  const Eigen::Vector3d exact = 4 * kPi * Eigen::Vector3d(1.5, 2.0, 1.2 - 0.2 / 3);
  EXPECT_LT((integral(cube) - exact).norm(), 2e-3 * exact.norm());
}
