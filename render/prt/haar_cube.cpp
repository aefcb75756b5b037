#include "render/prt/haar_cube.h"

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#include <istream>
#include <limits>
#include <numeric>
#include <ostream>
#include <stdexcept>
#include <string>
#include <type_traits>

namespace subdiv::render {

namespace {

constexpr double kInvSqrt2 = 0.70710678118654752440;
static_assert(sizeof(Eigen::Vector3d) == 3 * sizeof(double), "Vector3d arrays are read as stride-3 doubles");
static_assert(std::numeric_limits<float>::is_iec559, "serialisation writes IEEE floats");

constexpr int kBlock = 16;  // lines transformed together by one step

// One orthonormal Haar step (Stollnitz et al., "DecompositionStep" normalised) on w parallel
// lines of h values: element k of line l is x[k * along + l * across]. Forward: pair sums to
// k < h/2 in place (element k is read by pair k/2 <= k before it is written), differences via
// tmp to k >= h/2. Inverse: differences to tmp, then pairs from the last one (elements 2k,
// 2k + 1 >= k have been read by then).
template <class T>
void haar_step(T* x, int h, std::ptrdiff_t along, std::ptrdiff_t across, int w, double* tmp, bool forward) {
  const int half = h / 2;
  if (forward) {
    for (int k = 0; k < half; ++k)
      for (int l = 0; l < w; ++l) {
        const double u = x[2 * k * along + l * across], v = x[(2 * k + 1) * along + l * across];
        x[k * along + l * across] = static_cast<T>((u + v) * kInvSqrt2);
        tmp[k * w + l] = (u - v) * kInvSqrt2;
      }
    for (int k = 0; k < half; ++k)
      for (int l = 0; l < w; ++l) x[(half + k) * along + l * across] = static_cast<T>(tmp[k * w + l]);
    return;
  }
  for (int k = 0; k < half; ++k)
    for (int l = 0; l < w; ++l) tmp[k * w + l] = x[(half + k) * along + l * across];
  for (int k = half - 1; k >= 0; --k)
    for (int l = 0; l < w; ++l) {
      const double u = x[k * along + l * across], d = tmp[k * w + l];
      x[2 * k * along + l * across] = static_cast<T>((u + d) * kInvSqrt2);
      x[(2 * k + 1) * along + l * across] = static_cast<T>((u - d) * kInvSqrt2);
    }
}

// Non-standard decomposition (Stollnitz et al. 1995, "NonstandardDecomposition"): per level, one
// step on each row, then on each column, of the h x h top-left block; the inverse backwards.
template <class T>
void transform_face(T* x, int n, int stride, bool forward) {
  double tmp[kHaarMaxSize / 2 * kBlock];
  const std::ptrdiff_t s = stride, row = static_cast<std::ptrdiff_t>(n) * stride;
  auto rows = [&](int h) {
    for (int r = 0; r < h; r += kBlock) haar_step(x + r * row, h, s, row, std::min(kBlock, h - r), tmp, forward);
  };
  auto columns = [&](int h) {
    for (int c = 0; c < h; c += kBlock) haar_step(x + c * s, h, row, s, std::min(kBlock, h - c), tmp, forward);
  };
  if (forward) {
    for (int h = n; h >= 2; h /= 2) rows(h), columns(h);
  } else {
    for (int h = 2; h <= n; h *= 2) columns(h), rows(h);
  }
}

template <class T>
void transform(T* x, int n, int stride, int faces, bool forward) {
  check_haar_size(n);
  if (stride < 1) throw std::invalid_argument("haar_cube: stride " + std::to_string(stride) + " < 1");
  const std::ptrdiff_t face = static_cast<std::ptrdiff_t>(n) * n * stride;
  for (int f = 0; f < faces; ++f) transform_face(x + f * face, n, stride, forward);
}

// Support and solid angle of the coefficients of one face (identical on all faces).
HaarSupport face_support(int n, int r, int c) {
  HaarSupport s;
  s.side = n;
  if (r == 0 && c == 0) {
    s.scaling = true;
    return s;
  }
  int h = 1;
  while (2 * h <= std::max(r, c)) h *= 2, ++s.level;
  s.side = n / h;
  s.row = (r % h) * s.side;
  s.col = (c % h) * s.side;
  return s;
}

std::vector<double> face_area_weights(int n) {
  std::vector<double> w(static_cast<std::size_t>(n) * n);
  for (int r = 0; r < n; ++r)
    for (int c = 0; c < n; ++c) {
      const HaarSupport s = face_support(n, r, c);
      w[static_cast<std::size_t>(r) * n + c] = cube_texel_solid_angle(n / s.side, s.col / s.side, s.row / s.side);
    }
  return w;
}

void check_coefficient_count(std::size_t count, int n, const char* who) {
  if (count != static_cast<std::size_t>(haar_cube_coefficients(n)))
    throw std::invalid_argument(std::string(who) + ": " + std::to_string(count) + " coefficients given, 6 N^2 = " +
                                std::to_string(haar_cube_coefficients(n)) + " expected for N = " + std::to_string(n));
}

}  // namespace

void check_haar_size(int size) {
  if (size < kHaarMinSize || size > kHaarMaxSize || (size & (size - 1)) != 0)
    throw std::invalid_argument("haar_cube: face size N = " + std::to_string(size) +
                                " is not a power of two in [2, 256]");
}

int haar_cube_coefficients(int size) {
  check_haar_size(size);
  return 6 * size * size;
}

void haar_forward_face(double* data, int size, int stride) { transform(data, size, stride, 1, true); }
void haar_forward_face(float* data, int size, int stride) { transform(data, size, stride, 1, true); }
void haar_inverse_face(double* data, int size, int stride) { transform(data, size, stride, 1, false); }
void haar_inverse_face(float* data, int size, int stride) { transform(data, size, stride, 1, false); }
void haar_forward_cube(double* data, int size, int stride) { transform(data, size, stride, 6, true); }
void haar_forward_cube(float* data, int size, int stride) { transform(data, size, stride, 6, true); }
void haar_inverse_cube(double* data, int size, int stride) { transform(data, size, stride, 6, false); }
void haar_inverse_cube(float* data, int size, int stride) { transform(data, size, stride, 6, false); }

HaarSupport haar_support(int size, int index) {
  const int count = haar_cube_coefficients(size);
  if (index < 0 || index >= count)
    throw std::invalid_argument("haar_support: index " + std::to_string(index) + " outside [0, " +
                                std::to_string(count) + ")");
  const int per_face = size * size, in_face = index % per_face;
  HaarSupport s = face_support(size, in_face / size, in_face % size);
  s.face = index / per_face;
  return s;
}

std::vector<double> haar_area_weights(int size) {
  const std::vector<double> face = face_area_weights(size);
  std::vector<double> w;
  w.reserve(6 * face.size());
  for (int f = 0; f < 6; ++f) w.insert(w.end(), face.begin(), face.end());
  return w;
}

std::vector<Eigen::Vector3d> cube_texel_radiance(const CubeMap& cube) {
  const int n = cube.size;
  const std::size_t per_face = static_cast<std::size_t>(haar_cube_coefficients(n)) / 6;
  std::vector<Eigen::Vector3d> L(6 * per_face);
  for (int f = 0; f < 6; ++f) {
    if (cube.faces[f].size() != 3 * per_face)
      throw std::invalid_argument("cube_texel_radiance: face " + std::to_string(f) + " holds " +
                                  std::to_string(cube.faces[f].size()) +
                                  " floats, 3 N^2 = " + std::to_string(3 * per_face) + " expected");
    for (std::size_t p = 0; p < per_face; ++p)
      L[f * per_face + p] = Eigen::Vector3f(&cube.faces[f][3 * p]).cast<double>();
  }
  return L;
}

std::vector<Eigen::Vector3d> cube_to_haar(const CubeMap& cube) {
  std::vector<Eigen::Vector3d> c = cube_texel_radiance(cube);
  for (int channel = 0; channel < 3; ++channel) haar_forward_cube(c.data()->data() + channel, cube.size, 3);
  return c;
}

CubeMap haar_to_cube(const std::vector<Eigen::Vector3d>& coefficients, int size) {
  check_coefficient_count(coefficients.size(), size, "haar_to_cube");
  std::vector<Eigen::Vector3d> c = coefficients;
  for (int channel = 0; channel < 3; ++channel) haar_inverse_cube(c.data()->data() + channel, size, 3);
  CubeMap cube = make_cube_map(size);
  const std::size_t per_face = static_cast<std::size_t>(size) * size;
  for (int f = 0; f < 6; ++f)
    for (std::size_t p = 0; p < per_face; ++p)
      for (int k = 0; k < 3; ++k) cube.faces[f][3 * p + k] = static_cast<float>(c[f * per_face + p][k]);
  return cube;
}

double haar_term_magnitude(const Eigen::Vector3d& rgb) {
  return 0.2126 * std::abs(rgb.x()) + 0.7152 * std::abs(rgb.y()) + 0.0722 * std::abs(rgb.z());
}

std::vector<LightingTerm> select_lighting_terms(const std::vector<Eigen::Vector3d>& coefficients, int size, int k,
                                                HaarSelection mode) {
  check_coefficient_count(coefficients.size(), size, "select_lighting_terms");
  if (k < 0) throw std::invalid_argument("select_lighting_terms: k = " + std::to_string(k) + " < 0");
  const int count = static_cast<int>(coefficients.size()), per_face = size * size;
  k = std::min(k, count);
  const std::vector<double> area =
      mode == HaarSelection::AreaWeighted ? face_area_weights(size) : std::vector<double>();
  std::vector<double> w(count);
  for (int i = 0; i < count; ++i) {
    w[i] = haar_term_magnitude(coefficients[i]);
    if (!std::isfinite(w[i]))
      throw std::invalid_argument("select_lighting_terms: coefficient " + std::to_string(i) + " is not finite");
    if (!area.empty()) w[i] *= area[i % per_face];
  }
  std::vector<int> order(count);
  std::iota(order.begin(), order.end(), 0);
  auto before = [&](int a, int b) { return w[a] > w[b] || (w[a] == w[b] && a < b); };
  if (k < count) std::nth_element(order.begin(), order.begin() + k, order.end(), before);
  order.resize(k);
  std::sort(order.begin(), order.end());
  std::vector<LightingTerm> terms(k);
  for (int t = 0; t < k; ++t) terms[t] = {order[t], coefficients[order[t]]};
  return terms;
}

std::vector<Eigen::Vector3d> expand_lighting_terms(const std::vector<LightingTerm>& terms, int size) {
  std::vector<Eigen::Vector3d> c(haar_cube_coefficients(size), Eigen::Vector3d::Zero());
  for (const LightingTerm& t : terms) {
    if (t.index < 0 || t.index >= static_cast<int>(c.size()))
      throw std::invalid_argument("expand_lighting_terms: index " + std::to_string(t.index) + " out of range");
    c[t.index] += t.rgb;
  }
  return c;
}

}  // namespace subdiv::render
