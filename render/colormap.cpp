#include "render/colormap.h"
#include "render/colormap_tables.h"

#include <algorithm>
#include <cmath>

namespace subdiv::render {

// The renderer's maps are the published 256-entry tables of colormap_tables.h (Moreland's
// cool-warm, matplotlib's viridis), so the shader, the on-image colour bar and the
// `subdiv curvature` PLY colours all show the same colours.
glm::vec3 colormap(ColorMap map, float t) {
  t = std::clamp(std::isfinite(t) ? t : 0.5f, 0.0f, 1.0f);
  const std::array<float, 3> c = table_color(map == ColorMap::Viridis ? TableMap::Viridis : TableMap::CoolWarm, t);
  return glm::vec3(c[0], c[1], c[2]);
}

std::vector<glm::vec3> colormap_table(ColorMap map, int n) {
  std::vector<glm::vec3> t(size_t(std::max(n, 2)));
  for (size_t i = 0; i < t.size(); ++i) t[i] = colormap(map, float(i) / float(t.size() - 1));
  return t;
}

FieldRange robust_range(const std::vector<float>& values, float percentile, bool symmetric) {
  std::vector<float> v;
  v.reserve(values.size());
  for (float x : values)
    if (std::isfinite(x)) v.push_back(symmetric ? std::abs(x) : x);
  if (v.empty()) return {symmetric ? -1.0f : 0.0f, 1.0f};
  auto pick = [&](float q) {
    size_t k = std::min(v.size() - 1, size_t(q * float(v.size() - 1) + 0.5f));
    std::nth_element(v.begin(), v.begin() + std::ptrdiff_t(k), v.end());
    return v[k];
  };
  FieldRange r;
  if (symmetric) {
    float m = pick(1.0f - percentile);
    if (!(m > 0.0f)) m = 1.0f;
    r = {-m, m};
  } else {
    r = {pick(percentile), pick(1.0f - percentile)};
    if (!(r.max > r.min)) r.max = r.min + 1.0f;
  }
  return r;
}

}  // namespace subdiv::render
