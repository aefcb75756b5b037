// Haar wavelets on cube maps and the sparse transfer matrix of all-frequency PRT (Ng,
// Ramamoorthi & Hanrahan 2003) against brute-force texel-domain references.
#include "render/prt/haar_cube.h"
#include "render/prt/internal/cpu_features.h"
#include "render/prt/sparse_transfer.h"

#include <gtest/gtest.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <numeric>
#include <random>
#include <sstream>

using namespace subdiv::render;

namespace {
constexpr double kPi = 3.14159265358979323846;

std::vector<double> random_values(std::size_t n, unsigned seed, double lo = -1.0, double hi = 1.0) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(lo, hi);
  std::vector<double> v(n);
  for (double& x : v) x = u(rng);
  return v;
}

std::vector<Eigen::Vector3d> random_rgb(std::size_t n, unsigned seed, double lo = -1.0, double hi = 1.0) {
  const std::vector<double> v = random_values(3 * n, seed, lo, hi);
  std::vector<Eigen::Vector3d> c(n);
  for (std::size_t i = 0; i < n; ++i) c[i] = {v[3 * i], v[3 * i + 1], v[3 * i + 2]};
  return c;
}

double dot(const std::vector<double>& a, const std::vector<double>& b) {
  return std::inner_product(a.begin(), a.end(), b.begin(), 0.0);
}

// Dense texel-domain lighting of a term list: inverse cube transform in double.
std::vector<Eigen::Vector3d> texel_lighting(const std::vector<LightingTerm>& terms, int n) {
  std::vector<Eigen::Vector3d> c = expand_lighting_terms(terms, n);
  for (int ch = 0; ch < 3; ++ch) haar_inverse_cube(c.data()->data() + ch, n, 3);
  return c;
}

// A test sky: a soft gradient plus a few small bright sources.
CubeMap test_sky(int n) {
  CubeMap cube = make_cube_map(n);
  const Eigen::Vector3d suns[3] = {Eigen::Vector3d(0.3, 0.8, 0.5).normalized(),
                                   Eigen::Vector3d(-0.7, 0.2, -0.4).normalized(), Eigen::Vector3d(0, -1, 0)};
  for (int f = 0; f < 6; ++f)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const Eigen::Vector3d w = cube_texel_direction(f, n, i, j);
        Eigen::Vector3d c = Eigen::Vector3d(0.2, 0.3, 0.5) * (1.0 + w.y());
        for (int s = 0; s < 3; ++s)
          c += Eigen::Vector3d(20.0, 15.0 - 5 * s, 8.0 + 4 * s) * std::pow(std::max(0.0, w.dot(suns[s])), 200.0);
        cube.set_texel(f, i, j, c.cast<float>());
      }
  return cube;
}

}  // namespace

TEST(HaarCube, BadSizeThrowsNamingN) {
  for (int n : {0, 1, 3, 6, 12, 100, 257, 512, -4}) {
    try {
      check_haar_size(n);
      ADD_FAILURE() << "N = " << n << " accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("N = " + std::to_string(n)), std::string::npos) << e.what();
    }
    std::vector<double> face(4096, 0.0);
    EXPECT_THROW(haar_forward_face(face.data(), n), std::invalid_argument) << n;
    EXPECT_THROW(haar_support(n, 0), std::invalid_argument) << n;
    EXPECT_THROW(SparseTransferBuilder(n, 10), std::invalid_argument) << n;
  }
  for (int n = 2; n <= 256; n *= 2) EXPECT_NO_THROW(check_haar_size(n)) << n;
  EXPECT_EQ(haar_cube_coefficients(32), 6144);
}

TEST(HaarCube, OrthonormalEnergyParsevalAndInverse) {
  double worst_energy = 0, worst_dot = 0, worst_inverse = 0, worst_float = 0;
  for (int n = 2; n <= 64; n *= 2) {
    const std::size_t nn = static_cast<std::size_t>(n) * n;
    const std::vector<double> x = random_values(nn, 10 + n), y = random_values(nn, 20 + n, 0.0, 5.0);
    std::vector<double> X = x, Y = y;
    haar_forward_face(X.data(), n);
    haar_forward_face(Y.data(), n);
    worst_energy = std::max(worst_energy, std::abs(dot(X, X) - dot(x, x)) / dot(x, x));
    worst_dot = std::max(worst_dot, std::abs(dot(X, Y) - dot(x, y)) / std::sqrt(dot(x, x) * dot(y, y)));
    haar_inverse_face(X.data(), n);
    for (std::size_t i = 0; i < nn; ++i) worst_inverse = std::max(worst_inverse, std::abs(X[i] - x[i]));
    // Stride 3 (one channel of interleaved RGB) and the cube transform agree with stride 1.
    std::vector<double> rgb(3 * 6 * nn, 7.0), cube(6 * nn);
    for (std::size_t i = 0; i < 6 * nn; ++i) rgb[3 * i + 1] = cube[i] = x[i % nn] * (1 + int(i / nn));
    haar_forward_cube(rgb.data() + 1, n, 3);
    haar_forward_cube(cube.data(), n);
    std::vector<double> face = x;
    haar_forward_face(face.data(), n);
    for (std::size_t i = 0; i < 6 * nn; ++i) {
      ASSERT_EQ(rgb[3 * i + 1], cube[i]);
      ASSERT_EQ(rgb[3 * i], 7.0);
      ASSERT_NEAR(cube[i], face[i % nn] * (1 + int(i / nn)), 1e-12);
    }
    std::vector<float> xf(x.begin(), x.end());
    haar_forward_face(xf.data(), n);
    haar_inverse_face(xf.data(), n);
    for (std::size_t i = 0; i < nn; ++i) worst_float = std::max(worst_float, std::abs(double(xf[i]) - x[i]));
  }
  std::printf("worst: energy %.3g, Parseval %.3g, inverse %.3g (double), inverse %.3g (float)\n", worst_energy,
              worst_dot, worst_inverse, worst_float);
  EXPECT_LT(worst_energy, 1e-12);
  EXPECT_LT(worst_dot, 1e-12);
  EXPECT_LT(worst_inverse, 1e-12);
  EXPECT_LT(worst_float, 1e-6);
}

TEST(HaarCube, BasisFunctionsOrthonormalWithTheirSupportN8) {
  const int n = 8, nn = n * n;
  std::vector<std::vector<double>> basis(nn);
  for (int k = 0; k < nn; ++k) {
    basis[k].assign(nn, 0.0);
    basis[k][k] = 1.0;
    haar_inverse_face(basis[k].data(), n);
    // +-1/side on the support square, 0 elsewhere.
    const HaarSupport s = haar_support(n, k);
    for (int r = 0; r < n; ++r)
      for (int c = 0; c < n; ++c) {
        const bool inside = r >= s.row && r < s.row + s.side && c >= s.col && c < s.col + s.side;
        EXPECT_NEAR(std::abs(basis[k][r * n + c]), inside ? 1.0 / s.side : 0.0, 1e-15) << k << " " << r << " " << c;
      }
  }
  double worst = 0;
  for (int a = 0; a < nn; ++a)
    for (int b = 0; b < nn; ++b) worst = std::max(worst, std::abs(dot(basis[a], basis[b]) - (a == b ? 1.0 : 0.0)));
  std::printf("worst |<psi_a, psi_b> - delta_ab| = %.3g over %d pairs\n", worst, nn * nn);
  EXPECT_LT(worst, 1e-12);
}

TEST(HaarCube, KnownCoefficients) {
  const int n = 16, nn = n * n;
  auto expect_only = [&](std::vector<double> face, int index, double value) {
    haar_forward_face(face.data(), n);
    for (int i = 0; i < nn; ++i) EXPECT_NEAR(face[i], i == index ? value : 0.0, 1e-12) << "coefficient " << i;
  };
  expect_only(std::vector<double>(nn, 2.5), 0, 2.5 * n);  // constant: the scaling coefficient only
  std::vector<double> lr(nn), tb(nn), diag(nn), fine(nn, 0.0);
  for (int r = 0; r < n; ++r)
    for (int c = 0; c < n; ++c) {
      lr[r * n + c] = c < n / 2 ? 1 : -1;
      tb[r * n + c] = r < n / 2 ? 1 : -1;
      diag[r * n + c] = lr[r * n + c] * tb[r * n + c];
    }
  expect_only(lr, 1, n);        // coarsest horizontal detail: row 0, col 1
  expect_only(tb, n, n);        // coarsest vertical detail: row 1, col 0
  expect_only(diag, n + 1, n);  // coarsest diagonal: row 1, col 1
  // Finest horizontal step on the 2 x 2 block at rows 4-5, columns 6-7: row 2, col N/2 + 3.
  fine[4 * n + 6] = fine[5 * n + 6] = 1, fine[4 * n + 7] = fine[5 * n + 7] = -1;
  expect_only(fine, 2 * n + n / 2 + 3, 2.0);
  const HaarSupport s = haar_support(n, 2 * n + n / 2 + 3);
  EXPECT_EQ(s.level, 3);
  EXPECT_EQ(s.side, 2);
  EXPECT_EQ(s.row, 4);
  EXPECT_EQ(s.col, 6);
  // A constant cube map: the 6 scaling coefficients only.
  CubeMap cube = make_cube_map(n);
  for (auto& face : cube.faces) std::fill(face.begin(), face.end(), 0.5f);
  const std::vector<Eigen::Vector3d> c = cube_to_haar(cube);
  for (int i = 0; i < 6 * nn; ++i) EXPECT_NEAR(c[i].x(), i % nn == 0 ? 0.5 * n : 0.0, 1e-12) << i;
}

TEST(HaarCube, AreaWeightsAreSupportSolidAngles) {
  const int n = 32, nn = n * n;
  const std::vector<double> w = haar_area_weights(n);
  ASSERT_EQ(w.size(), 6u * nn);
  const double face = 4 * kPi / 6;
  EXPECT_NEAR(w[0], face, 1e-12);
  EXPECT_NEAR(w[1], face, 1e-12);
  EXPECT_NEAR(w[5 * nn + n + 1], face, 1e-12);
  // Each (level, orientation) band tiles the face: its weights add up to the face's solid angle.
  for (int h = 1; h < n; h *= 2) {
    double horizontal = 0, vertical = 0, diagonal = 0;
    for (int r = 0; r < h; ++r)
      for (int c = 0; c < h; ++c) {
        horizontal += w[3 * nn + r * n + h + c];
        vertical += w[3 * nn + (h + r) * n + c];
        diagonal += w[3 * nn + (h + r) * n + h + c];
      }
    EXPECT_NEAR(horizontal, face, 1e-12) << h;
    EXPECT_NEAR(vertical, face, 1e-12) << h;
    EXPECT_NEAR(diagonal, face, 1e-12) << h;
  }
  // A finest-level support at the face centre subtends more than one at the corner.
  EXPECT_GT(w[(n / 2 + n / 4) * n + n / 2 + n / 4], w[(n / 2) * n + n / 2]);
  EXPECT_NEAR(w[(n / 2) * n + n / 2], cube_texel_solid_angle(n / 2, 0, 0), 1e-15);
}

TEST(HaarCube, SelectionKeepsTheLargestByWeight) {
  const int n = 8, count = 6 * n * n;
  std::vector<Eigen::Vector3d> c = random_rgb(count, 3);
  for (int i = 100; i < 200; ++i) c[i] = c[99];  // 101 tied magnitudes: lower indices go first
  const std::vector<double> area = haar_area_weights(n);
  for (HaarSelection mode : {HaarSelection::Magnitude, HaarSelection::AreaWeighted}) {
    std::vector<int> order(count);
    std::iota(order.begin(), order.end(), 0);
    auto weight = [&](int i) {
      return haar_term_magnitude(c[i]) * (mode == HaarSelection::AreaWeighted ? area[i] : 1.0);
    };
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return weight(a) > weight(b); });
    const int tied = static_cast<int>(std::find(order.begin(), order.end(), 99) - order.begin());
    for (int k : {0, 1, 2, 10, 100, tied + 50, count - 1, count, count + 50}) {
      const std::vector<LightingTerm> terms = select_lighting_terms(c, n, k, mode);
      std::vector<int> expected(order.begin(), order.begin() + std::min(k, count));
      std::sort(expected.begin(), expected.end());
      ASSERT_EQ(terms.size(), expected.size()) << k;
      for (std::size_t t = 0; t < terms.size(); ++t) {
        ASSERT_EQ(terms[t].index, expected[t]) << "k " << k << " term " << t;
        ASSERT_EQ(terms[t].rgb, c[terms[t].index]);
      }
    }
  }
  EXPECT_NEAR(haar_term_magnitude({1, -2, 3}), 0.2126 + 2 * 0.7152 + 3 * 0.0722, 1e-15);
  EXPECT_THROW(select_lighting_terms(c, n, -1), std::invalid_argument);
  EXPECT_THROW(select_lighting_terms(c, 16, 5), std::invalid_argument);
}

TEST(HaarCube, ApproximationErrorFallsWithKToZero) {
  const int n = 16, count = 6 * n * n;
  const CubeMap sky = test_sky(n);
  const std::vector<Eigen::Vector3d> L = cube_texel_radiance(sky), c = cube_to_haar(sky);
  double norm = 0;
  for (const auto& x : L) norm += x.squaredNorm();
  norm = std::sqrt(norm);
  for (HaarSelection mode : {HaarSelection::Magnitude, HaarSelection::AreaWeighted}) {
    double previous = INFINITY, worst_parseval = 0;
    for (int k = 0; k <= count; k += k < 64 ? 1 : 17) {
      const std::vector<LightingTerm> terms = select_lighting_terms(c, n, std::min(k, count), mode);
      const std::vector<Eigen::Vector3d> approx = texel_lighting(terms, n), dense = expand_lighting_terms(terms, n);
      double texel = 0, wavelet = 0;
      for (int i = 0; i < count; ++i)
        texel += (approx[i] - L[i]).squaredNorm(), wavelet += (dense[i] - c[i]).squaredNorm();
      texel = std::sqrt(texel) / norm, wavelet = std::sqrt(wavelet) / norm;
      worst_parseval = std::max(worst_parseval, std::abs(texel - wavelet));
      EXPECT_LE(texel, previous + 1e-12) << "k " << k;
      previous = texel;
      if (k == 0) {
        EXPECT_NEAR(texel, 1.0, 1e-12);
      }
      if (k == 64) std::printf("mode %d: relative L2 error with 64 of %d terms %.4f\n", int(mode), count, texel);
    }
    const std::vector<Eigen::Vector3d> all = texel_lighting(select_lighting_terms(c, n, count, mode), n);
    double err = 0;
    for (int i = 0; i < count; ++i) err += (all[i] - L[i]).squaredNorm();
    EXPECT_LT(std::sqrt(err) / norm, 1e-14);
    EXPECT_LT(worst_parseval, 1e-12);
  }
  // Float cube round trip.
  const CubeMap back = haar_to_cube(c, n);
  for (int f = 0; f < 6; ++f)
    for (std::size_t i = 0; i < sky.faces[f].size(); ++i)
      EXPECT_NEAR(back.faces[f][i], sky.faces[f][i], 1e-6 * (1 + std::abs(sky.faces[f][i])));
}

namespace {

// Random positive texel-domain transfer (solid angle times a visibility-like mask).
std::vector<std::vector<float>> random_texel_transfer(int n, int vertices, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<std::vector<float>> T(vertices, std::vector<float>(6 * n * n));
  for (auto& t : T)
    for (int f = 0; f < 6; ++f)
      for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i)
          t[(f * n + j) * n + i] = static_cast<float>(cube_texel_solid_angle(n, i, j) * (u(rng) < 0.3 ? 0.0 : u(rng)));
  return T;
}

SparseTransfer build(int n, const std::vector<std::vector<float>>& wavelet, const TransferOptions& o, bool parallel) {
  SparseTransferBuilder b(n, static_cast<int>(wavelet.size()), o);
  if (parallel)
    tbb::parallel_for(0, int(wavelet.size()), [&](int v) { b.add(v, wavelet[v].data()); });
  else
    for (int v = int(wavelet.size()) - 1; v >= 0; --v) b.add(v, wavelet[v].data());
  return b.build();
}

std::vector<std::vector<float>> to_wavelet(std::vector<std::vector<float>> T, int n) {
  for (auto& t : T) haar_forward_cube(t.data(), n);
  return T;
}

std::string serialise(const SparseTransfer& t) {
  std::ostringstream out;
  t.write(out);
  return out.str();
}

}  // namespace

TEST(SparseTransfer, ExactWithAllTermsAndNoTruncation) {
  double worst = 0, worst_sum = 0;
  for (int n : {8, 16}) {
    const int vertices = 37, count = 6 * n * n;
    const std::vector<std::vector<float>> texel = random_texel_transfer(n, vertices, 5);
    const CubeMap sky = test_sky(n);
    const std::vector<Eigen::Vector3d> L = cube_texel_radiance(sky);
    TransferOptions o;
    o.quantisation = TransferQuantisation::Float32;
    o.tile_vertices = n == 8 ? 5 : 1024;  // 8 tiles, the last one partial
    SparseTransferBuilder builder(n, vertices, o);
    tbb::parallel_for(0, vertices, [&](int v) {
      std::vector<float> t = texel[v];
      builder.add_texel(v, t.data());
    });
    const SparseTransfer transfer = builder.build();
    EXPECT_EQ(transfer.stats().truncation_error, 0.0);
    EXPECT_EQ(transfer.stats().quantisation_error, 0.0);
    const std::vector<LightingTerm> terms = select_lighting_terms(cube_to_haar(sky), n, count);
    std::size_t entries = 0;
    for (int i = 0; i < count; ++i) entries += transfer.row_entries(i);
    EXPECT_EQ(entries, transfer.stats().entries);
    std::vector<float> serial(3 * vertices, -1.0f);
    {
      tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
      transfer.relight(terms, serial.data());
    }
    for (bool portable : {false, true}) {  // the CPU's loop (AVX2 where it has it), then the portable one
      internal::set_portable_kernels(portable);
      std::vector<float> out(3 * vertices, -1.0f);
      transfer.relight(terms, out.data());
      if (!portable) {
        EXPECT_EQ(out, serial);  // independent of the thread count
      }
      // Float accumulation of k terms: within gamma_{k+1} = (k+1) u / (1 - (k+1) u) (u = 2^-24,
      // one more rounding for the factor scale * L) of the sum of |terms| (Higham, Accuracy and
      // Stability of Numerical Algorithms, sec. 4.2), against the double sum of the stored values.
      const double k1 = double(terms.size() + 1) * std::ldexp(1.0, -24), gamma = k1 / (1.0 - k1);
      for (int v = 0; v < vertices; ++v) {
        const std::vector<double> stored = transfer.vertex_transfer(v);
        Eigen::Vector3d ref = Eigen::Vector3d::Zero(), wavelet = Eigen::Vector3d::Zero(), mag = Eigen::Vector3d::Zero();
        for (int p = 0; p < count; ++p) ref += double(texel[v][p]) * L[p];
        for (const LightingTerm& t : terms) wavelet += stored[t.index] * t.rgb, mag += (stored[t.index] * t.rgb).cwiseAbs();
        for (int ch = 0; ch < 3; ++ch) {
          worst = std::max(worst, std::abs(out[3 * v + ch] - ref[ch]) / ref.norm());
          const double err = std::abs(out[3 * v + ch] - wavelet[ch]);
          worst_sum = std::max(worst_sum, err / (gamma * mag[ch]));
          EXPECT_LE(err, gamma * mag[ch]) << "vertex " << v << " channel " << ch << " portable " << portable;
        }
      }
    }
    internal::set_portable_kernels(false);
  }
  std::printf("worst relative error, all terms vs the texel-domain dot product: %.3g; float sum error / its bound %.3g\n",
              worst, worst_sum);
  EXPECT_LT(worst, 1e-5);  // the float wavelet transform and the float sum of 6 N^2 terms
}

TEST(SparseTransfer, QuantisationWithinHalfAStep) {
  const int n = 8, vertices = 50, count = 6 * n * n;
  const std::vector<std::vector<float>> T = to_wavelet(random_texel_transfer(n, vertices, 7), n);
  const std::vector<LightingTerm> terms = select_lighting_terms(random_rgb(count, 8, 0.0, 2.0), n, 100);
  for (TransferQuantisation q : {TransferQuantisation::Int16, TransferQuantisation::Int8}) {
    TransferOptions o;
    o.quantisation = q;
    o.tile_vertices = 16;
    const SparseTransfer transfer = build(n, T, o, true);
    double worst_ratio = 0, err = 0, energy = 0, worst_relight = 0;
    std::vector<float> out(3 * vertices);
    transfer.relight(terms, out.data());
    for (int v = 0; v < vertices; ++v) {
      const std::vector<double> stored = transfer.vertex_transfer(v);
      Eigen::Vector3d ref = Eigen::Vector3d::Zero();
      for (int i = 0; i < count; ++i) {
        const double step = transfer.quantisation_step(i), e = std::abs(stored[i] - T[v][i]);
        if (T[v][i] != 0.0f) worst_ratio = std::max(worst_ratio, e / step);
        EXPECT_LE(e, step * (0.5 + 1e-9)) << "vertex " << v << " coefficient " << i;
        err += e * e, energy += double(T[v][i]) * T[v][i];
      }
      for (const LightingTerm& t : terms) ref += stored[t.index] * t.rgb;
      for (int ch = 0; ch < 3; ++ch)
        worst_relight = std::max(worst_relight, std::abs(out[3 * v + ch] - ref[ch]) / ref.norm());
    }
    std::printf("%s: worst |error| / step %.4f (bound 0.5), relative L2 %.3g, relight vs dequantised %.3g\n",
                q == TransferQuantisation::Int16 ? "int16" : "int8", worst_ratio, std::sqrt(err / energy),
                worst_relight);
    EXPECT_GT(worst_ratio, 0.4);  // the bound is attained, not vacuous
    EXPECT_NEAR(transfer.stats().quantisation_error, std::sqrt(err / energy), 1e-9);
    EXPECT_NEAR(transfer.stats().total_error, transfer.stats().quantisation_error, 1e-12);
    EXPECT_LT(worst_relight, 1e-6);
  }
}

TEST(SparseTransfer, TruncationKeepsTheLargestAndReportsItsError) {
  const int n = 8, vertices = 30, count = 6 * n * n, max_terms = 20;
  const std::vector<std::vector<float>> T = to_wavelet(random_texel_transfer(n, vertices, 9), n);
  TransferOptions o;
  o.relative_threshold = 0.02;
  o.max_terms = max_terms;
  o.quantisation = TransferQuantisation::Float32;
  o.tile_vertices = 7;
  const SparseTransfer transfer = build(n, T, o, true);
  double dropped = 0, all = 0;
  std::size_t kept_total = 0;
  for (int v = 0; v < vertices; ++v) {
    const std::vector<double> stored = transfer.vertex_transfer(v);
    double max_abs = 0, min_kept = INFINITY, max_dropped = 0;
    for (int i = 0; i < count; ++i) max_abs = std::max(max_abs, double(std::abs(T[v][i])));
    int kept = 0;
    for (int i = 0; i < count; ++i) {
      all += double(T[v][i]) * T[v][i];
      if (stored[i] != 0.0) {
        ++kept;
        ASSERT_EQ(stored[i], T[v][i]);
        ASSERT_GE(std::abs(stored[i]), 0.02 * max_abs);
        min_kept = std::min(min_kept, std::abs(stored[i]));
      } else {
        dropped += double(T[v][i]) * T[v][i];
        max_dropped = std::max(max_dropped, double(std::abs(T[v][i])));
      }
    }
    EXPECT_EQ(kept, max_terms) << v;  // the random transfers have more than 20 above the threshold
    EXPECT_LE(max_dropped, min_kept) << v;
    kept_total += kept;
  }
  const TransferStats& s = transfer.stats();
  EXPECT_EQ(s.entries, kept_total);
  EXPECT_NEAR(s.truncation_error, std::sqrt(dropped / all), 1e-12);
  EXPECT_EQ(s.total_error, s.truncation_error);
  // The layout's bytes: per tile and row, (vertex, value) pairs or one value for every vertex of
  // the tile, whichever is smaller; two offset arrays and two base arrays.
  const std::size_t tiles = (vertices + 6) / 7;
  std::size_t row_bytes = 0, dense_rows = 0;
  for (std::size_t t = 0; t < tiles; ++t) {
    const int first = int(7 * t), last = std::min(vertices, first + 7);
    for (int i = 0; i < count; ++i) {
      std::size_t nonzero = 0;
      for (int v = first; v < last; ++v) nonzero += transfer.vertex_transfer(v)[i] != 0.0;
      const bool dense = 3 * nonzero > std::size_t(last - first);
      dense_rows += dense;
      row_bytes += dense ? (last - first) * 4 : nonzero * (2 + 4);
    }
  }
  EXPECT_EQ(s.bytes, 4 * count + 2 * 4 * tiles * (count + 1) + 2 * 8 * (tiles + 1) + row_bytes);
  EXPECT_GT(dense_rows, 0u);  // both kinds of row occur
  std::printf("truncation: %zu entries, relative L2 error %.4f, %zu bytes\n", s.entries, s.truncation_error, s.bytes);
}

TEST(SparseTransfer, SerialisationRoundTripIsBitExact) {
  const int n = 8, vertices = 40, count = 6 * n * n;
  const std::vector<std::vector<float>> T = to_wavelet(random_texel_transfer(n, vertices, 11), n);
  const std::vector<LightingTerm> terms = select_lighting_terms(random_rgb(count, 12), n, 60);
  for (TransferQuantisation q :
       {TransferQuantisation::Float32, TransferQuantisation::Int16, TransferQuantisation::Int8}) {
    TransferOptions o;
    o.quantisation = q;
    o.relative_threshold = 0.01;
    o.tile_vertices = 9;
    const SparseTransfer a = build(n, T, o, true);
    const std::string bytes = serialise(a);
    EXPECT_EQ(bytes, serialise(build(n, T, o, false)));  // independent of the order of add()
    std::istringstream in(bytes + "tail");
    const SparseTransfer b = SparseTransfer::read(in);
    std::string rest;
    in >> rest;
    EXPECT_EQ(rest, "tail");
    EXPECT_EQ(serialise(b), bytes);
    EXPECT_EQ(b.stats().entries, a.stats().entries);
    EXPECT_EQ(b.stats().bytes, a.stats().bytes);
    EXPECT_EQ(b.stats().truncation_error, a.stats().truncation_error);
    EXPECT_EQ(b.stats().quantisation_error, a.stats().quantisation_error);
    std::vector<float> ra(3 * vertices), rb(3 * vertices);
    a.relight(terms, ra.data());
    b.relight(terms, rb.data());
    EXPECT_EQ(std::memcmp(ra.data(), rb.data(), ra.size() * sizeof(float)), 0);
    for (std::size_t cut : {std::size_t(0), std::size_t(10), bytes.size() / 2, bytes.size() - 1}) {
      std::istringstream short_in(bytes.substr(0, cut));
      EXPECT_THROW(SparseTransfer::read(short_in), std::runtime_error) << cut;
    }
    std::string bad = bytes;
    bad[0] = 12;  // N = 12
    std::istringstream bad_in(bad);
    EXPECT_THROW(SparseTransfer::read(bad_in), std::runtime_error);
  }
}

TEST(SparseTransfer, RefusesBadInput) {
  const int n = 4, count = 6 * n * n;
  std::vector<float> t(count, 1.0f);
  SparseTransferBuilder b(n, 3);
  b.add(1, t.data());
  EXPECT_THROW(b.add(1, t.data()), std::invalid_argument);
  EXPECT_THROW(b.add(3, t.data()), std::invalid_argument);
  EXPECT_THROW(b.add(-1, t.data()), std::invalid_argument);
  t[5] = NAN;
  EXPECT_THROW(b.add(0, t.data()), std::invalid_argument);
  const SparseTransfer transfer = b.build();
  EXPECT_THROW(b.build(), std::logic_error);
  std::vector<float> out(9, -1.0f);
  EXPECT_THROW(transfer.relight({LightingTerm{count, Eigen::Vector3d::Ones()}}, out.data()), std::invalid_argument);
  transfer.relight({LightingTerm{0, Eigen::Vector3d::Ones()}}, out.data());
  EXPECT_EQ(out[0], 0.0f);  // vertex 0 never added: zero-initialised
  EXPECT_NEAR(out[3], 1.0f, 1e-4);
  TransferOptions o;
  o.tile_vertices = 0;
  EXPECT_THROW(SparseTransferBuilder(n, 3, o), std::invalid_argument);
  o.tile_vertices = 1, o.relative_threshold = 2;
  EXPECT_THROW(SparseTransferBuilder(n, 3, o), std::invalid_argument);
}
