// color_scale: which values a colour map spans, and how (linear or logarithmic): the one
// range type of the `curvature` command, the renderer's curvature shading and colour bar, the
// contact sheet and the viewer.
//
// A range is explicit, or robust: the [p, 100 - p] percentiles of the finite values (curvature
// spikes at extraordinary vertices and creases would otherwise take the whole map), or, for
// signed fields, symmetric: +-(100 - p)-th percentile of |value|, so that zero sits at the
// centre of a diverging map. Log scales: log10 between lo > 0 and hi for magnitudes; a
// symmetric log (linear within +-lin around zero, lin = 1e-3 of the range) for signed fields.
#pragma once

#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace subdiv::render {

struct ColorScale {
  double lo = 0, hi = 1;
  bool log = false;
  double lin = 0;  // signed log scale: the linear threshold (0: plain log10)
};

struct ScaleOptions {
  bool symmetric = false;                          // a signed field: range centred on zero
  bool log = false;                                // logarithmic mapping
  double percentile = 1;                           // robust range: p and 100 - p, p in [0, 50)
  std::optional<std::pair<double, double>> range;  // explicit lo, hi (then percentile unused)
};

//! \brief The scale of `values` (non-finite ones ignored) under `o`. With no finite value the
//! range is [-1, 1] (symmetric) or [0, 1]. With `weights` (one a value, e.g. the surface area
//! each vertex stands for: vertex_areas, surface_mesh.h) the percentiles are of the weighted
//! distribution, so that tessellations of different density (render's uniform grid, curvature's
//! adaptive one) give the same range for the same surface.
//! \throw std::invalid_argument for an empty or non-finite range, or a log scale of a range that
//! does not lie above 0 (magnitudes)
ColorScale make_color_scale(const std::vector<double>& values, const ScaleOptions& o,
                            const std::vector<double>& weights = {});

//! Values with the weight (surface area) each stands for: a field's distribution over a surface
//! (limit_field_distribution, field_distribution.h), the input of a range by area.
struct WeightedValues {
  std::vector<double> values, weights;  // the same length
  bool empty() const { return values.empty(); }
};
//! \brief make_color_scale(w.values, o, w.weights): the range of a distribution by area.
inline ColorScale make_area_color_scale(const WeightedValues& w, const ScaleOptions& o) {
  return make_color_scale(w.values, o, w.weights);
}

//! \brief Checks a robust range's percentile P as the commands take it (`--percentile`):
//! 0 <= P < 50 (ScaleOptions::percentile).
//! \throw std::invalid_argument saying what was expected and what was given
void check_color_percentile(double p);

//! \brief An explicit range as the commands spell it: "MIN,MAX" (the old `curvature` spelling
//! "MIN:MAX" is accepted too), two finite numbers with MIN < MAX.
//! \throw std::invalid_argument saying what was expected and what was given
std::pair<double, double> parse_color_range(const std::string& text);

//! \brief The scale of an explicit `--range` text: parse_color_range, then make_color_scale.
//! \throw std::invalid_argument from either (a bad spelling, or a log scale the range cannot take)
ColorScale explicit_color_scale(const std::string& range_text, bool symmetric, bool log);

//! \brief [0, 1] for a value (clamped, +-inf to the ends); NaN stays NaN (the neutral colour).
double scale_to_unit(const ColorScale& s, double value);
//! \brief Inverse of scale_to_unit on [0, 1] (legend ticks).
double unit_to_scale(const ColorScale& s, double t);

}  // namespace subdiv::render
