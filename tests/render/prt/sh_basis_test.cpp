// Real spherical harmonics of any order (render/prt/sh_basis.h): the basis against the 9-term
// one of sh_irradiance.h and against closed forms, orthonormality by exact quadrature, the
// addition theorem, Ivanic-Ruedenberg rotations, map projection and the cosine-lobe constants.
#include "render/prt/sh_basis.h"
#include "render/core/sh_irradiance.h"

#include <gtest/gtest.h>
#include <tbb/task_arena.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <random>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

using namespace subdiv::render;

namespace {
constexpr double kPi = 3.14159265358979323846;

Eigen::Vector3d random_direction(std::mt19937& rng) {
  std::normal_distribution<double> normal;
  Eigen::Vector3d w(normal(rng), normal(rng), normal(rng));
  return w.normalized();
}

Eigen::Matrix3d random_rotation(std::mt19937& rng) {
  std::normal_distribution<double> normal;
  return Eigen::Quaterniond(normal(rng), normal(rng), normal(rng), normal(rng)).normalized().toRotationMatrix();
}

// Random directions plus the poles and points on the equator, where recurrences are at their
// edge cases.
std::vector<Eigen::Vector3d> test_directions(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::vector<Eigen::Vector3d> w = {
      {0, 0, 1}, {0, 0, -1}, {1, 0, 0}, {0, 1, 0}, Eigen::Vector3d(1, -1, 0).normalized()};
  for (int k = 0; k < n; ++k) w.push_back(random_direction(rng));
  return w;
}

std::vector<double> basis(int order, const Eigen::Vector3d& w) {
  std::vector<double> y(order * order);
  sh_basis(order, w, y.data());
  return y;
}

// f(w) = sum_k c_k Y_k(w) for one channel.
double evaluate(int order, const Eigen::VectorXd& c, const Eigen::Vector3d& w) {
  const std::vector<double> y = basis(order, w);
  return Eigen::Map<const Eigen::VectorXd>(y.data(), order * order).dot(c);
}

// Gauss-Legendre nodes and weights on [-1, 1] (Newton on P_n): exact for degree 2n - 1.
void gauss_legendre(int n, std::vector<double>& x, std::vector<double>& w) {
  x.resize(n), w.resize(n);
  for (int i = 0; i < n; ++i) {
    double t = std::cos(kPi * (i + 0.75) / (n + 0.5)), dp = 1;
    for (int it = 0; it < 100; ++it) {
      double p0 = 1, p1 = t;
      for (int k = 2; k <= n; ++k) {
        const double p2 = ((2 * k - 1) * t * p1 - (k - 1) * p0) / k;
        p0 = p1, p1 = p2;
      }
      dp = n * (t * p1 - p0) / (t * t - 1);
      const double step = p1 / dp;
      t -= step;
      if (std::abs(step) < 1e-16) break;
    }
    x[i] = t, w[i] = 2 / ((1 - t * t) * dp * dp);
  }
}

template <class F>
EnvMap make_map(int w, int h, F radiance) {
  EnvMap m;
  m.width = w, m.height = h;
  m.rgb.assign(size_t(w) * h * 3, 0.0f);
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i) m.set_texel(i, j, radiance(i, j, equirect_texel_direction(w, h, i, j)));
  return m;
}

double max_norm(const std::vector<Eigen::Vector3d>& a) {
  double n = 0;
  for (const auto& v : a) n = std::max(n, v.cwiseAbs().maxCoeff());
  return n;
}
}  // namespace

TEST(ShBasis, Order3EqualsSh9Basis) {
  double worst = 0;
  for (const auto& w : test_directions(10000, 1)) {
    const std::vector<double> y = basis(3, w);
    const std::array<double, 9> y9 = sh9_basis(w);
    for (int k = 0; k < 9; ++k) worst = std::max(worst, std::abs(y[k] - y9[k]));
  }
  EXPECT_LT(worst, 1e-6);  // sh9_basis has 6-digit constants
  std::printf("  worst |sh_basis - sh9_basis| = %.3g\n", worst);
}

// Band 3 against the closed forms of Sloan's "Stupid SH tricks" (appendix A2) without the
// Condon-Shortley signs: fixes the convention beyond sh9 (the sign of the sin(m phi) terms).
TEST(ShBasis, Band3MatchesClosedForms) {
  for (const auto& w : test_directions(200, 2)) {
    const double x = w.x(), y = w.y(), z = w.z();
    const double expected[7] = {0.5900435899 * y * (3 * x * x - y * y), 2.8906114426 * x * y * z,
                                0.4570457995 * y * (5 * z * z - 1),     0.3731763326 * z * (5 * z * z - 3),
                                0.4570457995 * x * (5 * z * z - 1),     1.4453057213 * z * (x * x - y * y),
                                0.5900435899 * x * (x * x - 3 * y * y)};
    const std::vector<double> b = basis(4, w);
    for (int m = -3; m <= 3; ++m) EXPECT_NEAR(b[sh_index(3, m)], expected[m + 3], 1e-9) << "m = " << m;
  }
}

TEST(ShBasis, FloatOverloadMatchesDouble) {
  double worst = 0;
  for (const auto& w : test_directions(1000, 3)) {
    std::vector<float> yf(144);
    sh_basis(12, w.cast<float>().eval(), yf.data());
    const std::vector<double> y = basis(12, w);
    for (int k = 0; k < 144; ++k) worst = std::max(worst, std::abs(yf[k] - y[k]));
  }
  EXPECT_LT(worst, 1e-5);  // |Y| < 1.4 up to l = 11
  std::printf("  worst |float - double| at order 12 = %.3g\n", worst);
}

// Gram matrix by product quadrature: Gauss-Legendre in z (24 nodes, exact to degree 47) times
// 48 uniform azimuths (exact for trigonometric degree < 48); products of two basis functions of
// order 12 are polynomials of degree <= 22, so the quadrature is exact.
TEST(ShBasis, IsOrthonormalUpToOrder12) {
  const int order = 12, terms = order * order, nz = 24, nphi = 48;
  std::vector<double> z, wz;
  gauss_legendre(nz, z, wz);
  Eigen::MatrixXd gram = Eigen::MatrixXd::Zero(terms, terms);
  for (int a = 0; a < nz; ++a)
    for (int b = 0; b < nphi; ++b) {
      const double phi = 2 * kPi * (b + 0.3) / nphi, r = std::sqrt(1 - z[a] * z[a]);
      const std::vector<double> y = basis(order, {r * std::cos(phi), r * std::sin(phi), z[a]});
      const Eigen::Map<const Eigen::VectorXd> v(y.data(), terms);
      gram += (wz[a] * 2 * kPi / nphi) * v * v.transpose();
    }
  const double worst8 = (gram.topLeftCorner(64, 64) - Eigen::MatrixXd::Identity(64, 64)).cwiseAbs().maxCoeff();
  const double worst12 = (gram - Eigen::MatrixXd::Identity(terms, terms)).cwiseAbs().maxCoeff();
  EXPECT_LT(worst8, 1e-10);
  EXPECT_LT(worst12, 1e-10);
  std::printf("  worst |Gram - I|: order 8 %.3g, order 12 %.3g\n", worst8, worst12);
}

TEST(ShBasis, AdditionTheorem) {
  double worst = 0;
  for (const auto& w : test_directions(2000, 4)) {
    const std::vector<double> y = basis(kMaxShOrder, w);
    for (int l = 0; l < kMaxShOrder; ++l) {
      double sum = 0;
      for (int m = -l; m <= l; ++m) sum += y[sh_index(l, m)] * y[sh_index(l, m)];
      worst = std::max(worst, std::abs(sum - (2 * l + 1) / (4 * kPi)));
    }
  }
  EXPECT_LT(worst, 1e-12);
  std::printf("  worst |sum_m Y_lm^2 - (2l+1)/(4 pi)| = %.3g\n", worst);
}

TEST(ShBasis, BadArgumentsThrow) {
  double y[1];
  for (int order : {0, -1, 13}) {
    EXPECT_THROW(sh_terms(order), std::invalid_argument);
    EXPECT_THROW(sh_basis(order, Eigen::Vector3d(0, 0, 1), y), std::invalid_argument);
    EXPECT_THROW(ShRotation(Eigen::Matrix3d::Identity(), order), std::invalid_argument);
  }
  try {
    sh_terms(13);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("order 13"), std::string::npos) << e.what();
  }
  EnvMap map = make_map(8, 4, [](int, int, const Eigen::Vector3d&) { return Eigen::Vector3f(1, 1, 1); });
  EXPECT_THROW(project_sh(map, 13), std::invalid_argument);
  EXPECT_THROW(project_sh(EnvMap{}, 3), std::invalid_argument);
  map.rgb.pop_back();
  EXPECT_THROW(project_sh(map, 3), std::invalid_argument);
  EXPECT_THROW(sh_cosine_lobe(-1), std::invalid_argument);
  EXPECT_THROW(ShRotation(Eigen::Vector3d(1, 1, -1).asDiagonal(), 3), std::invalid_argument);  // reflection
  EXPECT_THROW(ShRotation(2 * Eigen::Matrix3d::Identity(), 3), std::invalid_argument);
  const ShRotation rotation(Eigen::Matrix3d::Identity(), 3);
  EXPECT_THROW(rotation.band(3), std::out_of_range);
  EXPECT_THROW(rotation.apply(std::vector<Eigen::Vector3d>(8)), std::invalid_argument);
  EXPECT_EQ(sh_terms(1), 1);
  EXPECT_EQ(sh_terms(12), 144);
}

TEST(ShRotation, IsOrthogonalAndIdentityAtIdentity) {
  std::mt19937 rng(5);
  double worst = 0;
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::MatrixXd d = ShRotation(random_rotation(rng), 8).matrix();
    worst = std::max(worst, (d.transpose() * d - Eigen::MatrixXd::Identity(64, 64)).cwiseAbs().maxCoeff());
  }
  EXPECT_LT(worst, 1e-12);
  const Eigen::MatrixXd identity = ShRotation(Eigen::Matrix3d::Identity(), 12).matrix();
  const double id_error = (identity - Eigen::MatrixXd::Identity(144, 144)).cwiseAbs().maxCoeff();
  EXPECT_LT(id_error, 1e-15);
  std::printf("  worst |D^T D - I| (order 8) = %.3g, |D(I) - I| (order 12) = %.3g\n", worst, id_error);
}

TEST(ShRotation, Band1IsRInYzxOrder) {
  std::mt19937 rng(6);
  const Eigen::Matrix3d r = random_rotation(rng);
  const ShRotation rotation(r, 2);
  const int axis[3] = {1, 2, 0};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) EXPECT_EQ(rotation.band(1)(i, j), r(axis[i], axis[j]));
  EXPECT_EQ(rotation.band(0)(0, 0), 1.0);
}

TEST(ShRotation, ComposesAsMatrices) {
  std::mt19937 rng(7);
  double worst = 0;
  for (int trial = 0; trial < 10; ++trial) {
    const Eigen::Matrix3d r1 = random_rotation(rng), r2 = random_rotation(rng);
    const Eigen::MatrixXd d12 = ShRotation(r1 * r2, 10).matrix();
    const Eigen::MatrixXd d1d2 = ShRotation(r1, 10).matrix() * ShRotation(r2, 10).matrix();
    worst = std::max(worst, (d12 - d1d2).cwiseAbs().maxCoeff());
  }
  EXPECT_LT(worst, 1e-12);
  std::printf("  worst |D(R1 R2) - D(R1) D(R2)| (order 10) = %.3g\n", worst);
}

// The defining property: g(w) = f(R^T w) has coefficients D(R) c. Order 8 and the maximum 12.
TEST(ShRotation, RotatesFunctionsPointwise) {
  std::mt19937 rng(8);
  std::normal_distribution<double> normal;
  for (int order : {8, kMaxShOrder}) {
    double worst = 0;
    for (int trial = 0; trial < 10; ++trial) {
      const int terms = order * order;
      Eigen::VectorXd c(terms);
      for (int k = 0; k < terms; ++k) c[k] = normal(rng);
      const Eigen::Matrix3d r = random_rotation(rng);
      const Eigen::VectorXd dc = ShRotation(r, order).matrix() * c;
      for (const auto& w : test_directions(200, 100 + trial))
        worst = std::max(worst, std::abs(evaluate(order, dc, w) - evaluate(order, c, r.transpose() * w)));
    }
    EXPECT_LT(worst, 1e-10) << "order " << order;
    std::printf("  order %d: worst |g(w) - f(R^T w)| = %.3g (coefficients ~ N(0, 1))\n", order, worst);
  }
}

TEST(ShRotation, ApplyMatchesTheMatrix) {
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> uniform(-1, 1);
  const ShRotation rotation(random_rotation(rng), 8);
  const Eigen::MatrixXd d = rotation.matrix();
  std::vector<Eigen::Vector3d> c(64);
  for (auto& v : c) v = Eigen::Vector3d(uniform(rng), uniform(rng), uniform(rng));
  const std::vector<Eigen::Vector3d> rotated = rotation.apply(c);
  std::vector<float> in(192), out(192), in_place(192);
  for (int k = 0; k < 64; ++k)
    for (int ch = 0; ch < 3; ++ch) in[3 * k + ch] = in_place[3 * k + ch] = static_cast<float>(c[k][ch]);
  rotation.apply(in.data(), out.data(), 3);
  rotation.apply(in_place.data(), in_place.data(), 3);
  for (int ch = 0; ch < 3; ++ch) {
    Eigen::VectorXd column(64);
    for (int k = 0; k < 64; ++k) column[k] = c[k][ch];
    const Eigen::VectorXd expected = d * column;
    for (int k = 0; k < 64; ++k) {
      EXPECT_NEAR(rotated[k][ch], expected[k], 1e-14);
      EXPECT_NEAR(out[3 * k + ch], expected[k], 1e-5);
      EXPECT_EQ(in_place[3 * k + ch], out[3 * k + ch]);
    }
  }
}

// A band-limited map f = sum of a few Y_k (different per channel), sampled at texel centres.
// The projection is exact in azimuth (uniform samples) and second order in the polar angle.
TEST(ProjectSh, RecoversBandLimitedCoefficients) {
  const int order = 8;
  const std::vector<std::pair<int, Eigen::Vector3d>> terms = {{0, {2.0, 1.5, 1.0}},
                                                              {sh_index(1, -1), {0.5, 0, -0.3}},
                                                              {sh_index(2, 1), {0.2, 0.4, 0}},
                                                              {sh_index(3, -2), {0, 0.3, 0.1}},
                                                              {sh_index(5, 4), {-0.2, 0, 0.25}},
                                                              {sh_index(7, 0), {0.1, -0.1, 0.2}},
                                                              {sh_index(7, -7), {0.15, 0.05, 0}}};
  const EnvMap map = make_map(512, 256, [&](int, int, const Eigen::Vector3d& w) {
    const std::vector<double> y = basis(order, w);
    Eigen::Vector3d v = Eigen::Vector3d::Zero();
    for (const auto& [k, c] : terms) v += y[k] * c;
    return Eigen::Vector3f(v.cast<float>());
  });
  std::vector<Eigen::Vector3d> expected(64, Eigen::Vector3d::Zero());
  for (const auto& [k, c] : terms) expected[k] = c;
  const std::vector<Eigen::Vector3d> projected = project_sh(map, order);
  ASSERT_EQ(projected.size(), 64u);
  double worst = 0;
  for (int k = 0; k < 64; ++k) worst = std::max(worst, (projected[k] - expected[k]).cwiseAbs().maxCoeff());
  EXPECT_LT(worst, 1e-4);  // measured 3e-5: the midpoint rule in the polar angle
  std::printf("  worst coefficient error (512 x 256, order 8) = %.3g\n", worst);
}

TEST(ProjectSh, IsDeterministicAndMatchesProjectSh9) {
  std::mt19937 rng(10);
  std::uniform_real_distribution<float> uniform(0, 1);
  const EnvMap map = make_map(128, 64, [&](int, int, const Eigen::Vector3d&) {
    return Eigen::Vector3f(uniform(rng), uniform(rng), uniform(rng));
  });
  const std::vector<Eigen::Vector3d> parallel = project_sh(map, 6);
  std::vector<Eigen::Vector3d> serial;
  tbb::task_arena(1).execute([&] { serial = project_sh(map, 6); });
  for (int k = 0; k < 36; ++k) EXPECT_EQ(parallel[k], serial[k]) << k;  // bit for bit
  const ShCoefficients sh9 = project_sh9(map);
  const std::vector<Eigen::Vector3d> sh3 = project_sh(map, 3);
  for (int k = 0; k < 9; ++k) {
    EXPECT_LT((sh3[k] - sh9.c[k]).norm(), 2e-6 * sh9.c[0].norm()) << k;  // 6-digit constants
    EXPECT_EQ(sh3[k], parallel[k]) << k;                                 // the lower bands do not depend on the order
  }
}

// rotate_about_up(map, a) is g(d) = f(R_y(a)^T d) (env_map.h), so its projection is
// D(R_y(a)) times the map's. An angle of a whole number of texels makes rotate_about_up an
// exact column shift, and the discrete projection is then exactly equivariant, for any map.
TEST(ProjectSh, RotationAboutUpMatchesTheRotatedMap) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> uniform(0, 1);
  const EnvMap map = make_map(512, 256, [&](int i, int j, const Eigen::Vector3d& w) {
    return Eigen::Vector3f(uniform(rng) + (w.x() > 0.3 ? 2.0f : 0.0f), float(1 + w.z() * w.y()),
                           float(i < 100 && j < 80 ? 5 : 1));
  });
  const int order = 8;
  const double a = 2 * kPi * 37 / 512;
  const Eigen::Matrix3d ry = Eigen::AngleAxisd(a, Eigen::Vector3d::UnitY()).toRotationMatrix();
  ASSERT_NEAR(ry(0, 2), std::sin(a), 1e-15);  // R_y(a) = [c 0 s; 0 1 0; -s 0 c] as in env_map.h
  const std::vector<Eigen::Vector3d> c = project_sh(map, order);
  const std::vector<Eigen::Vector3d> rotated = project_sh(rotate_about_up(map, a), order);
  const std::vector<Eigen::Vector3d> predicted = ShRotation(ry, order).apply(c);
  const std::vector<Eigen::Vector3d> wrong_sign = ShRotation(ry.transpose(), order).apply(c);
  double worst = 0, wrong = 0;
  for (int k = 0; k < order * order; ++k) {
    worst = std::max(worst, (predicted[k] - rotated[k]).cwiseAbs().maxCoeff());
    wrong = std::max(wrong, (wrong_sign[k] - rotated[k]).cwiseAbs().maxCoeff());
  }
  const double scale = max_norm(rotated);
  EXPECT_LT(worst / scale, 1e-6);
  EXPECT_GT(wrong / scale, 0.01) << "the test map cannot tell the rotation's sign";
  std::printf("  relative error %.3g (the opposite rotation: %.3g)\n", worst / scale, wrong / scale);
}

TEST(CosineLobe, MatchesRamamoorthiHanrahanAndTheIntegral) {
  EXPECT_DOUBLE_EQ(sh_cosine_lobe(0), kPi);
  EXPECT_DOUBLE_EQ(sh_cosine_lobe(1), 2 * kPi / 3);
  EXPECT_DOUBLE_EQ(sh_cosine_lobe(2), kPi / 4);
  EXPECT_DOUBLE_EQ(sh_cosine_lobe(3), 0.0);
  EXPECT_DOUBLE_EQ(sh_cosine_lobe(4), -kPi / 24);
  EXPECT_DOUBLE_EQ(sh_cosine_lobe(6), kPi / 64);
  // A_l = 2 pi integral_0^1 t P_l(t) dt (Funk-Hecke), by 16-point Gauss-Legendre on [0, 1]
  // (exact up to degree 31).
  std::vector<double> x, w;
  gauss_legendre(16, x, w);
  for (int l = 0; l < 24; ++l) {
    double integral = 0;
    for (int i = 0; i < 16; ++i) {
      const double t = 0.5 * (x[i] + 1);
      double p0 = 1, p1 = t;
      for (int k = 2; k <= l; ++k) {
        const double p2 = ((2 * k - 1) * t * p1 - (k - 1) * p0) / k;
        p0 = p1, p1 = p2;
      }
      integral += 0.5 * w[i] * t * (l == 0 ? p0 : p1);
    }
    EXPECT_NEAR(sh_cosine_lobe(l), 2 * kPi * integral, 1e-14) << "l = " << l;
  }
}

// E(n) = sum A_l L_lm Y_lm(n) at order 3 against sh9_irradiance (R&H's 6-digit constants).
TEST(CosineLobe, Order3ReproducesSh9Irradiance) {
  std::mt19937 rng(12);
  std::uniform_real_distribution<float> uniform(0, 1);
  const EnvMap map = make_map(128, 64, [&](int, int, const Eigen::Vector3d& d) {
    return Eigen::Vector3f(uniform(rng) * (1.5f + float(d.y())), uniform(rng), 4 * uniform(rng) * uniform(rng));
  });
  const std::vector<Eigen::Vector3d> c = project_sh(map, 3);
  const ShCoefficients sh9 = project_sh9(map);
  double worst = 0;
  for (const auto& n : test_directions(500, 13)) {
    const std::vector<double> y = basis(3, n);
    Eigen::Vector3d e = Eigen::Vector3d::Zero();
    for (int l = 0; l < 3; ++l)
      for (int m = -l; m <= l; ++m) e += sh_cosine_lobe(l) * y[sh_index(l, m)] * c[sh_index(l, m)];
    const Eigen::Vector3d reference = sh9_irradiance(sh9, n);
    worst = std::max(worst, ((e - reference).array() / reference.array()).abs().maxCoeff());
  }
  EXPECT_LT(worst, 1e-5);
  std::printf("  worst relative difference from sh9_irradiance = %.3g\n", worst);
}
