#include "subdiv/tessellate/curvature_field.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <iterator>
#include <limits>
#include <stdexcept>

namespace subdiv {

CurvatureField parse_curvature_field(const std::string& name) {
  std::string n = name;
  std::transform(n.begin(), n.end(), n.begin(), [](unsigned char c) { return std::tolower(c); });
  if (n == "mean" || n == "h") return CurvatureField::Mean;
  if (n == "gauss" || n == "gaussian" || n == "k") return CurvatureField::Gauss;
  if (n == "k1" || n == "max") return CurvatureField::K1;
  if (n == "k2" || n == "min") return CurvatureField::K2;
  if (n == "maxabs") return CurvatureField::MaxAbs;
  if (n == "willmore" || n == "h2") return CurvatureField::Willmore;
  if (n == "conformal" || n == "conformal_willmore" || n == "h2-k") return CurvatureField::Conformal;
  throw std::invalid_argument("unknown field '" + name + "' (" + curvature_field_names() + ")");
}

std::string curvature_field_names() {
  std::string out;
  for (CurvatureField k : kCurvatureFields) out += (out.empty() ? "" : ", ") + curvature_field_name(k);
  return out;
}

namespace {

// The vocabulary, one row a field in enum order: its name, its label, the words its title puts
// before the definition, the definition (no-break spaces U+00A0 keep it on one line when a
// legend wraps its title), whether the unit is squared, whether it takes both signs.
struct FieldWords {
  const char *name, *label, *title_words, *definition;
  bool squared, both_signs;
};
constexpr FieldWords kFieldWords[] = {
    {"mean", "mean curvature H", "mean curvature", "H\u00a0=\u00a0(k₁\u00a0+\u00a0k₂)/2", false, true},
    {"gauss", "Gaussian curvature K", "Gaussian curvature", "K\u00a0=\u00a0k₁k₂", true, true},
    {"k1", "principal curvature k1", "principal curvature", "k₁\u00a0≥\u00a0k₂", false, true},
    {"k2", "principal curvature k2", "principal curvature", "k₂\u00a0≤\u00a0k₁", false, true},
    {"maxabs", "max |k|", "max |k| =", "max(|k₁|,\u00a0|k₂|)", false, false},
    {"willmore", "Willmore density H^2", "Willmore density", "H²\u00a0=\u00a0(k₁\u00a0+\u00a0k₂)²/4", true, false},
    {"conformal", "conformal Willmore H^2-K = (k1-k2)^2/4", "conformal Willmore density",
     "H²\u00a0−\u00a0K\u00a0=\u00a0(k₁\u00a0−\u00a0k₂)²/4", true, false},
};
static_assert(std::size(kFieldWords) == std::size(kCurvatureFields) &&
                  static_cast<size_t>(CurvatureField::Conformal) + 1 == std::size(kFieldWords),
              "one row a field, in enum order");

const FieldWords& words(CurvatureField k) { return kFieldWords[static_cast<size_t>(k)]; }

}  // namespace

std::string curvature_field_name(CurvatureField k) { return words(k).name; }
std::string curvature_field_label(CurvatureField k) { return words(k).label; }
std::string curvature_field_definition(CurvatureField k) { return words(k).definition; }
std::string curvature_field_unit(CurvatureField k) { return words(k).squared ? "1/length²" : "1/length"; }
std::string curvature_field_title(CurvatureField k) {
  return std::string(words(k).title_words) + " " + words(k).definition + " [" + curvature_field_unit(k) + "]";
}
bool curvature_field_signed(CurvatureField k) { return words(k).both_signs; }

std::vector<double> curvature_values(const Tessellation& t, CurvatureField k) {
  if (t.H.size() != t.n_vertices()) throw std::invalid_argument("tessellation has no curvature fields");
  std::vector<double> out(t.n_vertices());
  for (size_t i = 0; i < out.size(); ++i) {
    const double a = t.k1[i], b = t.k2[i];
    switch (k) {
      case CurvatureField::Mean:
        out[i] = t.H[i];
        break;
      case CurvatureField::Gauss:
        out[i] = t.K[i];
        break;
      case CurvatureField::K1:
        out[i] = a;
        break;
      case CurvatureField::K2:
        out[i] = b;
        break;
      case CurvatureField::MaxAbs:
        out[i] = std::max(std::abs(a), std::abs(b));
        break;
      case CurvatureField::Willmore:
        out[i] = t.H[i] * t.H[i];
        break;
      case CurvatureField::Conformal:
        out[i] = 0.25 * (a - b) * (a - b);
        break;  // NaN propagates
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
    if (std::isnan(x)) {
      ++s.undefined;
      continue;
    }
    if (std::isinf(x)) {
      ++s.overflowed;
      continue;
    }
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

}  // namespace subdiv
