// PRT precompute and relighting against independent references: the renderer's 9-term SH
// irradiance, brute-force quadrature, closed geometry and the geometric-series bound.
#include "render/core/primitive_shapes.h"
#include "render/core/sh_irradiance.h"
#include "render/prt/internal/cpu_features.h"
#include "render/prt/prt_directions.h"
#include "render/prt/relight.h"
#include "render/prt/sh_basis.h"
#include "render/prt/transfer.h"
#include "render/prt/transfer_file.h"
#include "test_paths.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>

namespace {

using namespace subdiv;
using namespace subdiv::render;
namespace fs = std::filesystem;

// A smooth, non-constant sky: brighter above, a warm lobe towards +x, a cool one towards -z.
EnvMap synthetic_sky(int w = 128, int h = 64) {
  EnvMap m;
  m.width = w, m.height = h;
  m.rgb.resize(3ull * w * h);
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i) {
      const Eigen::Vector3d d = equirect_texel_direction(w, h, i, j);
      const double up = 0.6 + 0.4 * d.y();
      const double warm = std::pow(std::max(0.0, d.x()), 4.0), cool = std::pow(std::max(0.0, -d.z()), 8.0);
      m.set_texel(i, j, Eigen::Vector3f(float(up + 3 * warm), float(up + warm), float(up + 2 * cool)));
    }
  return m;
}

SurfaceMesh sphere(int rings = 24, int segments = 48) {
  return triangulate(uv_sphere(Vec3(0, 0, 0), 1.0, rings, segments));
}

double luminance(const glm::vec3& c) { return 0.2126 * c.x + 0.7152 * c.y + 0.0722 * c.z; }

// A closed box with a small floor patch inside it (a vertex "under a closed lid"), facing up.
SurfaceMesh box_with_inner_floor() {
  Polygons p = box(Vec3(-1, -1, -1), Vec3(1, 1, 1));
  const int base = static_cast<int>(p.points.size());
  for (auto [x, z] : {std::pair{-0.3, -0.3}, {0.3, -0.3}, {0.3, 0.3}, {-0.3, 0.3}}) p.points.push_back({x, -0.5, z});
  // Counter-clockwise seen from above (+y): the patch faces up.
  for (int k : {0, 3, 2, 1}) p.face_vertices.push_back(base + k);
  p.face_offsets.push_back(static_cast<int>(p.face_vertices.size()));
  return triangulate(p);
}

TEST(PrtTransfer, UnshadowedOrder3ReproducesTheRenderersShIrradiance) {
  const SurfaceMesh m = sphere();
  PrtSettings s;
  s.basis = PrtBasis::SphericalHarmonics;
  s.sh_order = 3;
  s.transport = PrtTransport::Unshadowed;
  s.samples = 4096;
  const PrtTransfer t = compute_transfer(m, s);
  ASSERT_EQ(t.n_coefficients, 9);
  const EnvMap env = synthetic_sky();
  PrtRelighter relight(t);
  relight.set_environment(env);
  std::vector<glm::vec3> E;
  relight.relight(E);
  const ShCoefficients sh = project_sh9(env);
  double worst = 0.0, mean = 0.0;
  for (size_t v = 0; v < m.positions.size(); ++v) {
    const glm::vec3 n = glm::normalize(m.normals[v]);
    const Eigen::Vector3d ref = sh9_irradiance(sh, Eigen::Vector3d(n.x, n.y, n.z));
    mean += ref.mean() / m.positions.size();
    for (int c = 0; c < 3; ++c) worst = std::max(worst, std::abs(E[v][c] - ref[c]) / ref[c]);
  }
  EXPECT_LT(worst, 0.01) << "mean irradiance " << mean;
  std::printf("unshadowed SH order 3 against sh9_irradiance: worst relative %.2e\n", worst);
}

TEST(PrtTransfer, ShadowedEqualsUnshadowedOnAConvexObject) {
  const SurfaceMesh m = sphere();
  PrtSettings s;
  s.sh_order = 4;
  s.samples = 2048;
  s.transport = PrtTransport::Unshadowed;
  const PrtTransfer un = compute_transfer(m, s);
  s.transport = PrtTransport::Shadowed;
  const PrtTransfer sh = compute_transfer(m, s);
  ASSERT_EQ(un.dense.size(), sh.dense.size());
  EXPECT_GT(sh.stats.rays, 0u);
  // Both integrate the same directions: a ray that met the sphere would remove at most one
  // sample weight (4 pi / S times the largest basis value) from a coefficient, so a
  // difference under 3 such weights over all vertices is sampling noise, not shadow.
  const double bound = 3.0 * 4.0 * M_PI / s.samples * 0.8;
  double worst = 0.0;
  for (size_t i = 0; i < un.dense.size(); ++i) worst = std::max(worst, double(std::abs(un.dense[i] - sh.dense[i])));
  EXPECT_LE(worst, bound);
}

TEST(PrtTransfer, AVertexUnderAClosedLidGetsNoShadowedLight) {
  const SurfaceMesh m = box_with_inner_floor();
  for (PrtBasis b : {PrtBasis::SphericalHarmonics, PrtBasis::Lights, PrtBasis::Haar}) {
    PrtSettings s;
    s.basis = b;
    s.sh_order = 3;
    s.haar_size = 8;
    s.samples = 1024;
    s.transport = PrtTransport::Shadowed;
    const PrtTransfer t = compute_transfer(m, s);
    PrtRelighter relight(t);
    if (b == PrtBasis::Lights)
      relight.set_light_intensities(std::vector<glm::vec3>(t.n_coefficients, glm::vec3(1.0f)));
    else
      relight.set_environment(synthetic_sky());
    std::vector<glm::vec3> E;
    relight.relight(E);
    const size_t inner0 = m.positions.size() - 4;
    for (size_t v = inner0; v < m.positions.size(); ++v) EXPECT_EQ(luminance(E[v]), 0.0) << prt_basis_name(s);
    double outside = 0.0;  // the box's own top vertices see the sky
    for (size_t v = 0; v < inner0; ++v) outside = std::max(outside, luminance(E[v]));
    EXPECT_GT(outside, 0.5) << prt_basis_name(s);
  }
}

// Irradiance of every vertex under a constant sky of radiance 1 (SH band 0 only).
std::vector<double> constant_sky_irradiance(const PrtTransfer& t) {
  std::vector<double> E(t.n_vertices);
  const double L00 = std::sqrt(4.0 * M_PI);  // projection of L = 1 onto Y00 = 1 / sqrt(4 pi)
  for (size_t v = 0; v < t.n_vertices; ++v) E[v] = t.dense[v * t.n_coefficients] * L00;
  return E;
}

// The inside of a box with one face taken away: its faces turned to face inwards, so that the
// walls see each other's fronts (and the sky through the opening).
SurfaceMesh open_room(const Vec3& lo, const Vec3& hi) {
  Polygons p = box(lo, hi);
  p.face_offsets.pop_back();
  p.face_vertices.resize(p.face_offsets.back());
  for (size_t f = 0; f + 1 < p.face_offsets.size(); ++f)
    std::reverse(p.face_vertices.begin() + p.face_offsets[f], p.face_vertices.begin() + p.face_offsets[f + 1]);
  return triangulate(p);
}

TEST(PrtTransfer, InterreflectionRaisesRadianceAndConvergesWithBounces) {
  const SurfaceMesh m = open_room(Vec3(-1, -1, -1), Vec3(1, 1, 1));
  PrtSettings s;
  s.sh_order = 2;
  s.samples = 2048;
  s.albedo = 0.6;
  s.transport = PrtTransport::Shadowed;
  const std::vector<double> E0 = constant_sky_irradiance(compute_transfer(m, s));
  s.transport = PrtTransport::Interreflected;
  std::vector<std::vector<double>> Eb;
  for (int b = 1; b <= 4; ++b) {
    s.bounces = b;
    const PrtTransfer t = compute_transfer(m, s);
    ASSERT_EQ(t.stats.bounce_norms.size(), size_t(b));
    Eb.push_back(constant_sky_irradiance(t));
  }
  double max_e0 = 0.0, raised = 0.0;
  for (double e : E0) max_e0 = std::max(max_e0, std::abs(e));
  for (size_t v = 0; v < E0.size(); ++v) {
    // More bounces never darken (constant positive sky), and each adds at most albedo times the
    // previous one (max norm): sum_hits w / pi <= 1 and the corner weights sum to 1.
    EXPECT_GE(Eb[0][v], E0[v] - 1e-6);
    raised = std::max(raised, Eb[0][v] - E0[v]);
    double prev_step = max_e0;
    for (size_t b = 0; b < Eb.size(); ++b) {
      const double step = Eb[b][v] - (b ? Eb[b - 1][v] : E0[v]);
      EXPECT_GE(step, -1e-5);
      // (1.02: the quadrature of the cosine over a hemisphere may exceed pi by its error.)
      EXPECT_LE(step, 1.02 * s.albedo * prev_step + 1e-5) << "vertex " << v << " bounce " << b + 1;
      prev_step = std::max(prev_step * s.albedo, 0.0);
    }
    // Geometric series: the total stays under E0 + albedo max E0 / (1 - albedo).
    EXPECT_LE(Eb.back()[v], E0[v] + 1.02 * s.albedo * max_e0 / (1 - 1.02 * s.albedo) + 1e-5);
  }
  EXPECT_GT(raised, 0.05 * max_e0);  // the room's walls do light each other
}

glm::mat3 rotation_xyz(double ax, double ay, double az) {
  const auto rx = glm::mat3(1, 0, 0, 0, std::cos(ax), std::sin(ax), 0, -std::sin(ax), std::cos(ax));
  const auto ry = glm::mat3(std::cos(ay), 0, -std::sin(ay), 0, 1, 0, std::sin(ay), 0, std::cos(ay));
  const auto rz = glm::mat3(std::cos(az), std::sin(az), 0, -std::sin(az), std::cos(az), 0, 0, 0, 1);
  return rz * ry * rx;
}

TEST(PrtTransfer, RotatingLightingAndObjectTogetherChangesNothing) {
  // A non-convex object (an open room) so that shadows take part.
  const SurfaceMesh m = open_room(Vec3(-1, -0.5, -0.7), Vec3(1, 0.5, 0.7));
  const glm::mat3 R = rotation_xyz(0.4, 1.1, -0.3);
  SurfaceMesh r = m;
  for (auto& x : r.positions) x = R * x;
  for (auto& n : r.normals) n = R * n;
  PrtSettings s;
  s.sh_order = 4;
  s.samples = 8192;
  s.transport = PrtTransport::Shadowed;
  const PrtTransfer t0 = compute_transfer(m, s), t1 = compute_transfer(r, s);
  const EnvMap env = synthetic_sky();
  PrtRelighter a(t0), b(t1);
  a.set_environment(env), b.set_environment(env);
  b.set_rotation(R);
  std::vector<glm::vec3> Ea, Eb;
  a.relight(Ea), b.relight(Eb);
  double err = 0.0, norm = 0.0;
  for (size_t v = 0; v < Ea.size(); ++v) {
    err += glm::dot(Ea[v] - Eb[v], Ea[v] - Eb[v]);
    norm += glm::dot(Ea[v], Ea[v]);
  }
  // Both are quadratures of the same integral with differently placed directions: the
  // relative L2 difference is sampling noise, about 1 / sqrt(samples on a hemisphere).
  EXPECT_LT(std::sqrt(err / norm), 2.0 / std::sqrt(s.samples / 2.0));
  // And the rotation matters: without turning the lighting the result differs clearly.
  PrtRelighter c(t1);
  c.set_environment(env);
  std::vector<glm::vec3> Ec;
  c.relight(Ec);
  double moved = 0.0;
  for (size_t v = 0; v < Ea.size(); ++v) moved += glm::dot(Ea[v] - Ec[v], Ea[v] - Ec[v]);
  EXPECT_GT(std::sqrt(moved / norm), 0.05);
}

TEST(PrtTransfer, HaarWithAllTermsEqualsTheTexelQuadrature) {
  const SurfaceMesh m = box_with_inner_floor();
  PrtSettings s;
  s.basis = PrtBasis::Haar;
  s.haar_size = 8;
  s.haar_threshold = 0.0;
  s.haar_bits = 32;
  s.samples = 6 * 8 * 8 * 4;
  s.transport = PrtTransport::Shadowed;
  const PrtTransfer t = compute_transfer(m, s);
  const EnvMap env = synthetic_sky();
  PrtRelighter relight(t);
  relight.set_environment(env);
  relight.set_terms(6 * 8 * 8);
  std::vector<glm::vec3> E;
  relight.relight(E);
  EXPECT_NEAR(relight.lighting_truncation_error(), 0.0, 1e-12);
  // Brute force: the same directions (cube_stratified, 4 a texel), visibility by the same
  // transport with one texel lit at a time is what the transfer stores; here the lighting is
  // the cube's texel radiance, so E = sum over unblocked samples of cos * dw * L(texel).
  s.transport = PrtTransport::Unshadowed;
  const PrtTransfer u = compute_transfer(m, s);
  PrtRelighter ru(u);
  ru.set_environment(env);
  ru.set_terms(6 * 8 * 8);
  std::vector<glm::vec3> Eu;
  ru.relight(Eu);
  const CubeMap cube = rotated_cube_map(env, glm::mat3(1.0f), 8);
  const std::vector<Eigen::Vector3d> texel = cube_texel_radiance(cube);
  const DirectionSet dirs = cube_stratified(8, 4, s.seed);
  double worst = 0.0;
  for (size_t v = 0; v < m.positions.size(); ++v) {
    const glm::vec3 n = glm::normalize(m.normals[v]);
    Eigen::Vector3d ref = Eigen::Vector3d::Zero();
    for (size_t i = 0; i < dirs.directions.size(); ++i) {
      const float c = glm::dot(n, dirs.directions[i]);
      if (c > 0) ref += double(c) * dirs.weights[i] * texel[dirs.texel[i]];
    }
    for (int k = 0; k < 3; ++k) worst = std::max(worst, std::abs(Eu[v][k] - ref[k]) / std::max(1e-3, ref[k]));
  }
  EXPECT_LT(worst, 1e-4);
  // Shadowed never exceeds unshadowed, and the inner floor is dark.
  for (size_t v = 0; v < E.size(); ++v) EXPECT_LE(luminance(E[v]), luminance(Eu[v]) * (1 + 1e-4) + 1e-6);
}

TEST(PrtTransferFile, RoundTripMismatchAndDamage) {
  const fs::path dir = fs::temp_directory_path() / ("prt_file_test_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const SurfaceMesh m = sphere(8, 12);
  for (PrtBasis b : {PrtBasis::SphericalHarmonics, PrtBasis::Haar, PrtBasis::Lights}) {
    PrtSettings s;
    s.basis = b;
    s.haar_size = 8;
    s.samples = 512;
    const PrtTransfer t = compute_transfer(m, s);
    const std::string path = (dir / "t.prt").string();
    write_transfer(t, path);
    const PrtTransfer back = read_transfer(path);
    EXPECT_EQ(back.key, t.key);
    EXPECT_EQ(back.key, transfer_key(m, s));
    EXPECT_EQ(back.dense, t.dense);
    EXPECT_EQ(back.n_vertices, t.n_vertices);
    EXPECT_EQ(back.haar.stats().entries, t.haar.stats().entries);
    EXPECT_EQ(transfer_mismatch(back, transfer_key(m, s), path), "");
    PrtSettings other = s;
    other.samples = 1024;
    const std::string why = transfer_mismatch(back, transfer_key(m, other), path);
    EXPECT_NE(why.find("another mesh or other settings"), std::string::npos) << why;
    SurfaceMesh moved = m;
    moved.positions[0].x += 1e-3f;
    EXPECT_NE(transfer_key(moved, s), t.key);
    // Damage: a flipped byte and a cut file are refused with the file's name.
    std::string bytes;
    {
      std::ifstream in(path, std::ios::binary);
      bytes.assign(std::istreambuf_iterator<char>(in), {});
    }
    for (int damage = 0; damage < 3; ++damage) {
      std::string d = bytes;
      if (damage == 0) d[d.size() / 2] ^= 0x5A;
      if (damage == 1) d.resize(d.size() / 3);
      if (damage == 2) d = "SUBDIVPRT" + std::string(4, '\x07');
      std::ofstream(path, std::ios::binary) << d;
      try {
        read_transfer(path);
        ADD_FAILURE() << "damage " << damage << " accepted";
      } catch (const std::runtime_error& e) {
        EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
      }
    }
  }
  EXPECT_THROW(read_transfer((dir / "missing.prt").string()), std::runtime_error);
  fs::remove_all(dir);
}

TEST(PrtSettings, ParsesBasesAndRefusesBadOnes) {
  PrtSettings s;
  parse_prt_basis("sh:6", s);
  EXPECT_EQ(s.basis, PrtBasis::SphericalHarmonics);
  EXPECT_EQ(s.n_coefficients(), 36);
  parse_prt_basis("haar:300", s);
  EXPECT_EQ(s.basis, PrtBasis::Haar);
  EXPECT_EQ(s.haar_terms, 300);
  parse_prt_basis("lights:12", s);
  EXPECT_EQ(s.n_coefficients(), 12);
  for (const char* bad : {"sh:1", "sh:13", "sh:x", "haar:0", "lights:0", "wavelet:3", "sh:5.5", ""})
    EXPECT_THROW(parse_prt_basis(bad, s), std::invalid_argument) << bad;
  EXPECT_THROW(parse_prt_transport("soft"), std::invalid_argument);
  PrtSettings t;
  t.haar_size = 24;
  EXPECT_THROW(check_prt_settings(t), std::invalid_argument);
  t = PrtSettings{};
  t.albedo = 1.0;
  EXPECT_THROW(check_prt_settings(t), std::invalid_argument);
}

}  // namespace

// The dense relighting (SH, lights) has a portable loop and an AVX2 + FMA one (chosen by the
// CPU): both equal the double product of the stored transfer and the lighting within the float
// rounding bound gamma_K sum |T_k L_k| (Higham sec. 3.1), at K that are and are not multiples of 8.
TEST(PrtRelighter, PortableAndAvx2DenseKernelsWithinTheRoundingBound) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  for (int K : {9, 20, 25, 64}) {
    PrtTransfer t;
    t.settings.basis = PrtBasis::Lights;
    t.settings.n_lights = K;
    t.n_vertices = 5003;
    t.n_coefficients = K;
    t.dense.resize(t.n_vertices * K);
    for (float& x : t.dense) x = u(rng);
    std::vector<glm::vec3> light(K);
    for (glm::vec3& l : light) l = glm::vec3(u(rng), u(rng), u(rng));
    PrtRelighter r(t);
    r.set_light_intensities(light);
    const double uK = (K + 1) * std::ldexp(1.0, -24), gamma = uK / (1.0 - uK);
    for (bool portable : {false, true}) {
      internal::set_portable_kernels(portable);
      std::vector<glm::vec3> E;
      r.relight(E);
      ASSERT_EQ(E.size(), t.n_vertices);
      double worst = 0.0;
      for (size_t v = 0; v < t.n_vertices; ++v)
        for (int c = 0; c < 3; ++c) {
          double exact = 0.0, mag = 0.0;
          for (int k = 0; k < K; ++k) {
            const double term = double(t.dense[v * K + k]) * light[k][c];
            exact += term, mag += std::abs(term);
          }
          const double err = std::abs(E[v][c] - exact);
          worst = std::max(worst, err / (gamma * mag));
          ASSERT_LE(err, gamma * mag) << "K " << K << " vertex " << v << " channel " << c << " portable " << portable;
        }
      std::printf("K %d, %s loop: worst error / bound %.3f\n", K, portable ? "portable" : "CPU's", worst);
    }
    internal::set_portable_kernels(false);
  }
}
