// colormap: colour maps for scalar fields (curvature), shared by the surface shader
// (uploaded as a 1D texture) and the on-image colour bar, so both show the same colours.
//   Diverging  Moreland 2009 "cool to warm" (256-entry table) for signed fields
//   Viridis    perceptually uniform sequential map (van der Walt & Smith, matplotlib 2015)
// Both come from the published tables in colormap_tables.h.
// Colours are display (sRGB-encoded) values in [0, 1].
#pragma once

#include <glm/glm.hpp>

#include <string>
#include <vector>

namespace subdiv::render {

enum class ColorMap { Diverging, Viridis };

glm::vec3 colormap(ColorMap map, float t);  // t clamped to [0, 1]
std::vector<glm::vec3> colormap_table(ColorMap map, int n);  // n samples, t = i / (n - 1)

// Value range shown by a colour map.
struct FieldRange {
  float min = 0.0f, max = 1.0f;
};
// Range of `values` ignoring non-finite ones, clipped at the given lower/upper percentiles
// (curvature has spikes at extraordinary vertices); symmetric about 0 when `symmetric`.
FieldRange robust_range(const std::vector<float>& values, float percentile, bool symmetric);

}  // namespace subdiv::render
