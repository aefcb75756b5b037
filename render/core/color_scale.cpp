#include "render/core/color_scale.h"

#include "subdiv/tessellate/curvature_field.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

namespace subdiv::render {

ColorScale explicit_color_scale(const std::string& range_text, bool symmetric, bool log) {
  ScaleOptions o;
  o.range = parse_color_range(range_text);
  o.symmetric = symmetric;
  o.log = log;
  return make_color_scale({}, o);
}

std::pair<double, double> parse_color_range(const std::string& text) {
  const size_t sep = text.find_first_of(",:");
  double v[2] = {0, 0};
  bool ok = sep != std::string::npos && text.find_first_of(",:", sep + 1) == std::string::npos;
  const std::string parts[2] = {ok ? text.substr(0, sep) : "", ok ? text.substr(sep + 1) : ""};
  for (int i = 0; i < 2 && ok; ++i) {
    try {
      size_t used = 0;
      v[i] = std::stod(parts[i], &used);
      ok = used == parts[i].size() && std::isfinite(v[i]);
    } catch (const std::exception&) {
      ok = false;
    }
  }
  if (!ok) throw std::invalid_argument("expected MIN,MAX (two finite numbers), got '" + text + "'");
  if (!(v[0] < v[1])) throw std::invalid_argument("expected MIN < MAX, got '" + text + "'");
  return {v[0], v[1]};
}

void check_color_percentile(double p) {
  if (!(p >= 0 && p < 50)) {
    char text[64];
    std::snprintf(text, sizeof text, "%g", p);
    throw std::invalid_argument(std::string("expected a percentile P with 0 <= P < 50, got ") + text);
  }
}

namespace {

// The percentiles of the finite values, each counted with its weight (all 1 when `weights` is
// empty: then field_percentile's, as before): the p-th is the smallest value whose cumulative
// weight reaches p% of the total. The weighted values are sorted once for every query.
class Percentiles {
 public:
  Percentiles(const std::vector<double>& values, const std::vector<double>& weights)
      : values_(values), weighted_(!weights.empty()) {
    if (!weighted_) return;
    sorted_.reserve(values.size());
    for (size_t i = 0; i < values.size() && i < weights.size(); ++i)
      if (std::isfinite(values[i]) && std::isfinite(weights[i]) && weights[i] > 0)
        sorted_.push_back({values[i], weights[i]}), total_ += weights[i];
    std::sort(sorted_.begin(), sorted_.end());
  }
  double at(double p) const {
    if (!weighted_) return field_percentile(values_, p);
    if (sorted_.empty()) return std::numeric_limits<double>::quiet_NaN();
    const double target = std::clamp(p, 0.0, 100.0) / 100.0 * total_;
    double sum = 0;
    for (const auto& [v, w] : sorted_)
      if ((sum += w) >= target) return v;
    return sorted_.back().first;
  }

 private:
  const std::vector<double>& values_;
  bool weighted_;
  std::vector<std::pair<double, double>> sorted_;  // (value, weight) by value
  double total_ = 0;
};

}  // namespace

ColorScale make_color_scale(const std::vector<double>& values, const ScaleOptions& o,
                            const std::vector<double>& weights) {
  ColorScale s;
  s.log = o.log;
  if (o.range) {
    s.lo = o.range->first;
    s.hi = o.range->second;
  } else if (o.symmetric) {
    std::vector<double> mag(values.size());
    std::transform(values.begin(), values.end(), mag.begin(), [](double x) { return std::abs(x); });
    const double m = Percentiles(mag, weights).at(100 - o.percentile);  // NaN when nothing is finite
    s.hi = m > 0 ? m : 1;
    s.lo = -s.hi;
  } else {
    const Percentiles pct(values, weights);
    s.lo = pct.at(o.percentile);
    s.hi = pct.at(100 - o.percentile);
    if (std::isnan(s.lo)) s.lo = 0, s.hi = 1;
    if (o.log && !(s.lo > 0)) {  // smallest positive value at or above the percentile
      double low = 0;
      for (double x : values)
        if (std::isfinite(x) && x > 0 && (low == 0 || x < low)) low = x;
      s.lo = low > 0 ? std::max(low, s.hi * 1e-12) : 1e-12;
    }
    if (!(s.hi > s.lo)) s.hi = s.lo + (s.lo != 0 ? std::abs(s.lo) : 1.0);
  }
  if (!(std::isfinite(s.lo) && std::isfinite(s.hi) && s.hi > s.lo)) throw std::invalid_argument("empty colour range");
  if (o.log && !o.symmetric && !(s.lo > 0)) throw std::invalid_argument("log scale needs a range above 0");
  if (o.log && o.symmetric) s.lin = 1e-3 * std::max(std::abs(s.lo), std::abs(s.hi));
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

}  // namespace subdiv::render
