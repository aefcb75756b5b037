#include "subdiv/tessellate/curvature_field.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace subdiv {

CurvatureKind parse_curvature_kind(const std::string& name) {
  std::string n = name;
  std::transform(n.begin(), n.end(), n.begin(), [](unsigned char c) { return std::tolower(c); });
  if (n == "mean" || n == "h") return CurvatureKind::Mean;
  if (n == "gauss" || n == "gaussian" || n == "k") return CurvatureKind::Gauss;
  if (n == "k1") return CurvatureKind::K1;
  if (n == "k2") return CurvatureKind::K2;
  if (n == "maxabs") return CurvatureKind::MaxAbs;
  if (n == "willmore") return CurvatureKind::Willmore;
  throw std::invalid_argument("unknown field '" + name + "' (mean, gauss, k1, k2, maxabs, willmore)");
}

std::string curvature_kind_name(CurvatureKind k) {
  switch (k) {
    case CurvatureKind::Mean: return "mean";
    case CurvatureKind::Gauss: return "gauss";
    case CurvatureKind::K1: return "k1";
    case CurvatureKind::K2: return "k2";
    case CurvatureKind::MaxAbs: return "maxabs";
    case CurvatureKind::Willmore: return "willmore";
  }
  return "?";
}

std::string curvature_kind_label(CurvatureKind k) {
  switch (k) {
    case CurvatureKind::Mean: return "mean curvature H";
    case CurvatureKind::Gauss: return "Gaussian curvature K";
    case CurvatureKind::K1: return "principal curvature k1";
    case CurvatureKind::K2: return "principal curvature k2";
    case CurvatureKind::MaxAbs: return "max |k|";
    case CurvatureKind::Willmore: return "Willmore density (k1-k2)^2/4";
  }
  return "?";
}

bool curvature_kind_signed(CurvatureKind k) { return k != CurvatureKind::MaxAbs && k != CurvatureKind::Willmore; }

std::vector<double> curvature_values(const Tessellation& t, CurvatureKind k) {
  if (t.H.size() != t.n_vertices()) throw std::invalid_argument("tessellation has no curvature fields");
  std::vector<double> out(t.n_vertices());
  for (size_t i = 0; i < out.size(); ++i) {
    const double a = t.k1[i], b = t.k2[i];
    switch (k) {
      case CurvatureKind::Mean: out[i] = t.H[i]; break;
      case CurvatureKind::Gauss: out[i] = t.K[i]; break;
      case CurvatureKind::K1: out[i] = a; break;
      case CurvatureKind::K2: out[i] = b; break;
      case CurvatureKind::MaxAbs: out[i] = std::max(std::abs(a), std::abs(b)); break;
      case CurvatureKind::Willmore: out[i] = 0.25 * (a - b) * (a - b); break;  // NaN propagates
    }
  }
  return out;
}

namespace {
std::vector<double> finite_sorted(const std::vector<double>& values) {
  std::vector<double> v;
  v.reserve(values.size());
  for (double x : values)
    if (std::isfinite(x)) v.push_back(x);
  std::sort(v.begin(), v.end());
  return v;
}
double nearest_rank(const std::vector<double>& sorted, double p) {
  if (sorted.empty()) return std::numeric_limits<double>::quiet_NaN();
  const double x = std::clamp(p, 0.0, 100.0) / 100.0 * double(sorted.size() - 1);
  return sorted[static_cast<size_t>(std::llround(x))];
}
}  // namespace

double field_percentile(const std::vector<double>& values, double p) { return nearest_rank(finite_sorted(values), p); }

FieldStats field_stats(const std::vector<double>& values, const std::vector<double>& percentiles) {
  FieldStats s;
  double sum = 0;
  for (size_t i = 0; i < values.size(); ++i) {
    const double x = values[i];
    if (std::isnan(x)) { ++s.undefined; continue; }
    if (std::isinf(x)) { ++s.overflowed; continue; }
    if (s.count == 0 || x < s.min) s.min = x, s.argmin = int(i);
    if (s.count == 0 || x > s.max) s.max = x, s.argmax = int(i);
    sum += x;
    ++s.count;
  }
  s.mean = s.count ? sum / s.count : std::numeric_limits<double>::quiet_NaN();
  const std::vector<double> sorted = finite_sorted(values);
  for (double p : percentiles) s.percentiles.emplace_back(p, nearest_rank(sorted, p));
  return s;
}

ColorScale make_color_scale(const std::vector<double>& values, bool is_signed, bool log, double percentile,
                            const double* lo, const double* hi) {
  ColorScale s;
  s.log = log;
  if (lo && hi) {
    s.lo = *lo;
    s.hi = *hi;
  } else {
    const std::vector<double> v = finite_sorted(values);
    if (v.empty()) {
      s.lo = is_signed ? -1 : 0;
      s.hi = 1;
    } else if (is_signed) {
      const double m = std::max(std::abs(nearest_rank(v, percentile)), std::abs(nearest_rank(v, 100 - percentile)));
      s.lo = -(m > 0 ? m : 1);
      s.hi = m > 0 ? m : 1;
    } else {
      s.lo = nearest_rank(v, percentile);
      s.hi = nearest_rank(v, 100 - percentile);
      if (log && !(s.lo > 0)) {  // smallest positive value at or above the percentile
        auto it = std::upper_bound(v.begin(), v.end(), 0.0);
        s.lo = it != v.end() ? std::max(*it, s.hi * 1e-12) : 1e-12;
      }
      if (!(s.hi > s.lo)) s.hi = s.lo + (s.lo != 0 ? std::abs(s.lo) : 1.0);
    }
  }
  if (!(std::isfinite(s.lo) && std::isfinite(s.hi) && s.hi > s.lo))
    throw std::invalid_argument("empty colour range");
  if (log && !is_signed && !(s.lo > 0)) throw std::invalid_argument("log scale needs a range above 0");
  if (log && is_signed) s.lin = 1e-3 * std::max(std::abs(s.lo), std::abs(s.hi));
  return s;
}

namespace {
double symlog(double x, double c) { return std::copysign(std::log10(1 + std::abs(x) / c), x); }
double symexp(double y, double c) { return std::copysign(c * (std::pow(10.0, std::abs(y)) - 1), y); }
}  // namespace

double scale_to_unit(const ColorScale& s, double x) {
  if (std::isnan(x)) return x;
  double t;
  if (!s.log) {
    t = (x - s.lo) / (s.hi - s.lo);
  } else if (s.lin > 0) {
    const double a = symlog(s.lo, s.lin), b = symlog(s.hi, s.lin);
    t = std::isinf(x) ? (x > 0 ? 1 : 0) : (symlog(x, s.lin) - a) / (b - a);
  } else {
    t = x <= 0 ? 0 : (std::log10(x) - std::log10(s.lo)) / (std::log10(s.hi) - std::log10(s.lo));
  }
  return std::clamp(std::isnan(t) ? (x > 0 ? 1.0 : 0.0) : t, 0.0, 1.0);
}

double unit_to_scale(const ColorScale& s, double t) {
  t = std::clamp(t, 0.0, 1.0);
  if (t == 0) return s.lo;
  if (t == 1) return s.hi;
  if (!s.log) return s.lo + t * (s.hi - s.lo);
  if (s.lin > 0) {
    const double a = symlog(s.lo, s.lin), b = symlog(s.hi, s.lin);
    return symexp(a + t * (b - a), s.lin);
  }
  return std::pow(10.0, std::log10(s.lo) + t * (std::log10(s.hi) - std::log10(s.lo)));
}

}  // namespace subdiv
