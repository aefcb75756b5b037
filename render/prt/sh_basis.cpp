#include "render/prt/sh_basis.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <Eigen/LU>  // determinant

#include <cmath>
#include <cstdlib>
#include <stdexcept>
#include <string>

namespace subdiv::render {

namespace {

constexpr double kPi = 3.14159265358979323846;

void check_order(const char* who, int order) {
  if (order < 1 || order > kMaxShOrder)
    throw std::invalid_argument(std::string(who) + ": SH order " + std::to_string(order) + " is not in 1 .. " +
                                std::to_string(kMaxShOrder));
}

// Coefficients of the normalised associated Legendre recurrence. With
//   Q_l^m(z) = K_lm Ptilde_l^m(z) (times sqrt(2) for m > 0; conventions in the header),
//   Q_0^0 = 1 / sqrt(4 pi),  Q_m^m = diag[m] Q_{m-1}^{m-1},  Q_{m+1}^m = first[m] z Q_m^m,
//   Q_l^m = a[l][m] z Q_{l-1}^m - b[l][m] Q_{l-2}^m                          (l >= m + 2),
// diag[m] = sqrt((2m+1) / (2m)) (times sqrt(2) at m = 1), first[m] = sqrt(2m+3),
// a = sqrt((4l^2 - 1) / (l^2 - m^2)), b = sqrt(((l-1)^2 - m^2)(2l+1) / ((2l-3)(l^2 - m^2))).
// These follow from (l-m) P_l^m = (2l-1) z P_{l-1}^m - (l+m-1) P_{l-2}^m and the ratios of K_lm;
// the recurrence upwards in l at fixed m is the numerically stable direction.
template <class T>
struct LegendreTable {
  T q00;
  T diag[kMaxShOrder];
  T first[kMaxShOrder];
  T a[kMaxShOrder][kMaxShOrder];
  T b[kMaxShOrder][kMaxShOrder];

  LegendreTable() : q00(static_cast<T>(1.0 / std::sqrt(4.0 * kPi))), diag{}, first{}, a{}, b{} {
    for (int m = 0; m < kMaxShOrder; ++m) {
      const double dm = m;
      diag[m] = static_cast<T>(m == 0 ? 1.0 : std::sqrt((2 * dm + 1) / (2 * dm)) * (m == 1 ? std::sqrt(2.0) : 1.0));
      first[m] = static_cast<T>(std::sqrt(2 * dm + 3));
      for (int l = m + 2; l < kMaxShOrder; ++l) {
        const double dl = l, d = dl * dl - dm * dm;
        a[l][m] = static_cast<T>(std::sqrt((4 * dl * dl - 1) / d));
        b[l][m] = static_cast<T>(std::sqrt(((dl - 1) * (dl - 1) - dm * dm) * (2 * dl + 1) / ((2 * dl - 3) * d)));
      }
    }
  }
};

template <class T>
const LegendreTable<T>& legendre_table() {
  static const LegendreTable<T> table;
  return table;
}

// The basis of order n at (x, y, z), without checks. Column m = 0 first (only cosines), then
// for each m > 0 the next Re/Im (x + i y)^m and the column l = m .. n-1.
template <class T>
void evaluate_basis(int n, T x, T y, T z, T* out, const LegendreTable<T>& t) {
  T q2 = t.q00, q1 = t.first[0] * z * t.q00;
  out[0] = q2;
  if (n == 1) return;
  out[2] = q1;
  for (int l = 2; l < n; ++l) {
    const T q = t.a[l][0] * z * q1 - t.b[l][0] * q2;
    out[l * l + l] = q;
    q2 = q1, q1 = q;
  }
  T qmm = t.q00, c = 1, s = 0;
  for (int m = 1; m < n; ++m) {
    const T cn = x * c - y * s;
    s = x * s + y * c, c = cn;
    qmm *= t.diag[m];
    q2 = qmm;
    out[m * m + 2 * m] = q2 * c, out[m * m] = q2 * s;
    if (m + 1 == n) return;
    q1 = t.first[m] * z * qmm;
    const int k1 = (m + 1) * (m + 1) + m + 1;
    out[k1 + m] = q1 * c, out[k1 - m] = q1 * s;
    for (int l = m + 2; l < n; ++l) {
      const T q = t.a[l][m] * z * q1 - t.b[l][m] * q2;
      const int k = l * l + l;
      out[k + m] = q * c, out[k - m] = q * s;
      q2 = q1, q1 = q;
    }
  }
}

// Row j of project_sh: sum over the row's texels of L(w) Y_k(w), times the row's solid angle,
// into acc (terms x 3, zeroed by the caller). sin/cos of the azimuths come tabulated; the
// directions are those of equirect_texel_direction, computed the same way.
void project_row(const EnvMap& map, int order, int j, const std::vector<double>& sin_phi,
                 const std::vector<double>& cos_phi, double* y, double* acc) {
  const int terms = order * order;
  const LegendreTable<double>& table = legendre_table<double>();
  const double theta = kPi * ((j + 0.5) / map.height);
  const double st = std::sin(theta), ct = std::cos(theta);
  for (int i = 0; i < map.width; ++i) {
    evaluate_basis(order, st * sin_phi[i], ct, -st * cos_phi[i], y, table);
    const float* p = &map.rgb[3 * (static_cast<size_t>(j) * map.width + i)];
    const double r = p[0], g = p[1], b = p[2];
    for (int k = 0; k < terms; ++k) {
      acc[3 * k] += y[k] * r;
      acc[3 * k + 1] += y[k] * g;
      acc[3 * k + 2] += y[k] * b;
    }
  }
  const double omega = equirect_texel_solid_angle(map.width, map.height, j);
  for (int k = 0; k < 3 * terms; ++k) acc[k] *= omega;
}

// Ivanic & Ruedenberg 1996 (with the 1998 erratum), Table 2: the function P and the terms U,
// V, W of band l from band 1 (r1) and band l-1 (prev). Indices are m values; matrices are
// stored with offset l.
double ir_p(int i, int l, int a, int b, const Eigen::MatrixXd& r1, const Eigen::MatrixXd& prev) {
  const int o = l - 1;
  if (b == l) return r1(i + 1, 2) * prev(a + o, 2 * o) - r1(i + 1, 0) * prev(a + o, 0);
  if (b == -l) return r1(i + 1, 2) * prev(a + o, 0) + r1(i + 1, 0) * prev(a + o, 2 * o);
  return r1(i + 1, 1) * prev(a + o, b + o);
}

double ir_v(int l, int m, int n, const Eigen::MatrixXd& r1, const Eigen::MatrixXd& prev) {
  if (m == 0) return ir_p(1, l, 1, n, r1, prev) + ir_p(-1, l, -1, n, r1, prev);
  if (m > 0) {
    const bool d = m == 1;
    return ir_p(1, l, m - 1, n, r1, prev) * (d ? std::sqrt(2.0) : 1.0) - (d ? 0.0 : ir_p(-1, l, -m + 1, n, r1, prev));
  }
  // The erratum's form: the sqrt(1 + delta) factor goes with the second term.
  const bool d = m == -1;
  return (d ? 0.0 : ir_p(1, l, m + 1, n, r1, prev)) + ir_p(-1, l, -m - 1, n, r1, prev) * (d ? std::sqrt(2.0) : 1.0);
}

double ir_w(int l, int m, int n, const Eigen::MatrixXd& r1, const Eigen::MatrixXd& prev) {
  if (m > 0) return ir_p(1, l, m + 1, n, r1, prev) + ir_p(-1, l, -m - 1, n, r1, prev);
  return ir_p(1, l, m - 1, n, r1, prev) - ir_p(-1, l, -m + 1, n, r1, prev);
}

// Band l (>= 2) of the rotation from band 1 and band l-1 (Ivanic & Ruedenberg eq. 8.1 with the
// coefficients u, v, w of their Table 1). Terms whose coefficient vanishes are not evaluated:
// they would index outside band l-1.
Eigen::MatrixXd ir_band(int l, const Eigen::MatrixXd& r1, const Eigen::MatrixXd& prev) {
  Eigen::MatrixXd out(2 * l + 1, 2 * l + 1);
  for (int m = -l; m <= l; ++m) {
    const int am = std::abs(m);
    for (int n = -l; n <= l; ++n) {
      const double denom = std::abs(n) < l ? double(l + n) * (l - n) : double(2 * l) * (2 * l - 1);
      const double u = std::sqrt((l + m) * (l - m) / denom);
      const double v = 0.5 * std::sqrt((m == 0 ? 2.0 : 1.0) * (l + am - 1) * (l + am) / denom) * (m == 0 ? -1.0 : 1.0);
      const double w = m == 0 ? 0.0 : -0.5 * std::sqrt((l - am - 1) * (l - am) / denom);
      double value = 0.0;
      if (u != 0.0) value += u * ir_p(0, l, m, n, r1, prev);
      if (v != 0.0) value += v * ir_v(l, m, n, r1, prev);
      if (w != 0.0) value += w * ir_w(l, m, n, r1, prev);
      out(m + l, n + l) = value;
    }
  }
  return out;
}

}  // namespace

int sh_terms(int order) {
  check_order("sh_terms", order);
  return order * order;
}

void sh_basis(int order, const Eigen::Vector3d& w, double* out) {
  check_order("sh_basis", order);
  evaluate_basis(order, w.x(), w.y(), w.z(), out, legendre_table<double>());
}

void sh_basis(int order, const Eigen::Vector3f& w, float* out) {
  check_order("sh_basis", order);
  evaluate_basis(order, w.x(), w.y(), w.z(), out, legendre_table<float>());
}

std::vector<Eigen::Vector3d> project_sh(const EnvMap& map, int order) {
  check_order("project_sh", order);
  if (map.width < 1 || map.height < 1 || map.rgb.size() != static_cast<size_t>(map.width) * map.height * 3)
    throw std::invalid_argument("project_sh: the environment map is empty or its pixel data do not match its size");
  const int terms = order * order;
  std::vector<double> sin_phi(map.width), cos_phi(map.width);
  for (int i = 0; i < map.width; ++i) {
    const double phi = 2.0 * kPi * ((i + 0.5) / map.width - 0.5);  // as equirect_direction
    sin_phi[i] = std::sin(phi), cos_phi[i] = std::cos(phi);
  }
  // One partial sum per row, added below in row order: deterministic whatever the threads.
  std::vector<double> rows(static_cast<size_t>(map.height) * terms * 3, 0.0);
  tbb::parallel_for(tbb::blocked_range<int>(0, map.height), [&](const tbb::blocked_range<int>& range) {
    std::vector<double> y(terms);
    for (int j = range.begin(); j != range.end(); ++j)
      project_row(map, order, j, sin_phi, cos_phi, y.data(), &rows[static_cast<size_t>(j) * terms * 3]);
  });
  std::vector<Eigen::Vector3d> sums(terms, Eigen::Vector3d::Zero());
  for (int j = 0; j < map.height; ++j) {
    const double* row = &rows[static_cast<size_t>(j) * terms * 3];
    for (int k = 0; k < terms; ++k) sums[k] += Eigen::Vector3d(row[3 * k], row[3 * k + 1], row[3 * k + 2]);
  }
  return sums;
}

double sh_cosine_lobe(int l) {
  if (l < 0) throw std::invalid_argument("sh_cosine_lobe: band " + std::to_string(l) + " is negative");
  if (l == 0) return kPi;
  if (l == 1) return 2.0 * kPi / 3.0;
  if (l % 2) return 0.0;
  // l! / (2^l ((l/2)!)^2) = prod_{k=1..l/2} (2k-1) / (2k): no overflow for any l.
  double central = 1.0;
  for (int k = 1; k <= l / 2; ++k) central *= (2.0 * k - 1.0) / (2.0 * k);
  const double sign = (l / 2) % 2 ? 1.0 : -1.0;  // (-1)^(l/2 - 1)
  return 2.0 * kPi * sign / ((l + 2.0) * (l - 1.0)) * central;
}

ShRotation::ShRotation(const Eigen::Matrix3d& rotation, int order) : order_(order) {
  check_order("ShRotation", order);
  const double orthogonality = (rotation.transpose() * rotation - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  const double det = rotation.determinant();
  if (!(orthogonality <= 1e-6) || !(std::abs(det - 1.0) <= 1e-6))
    throw std::invalid_argument("ShRotation: the matrix is not a rotation (R^T R != I or det R != 1)");
  bands_.reserve(order);
  bands_.push_back(Eigen::MatrixXd::Ones(1, 1));
  if (order == 1) return;
  // Band 1 basis functions are proportional to (y, z, x): D1 = P R P^T.
  const int axis[3] = {1, 2, 0};
  Eigen::MatrixXd r1(3, 3);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) r1(i, j) = rotation(axis[i], axis[j]);
  bands_.push_back(r1);
  for (int l = 2; l < order; ++l) bands_.push_back(ir_band(l, r1, bands_[l - 1]));
}

const Eigen::MatrixXd& ShRotation::band(int l) const {
  if (l < 0 || l >= order_)
    throw std::out_of_range("ShRotation::band: band " + std::to_string(l) + " is not in 0 .. " +
                            std::to_string(order_ - 1));
  return bands_[l];
}

Eigen::MatrixXd ShRotation::matrix() const {
  const int terms = order_ * order_;
  Eigen::MatrixXd d = Eigen::MatrixXd::Zero(terms, terms);
  for (int l = 0; l < order_; ++l) d.block(l * l, l * l, 2 * l + 1, 2 * l + 1) = bands_[l];
  return d;
}

template <class T>
void ShRotation::apply_impl(const T* in, T* out, int channels) const {
  if (channels < 1)
    throw std::invalid_argument("ShRotation::apply: " + std::to_string(channels) + " channels (at least 1)");
  // A copy of each band's input, so that in == out works.
  std::vector<double> band_in(static_cast<size_t>(2 * order_ - 1) * channels);
  for (int l = 0; l < order_; ++l) {
    const int size = 2 * l + 1;
    const size_t offset = static_cast<size_t>(l) * l * channels;
    for (int k = 0; k < size * channels; ++k) band_in[k] = in[offset + k];
    const Eigen::MatrixXd& d = bands_[l];
    for (int i = 0; i < size; ++i)
      for (int c = 0; c < channels; ++c) {
        double sum = 0.0;
        for (int j = 0; j < size; ++j) sum += d(i, j) * band_in[static_cast<size_t>(j) * channels + c];
        out[offset + static_cast<size_t>(i) * channels + c] = static_cast<T>(sum);
      }
  }
}

void ShRotation::apply(const float* in, float* out, int channels) const { apply_impl(in, out, channels); }

void ShRotation::apply(const double* in, double* out, int channels) const { apply_impl(in, out, channels); }

std::vector<Eigen::Vector3d> ShRotation::apply(const std::vector<Eigen::Vector3d>& coefficients) const {
  if (coefficients.size() != static_cast<size_t>(order_) * order_)
    throw std::invalid_argument("ShRotation::apply: " + std::to_string(coefficients.size()) +
                                " coefficients for SH order " + std::to_string(order_) + " (needs " +
                                std::to_string(order_ * order_) + ")");
  std::vector<double> flat(3 * coefficients.size());
  for (size_t k = 0; k < coefficients.size(); ++k)
    for (int c = 0; c < 3; ++c) flat[3 * k + c] = coefficients[k][c];
  apply_impl(flat.data(), flat.data(), 3);
  std::vector<Eigen::Vector3d> out(coefficients.size());
  for (size_t k = 0; k < out.size(); ++k) out[k] = Eigen::Vector3d(flat[3 * k], flat[3 * k + 1], flat[3 * k + 2]);
  return out;
}

}  // namespace subdiv::render
