// curvature_field: a scalar curvature field on a limit tessellation, its statistics and
// the mapping of its values to [0, 1] for a colour map.
//
// Fields: mean H, Gaussian K, principal k1 >= k2 (signed: shown on a diverging map centred
// on zero), max |k| and the conformal Willmore density (k1 - k2)^2 / 4 = H^2 - K (zero at
// umbilics; magnitudes: shown on a sequential map). Values are NaN at extraordinary
// vertices, where curvature is undefined; they are excluded from statistics. Values that
// saturated to +-inf (LimitPoint::overflow) are clamped to the colour range.
#pragma once

#include "subdiv/tessellate/tessellate.h"

#include <string>
#include <vector>

namespace subdiv {

enum class CurvatureKind { Mean, Gauss, K1, K2, MaxAbs, Willmore };

// "mean" | "gauss" | "k1" | "k2" | "maxabs" | "willmore"; throws std::invalid_argument.
CurvatureKind parse_curvature_kind(const std::string& name);
std::string curvature_kind_name(CurvatureKind k);   // the name parse accepts
std::string curvature_kind_label(CurvatureKind k);  // e.g. "mean curvature H"
bool curvature_kind_signed(CurvatureKind k);        // Mean, Gauss, K1, K2

// One value per tessellation vertex (needs Tessellation built with fields).
std::vector<double> curvature_values(const Tessellation& t, CurvatureKind k);

struct FieldStats {
  int count = 0;       // finite values (infinite ones are counted in `overflowed`)
  int undefined = 0;   // NaN (at EVs)
  int overflowed = 0;  // +-inf
  double min = 0, max = 0, mean = 0;
  int argmin = -1, argmax = -1;  // vertex of the extremes (finite values)
  std::vector<std::pair<double, double>> percentiles;  // (p in [0, 100], value), nearest rank
};
FieldStats field_stats(const std::vector<double>& values, const std::vector<double>& percentiles = {1, 5, 25, 50, 75, 95, 99});

// Value of percentile p (0..100, nearest rank) of the finite values; NaN if there are none.
double field_percentile(const std::vector<double>& values, double p);

// What the colours span, and how: linear, or logarithmic (sequential: log10 between lo > 0
// and hi; signed: symmetric log, linear within +-lin around zero).
struct ColorScale {
  double lo = 0, hi = 1;
  bool log = false;
  double lin = 0;  // signed log scale: linear threshold
};

// Range from explicit bounds, or the [p, 100-p] percentiles of the values; signed fields
// get a symmetric range centred on zero. Throws std::invalid_argument for an empty range.
ColorScale make_color_scale(const std::vector<double>& values, bool is_signed, bool log, double percentile,
                            const double* lo = nullptr, const double* hi = nullptr);

// [0, 1] for a value (clamped, +-inf to the ends); NaN stays NaN (neutral colour).
double scale_to_unit(const ColorScale& s, double value);
// Inverse of scale_to_unit on [0, 1] (for legend ticks).
double unit_to_scale(const ColorScale& s, double t);

}  // namespace subdiv
