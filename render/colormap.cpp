#include "render/colormap.h"

#include <algorithm>
#include <cmath>

namespace subdiv::render {

// Viridis at 9 evenly spaced points (matplotlib's _viridis_data, matplotlib.cm.viridis at t = i / 8).
static const glm::vec3 kViridis[9] = {
    {0.267004f, 0.004874f, 0.329415f}, {0.278826f, 0.175490f, 0.483397f}, {0.229739f, 0.322361f, 0.545706f},
    {0.172719f, 0.448791f, 0.557885f}, {0.127568f, 0.566949f, 0.550556f}, {0.157851f, 0.683765f, 0.501686f},
    {0.369214f, 0.788888f, 0.382914f}, {0.678489f, 0.863742f, 0.189503f}, {0.993248f, 0.906157f, 0.143936f}};

glm::vec3 colormap(ColorMap map, float t) {
  t = std::clamp(std::isfinite(t) ? t : 0.5f, 0.0f, 1.0f);
  if (map == ColorMap::Viridis) {
    float x = t * 8.0f;
    int i = std::min(int(x), 7);
    return glm::mix(kViridis[i], kViridis[i + 1], x - float(i));
  }
  const glm::vec3 cool(0.230f, 0.299f, 0.754f), white(0.865f, 0.865f, 0.865f), warm(0.706f, 0.016f, 0.150f);
  return t < 0.5f ? glm::mix(cool, white, t * 2.0f) : glm::mix(white, warm, t * 2.0f - 1.0f);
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
