#include "subdiv/integrals/internal/series_tail.h"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <limits>

namespace subdiv::internal {

double shanks2(const double s[5]) {
  double e[5], prev[5] = {0, 0, 0, 0, 0};
  for (int j = 0; j < 5; ++j) e[j] = s[j];
  for (int col = 1; col <= 4; ++col) {
    double next[5];
    for (int j = 0; j + col < 5; ++j) {
      const double d = e[j + 1] - e[j];
      if (!(std::abs(d) > 1e-300)) return std::numeric_limits<double>::quiet_NaN();
      next[j] = prev[j + 1] + 1.0 / d;
    }
    for (int j = 0; j + col < 5; ++j) prev[j] = e[j], e[j] = next[j];
  }
  return e[0];
}

double power_tail(double s, double N) {
  // sum_{m>=N} m^-s = N^(1-s)/(s-1) + N^-s/2 + sum_k B_2k/(2k)! (s)_(2k-1) N^(-s-2k+1) + ...
  const double x = std::pow(N, -s);
  double sum = N * x / (s - 1) + 0.5 * x;
  const double bernoulli_over_factorial[4] = {1.0 / 12, -1.0 / 720, 1.0 / 30240, -1.0 / 1209600};
  double rising = s, power = x / N;  // (s)_1 N^(-s-1)
  for (int k = 0; k < 4; ++k) {
    sum += bernoulli_over_factorial[k] * rising * power;
    rising *= (s + 2 * k + 1) * (s + 2 * k + 2);
    power /= N * N;
  }
  return sum;
}

namespace {

// Tail beyond n of the fit sum_{j<5} a_j m^-(p+j) to c over m in [lo, hi].
double fitted_tail(const std::vector<double>& c, int lo, int hi, int p, int n) {
  const int rows = hi - lo + 1, cols = 5;
  Eigen::MatrixXd X(rows, cols);
  Eigen::VectorXd y(rows);
  const double c0 = std::abs(c[size_t(hi - 1)]);
  for (int m = lo; m <= hi; ++m) {
    for (int j = 0; j < cols; ++j) X(m - lo, j) = std::pow(double(m) / hi, -(p + j));  // scaled columns
    y(m - lo) = c[size_t(m - 1)] / c0;
  }
  const Eigen::VectorXd a = X.colPivHouseholderQr().solve(y);
  double tail = 0;
  for (int j = 0; j < cols; ++j) tail += a(j) * std::pow(double(hi), p + j) * power_tail(p + j, n + 1.0);
  return tail * c0;
}

}  // namespace

bool algebraic_tail(const std::vector<double>& c, double& tail, double& error) {
  const int n = static_cast<int>(c.size());
  if (n < 48) return false;
  const int half = n / 2;
  for (int m = half; m <= n; ++m) {
    const double rho = c[size_t(m - 1)] / c[size_t(m - 2)];
    if (!(rho > 0.9 && rho < 1)) return false;
  }
  const double p_measured = std::log(c[size_t(half - 1)] / c[size_t(n - 1)]) / std::log(double(n) / half);
  const int p = static_cast<int>(std::lround(p_measured));
  if (p < 2 || std::abs(p_measured - p) > 0.15) return false;
  // A power law has a local power m (c_(m-4) / c_(m+4) - 1) / ... that settles; a geometric
  // sequence's grows like m.
  auto local_power = [&](int m) {
    return std::log(c[size_t(m - 5)] / c[size_t(m + 3)]) / std::log((m + 4.0) / (m - 4.0));
  };
  if (std::abs(local_power(n - 4) - p) > 0.25 || std::abs(local_power(half) - p) > 0.5) return false;
  const int shift = n / 8;
  const double now = fitted_tail(c, half, n, p, n), before = fitted_tail(c, half - shift, n - shift, p, n);
  if (!std::isfinite(now) || !std::isfinite(before)) return false;
  tail = now;
  error = std::abs(now - before);
  return true;
}

void RingSeries::add(double c) {
  rings.push_back(c);
  partial.push_back((partial.empty() ? 0.0 : partial.back()) + c);
  total_abs += std::abs(c);
}

bool RingSeries::diverging() const {
  const size_t n = rings.size();
  if (n < 16) return false;
  for (size_t m = n - 8; m < n; ++m)
    if (std::abs(rings[m]) < 0.999 * std::abs(rings[m - 8])) return false;
  return true;
}

void RingSeries::tail(double& tail, double& error) const {
  const int n = static_cast<int>(rings.size());
  const double c = rings.back(), r = ratio;
  tail = c * r / (1 - r);
  error = std::abs(tail);
  if (n >= 3 && rings[size_t(n - 2)] != 0 && rings[size_t(n - 3)] != 0) {
    double worst = 0;
    for (double rho : {c / rings[size_t(n - 2)], rings[size_t(n - 2)] / rings[size_t(n - 3)]})
      worst = std::max(worst, rho < 1 ? std::abs(c * (rho / (1 - rho) - r / (1 - r))) : INFINITY);
    error = std::min(error, worst);
  }
  if (n >= 8) {
    double rho_max = 0;
    bool monotone = true;
    for (int j = n - 4; j < n && monotone; ++j) {
      const double rho = rings[size_t(j - 1)] != 0 ? rings[size_t(j)] / rings[size_t(j - 1)] : -1;
      monotone = rho > 0 && rho < 1;
      rho_max = std::max(rho_max, rho);
    }
    const double now = shanks2(&partial[size_t(n - 5)]), before = shanks2(&partial[size_t(n - 6)]);
    const double err = std::abs(now - before), bound = std::abs(c) * rho_max / (1 - rho_max);
    if (monotone && std::isfinite(now) && std::isfinite(err) && err < error &&
        std::abs(now - partial.back()) <= 2 * bound)
      tail = now - partial.back(), error = err;
  }
  double power = 0, power_err = 0;
  if (n >= 48 && n % 8 == 0 && algebraic_tail(rings, power, power_err) && power_err < error)
    tail = power, error = power_err;
}

}  // namespace subdiv::internal
