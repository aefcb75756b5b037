#include "render/core/colormap.h"

#include <algorithm>

namespace subdiv::render {

std::vector<glm::vec3> color_map_table(ColorMap map, int n) {
  std::vector<glm::vec3> t(size_t(std::max(n, 2)));
  for (size_t i = 0; i < t.size(); ++i) {
    const std::array<float, 3> c = color_map_color(map, float(i) / float(t.size() - 1));
    t[i] = glm::vec3(c[0], c[1], c[2]);
  }
  return t;
}

}  // namespace subdiv::render
