//! \file
//! field_histogram: how the values of a scalar field (curvature) fall along its colour scale,
//! for the histogram the viewer shows under its colour legend. Bins are equal steps of the
//! scale's [0, 1] position (color_scale.h scale_to_unit), so that they line up with the colours
//! of the map, on linear and log scales alike; values outside the range and undefined ones
//! (NaN, at extraordinary vertices) are counted apart, not piled into the end bins.
#pragma once

#include "render/core/color_scale.h"

#include <cstddef>
#include <vector>

namespace subdiv::render {

//! \brief Counts of a field's values along a colour scale.
struct FieldHistogram {
  std::vector<float> counts;  //!< per bin, bin i = scale positions [i / n, (i + 1) / n): values, or
                              //!< their weights (surface area) when given
  size_t below = 0;           //!< values below the range's low end (also -inf)
  size_t above = 0;           //!< values above its high end (also +inf)
  size_t undefined = 0;       //!< NaN values
  size_t total = 0;           //!< all values
  float max_count = 0;        //!< the largest bin
};

//! \brief The histogram of `values` along `scale` in `bins` bins (at least 1). With `weights` (one a
//! value: vertex_areas, surface_mesh.h) a bin holds the area of its values, the distribution the
//! robust range is taken from; below/above/undefined still count values.
FieldHistogram field_histogram(const std::vector<float>& values, const ColorScale& scale, int bins,
                               const std::vector<double>& weights = {});

}  // namespace subdiv::render
