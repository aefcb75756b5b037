#include "render/core/field_histogram.h"

#include <algorithm>
#include <cmath>

namespace subdiv::render {

FieldHistogram field_histogram(const std::vector<float>& values, const ColorScale& scale, int bins,
                               const std::vector<double>& weights) {
  FieldHistogram h;
  const int n = std::max(bins, 1);
  h.counts.assign(size_t(n), 0.0f);
  h.total = values.size();
  for (size_t i = 0; i < values.size(); ++i) {
    const float x = values[i];
    if (std::isnan(x)) {
      ++h.undefined;
    } else if (x < scale.lo) {
      ++h.below;
    } else if (x > scale.hi) {
      ++h.above;
    } else {
      const double t = scale_to_unit(scale, double(x));
      h.counts[size_t(std::clamp(int(t * n), 0, n - 1))] += i < weights.size() ? float(weights[i]) : 1.0f;
    }
  }
  h.max_count = *std::max_element(h.counts.begin(), h.counts.end());
  return h;
}

}  // namespace subdiv::render
