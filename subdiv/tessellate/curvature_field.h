// curvature_field: a scalar curvature field on a limit tessellation, its statistics and
// percentiles. (How values become colours: render/core/color_scale.h and colormap.h.)
//
// Fields (the one vocabulary, docs/ARCHITECTURE.md "Curvature vocabulary"): mean H, Gaussian K, principal k1 >= k2 (signed:
// shown on a diverging map centred on zero), max |k|, the Willmore density H^2 (the integrand of
// `integrate`'s and `optimize`'s Willmore energy) and the conformal Willmore density
// H^2 - K = (k1 - k2)^2 / 4 (zero at umbilics; magnitudes: shown on a sequential map). Values are
// NaN at extraordinary vertices, where curvature is undefined; they are excluded from
// statistics. Values that saturated to +-inf (LimitPoint::overflow) are clamped to the colour
// range.
#pragma once

#include "subdiv/tessellate/tessellate.h"

#include <string>
#include <vector>

namespace subdiv {

//! The one vocabulary of curvature fields: `curvature --field`, `render --shading
//! curvature:FIELD`, the contact sheet and the viewer all take these.
enum class CurvatureField { Mean, Gauss, K1, K2, MaxAbs, Willmore, Conformal };
inline constexpr CurvatureField kCurvatureFields[] = {
    CurvatureField::Mean,   CurvatureField::Gauss,    CurvatureField::K1,       CurvatureField::K2,
    CurvatureField::MaxAbs, CurvatureField::Willmore, CurvatureField::Conformal};

//! \brief "mean" | "gauss" | "k1" | "k2" | "maxabs" | "willmore" | "conformal" (any case; also
//! the aliases h, gaussian, k, max = k1, min = k2, h2 = willmore, conformal_willmore and h2-k =
//! conformal). \throw std::invalid_argument listing the names
CurvatureField parse_curvature_field(const std::string& name);
//! \brief The field names, comma-separated, for help texts and messages.
std::string curvature_field_names();
//! \brief The name parse_curvature_field accepts ("mean", "gauss", ...).
std::string curvature_field_name(CurvatureField k);
//! \brief What legends and captions show, e.g. "mean curvature H".
std::string curvature_field_label(CurvatureField k);
//! \brief The field's definition in UTF-8 (subscripts, superscripts, U+2212 minus), e.g.
//! "H = (k₁ + k₂)/2"; the one place the definitions live.
std::string curvature_field_definition(CurvatureField k);
//! \brief The field's unit in those of the mesh coordinates: "1/length" (H, k1, k2, max |k|) or
//! "1/length²" (K, H^2, H^2 - K).
std::string curvature_field_unit(CurvatureField k);
//! \brief The colour bar's title: label, definition where it adds to the label, unit, e.g.
//! "mean curvature H = (k₁ + k₂)/2 [1/length]".
std::string curvature_field_title(CurvatureField k);
//! \brief True for the fields with both signs (Mean, Gauss, K1, K2): diverging colour map,
//! range symmetric about zero. MaxAbs, Willmore and Conformal are magnitudes.
bool curvature_field_signed(CurvatureField k);

//! \brief One value per tessellation vertex: H, K, k1, k2, max(|k1|, |k2|), H^2 or (k1 - k2)^2 / 4.
//! NaN where the curvature is undefined (extraordinary vertices), +-inf where it saturated.
//! \pre t was built with TessellateOptions::fields (and its polygons are still in it)
//! \throw std::invalid_argument when t has no curvature fields
std::vector<double> curvature_values(const Tessellation& t, CurvatureField k);

struct FieldStats {
  int count = 0;       // finite values (infinite ones are counted in `overflowed`)
  int undefined = 0;   // NaN (at EVs)
  int overflowed = 0;  // +-inf
  double min = 0, max = 0, mean = 0;
  int argmin = -1, argmax = -1;                        // vertex of the extremes (finite values)
  std::vector<std::pair<double, double>> percentiles;  // (p in [0, 100], value), nearest rank
};
//! \brief Count, extremes (with their vertices), mean and the asked percentiles of the finite
//! values; NaN and +-inf are counted apart.
FieldStats field_stats(const std::vector<double>& values,
                       const std::vector<double>& percentiles = {1, 5, 25, 50, 75, 95, 99});

//! \brief Percentile p in [0, 100] of the finite values, by nearest rank (index
//! round(p / 100 (n - 1)) of the sorted values); NaN if there is no finite value.
double field_percentile(const std::vector<double>& values, double p);

}  // namespace subdiv
