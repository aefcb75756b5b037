#include "render/color_bar.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace subdiv::render {

std::string format_tick(float v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", v == 0.0f ? 0.0 : double(v));  // never "-0"
  return buf;
}

void draw_color_bar(Overlay& o, int width, int height, ColorMap map, const FieldRange& range,
                    const std::string& label) {
  float scale = std::max(1.0f, std::floor(float(std::min(width, height)) / 200.0f));
  float bar_h = 0.5f * float(height), bar_w = std::max(6.0f, 0.025f * float(width));
  float mid = 0.5f * (range.min + range.max);
  if (std::abs(mid) < 1e-4f * (range.max - range.min)) mid = 0.0f;  // symmetric range: exactly 0
  std::string ticks[3] = {format_tick(range.max), format_tick(mid), format_tick(range.min)};
  float label_w = 0.0f;
  for (auto& t : ticks) label_w = std::max(label_w, Overlay::text_width(t, scale));
  float margin = 4.0f * scale;
  float x = float(width) - margin - label_w - 1.5f * margin - bar_w;
  float y = 0.5f * (float(height) - bar_h);
  const glm::vec4 ink(0.05f, 0.05f, 0.05f, 1.0f), paper(1.0f, 1.0f, 1.0f, 0.75f);
  float title_w = Overlay::text_width(label, scale);
  float box_x = x - margin;
  float title_x = std::min(box_x, float(width) - title_w - 2.0f * margin);
  float title_y = y - 2.0f * margin - Overlay::text_height(scale);
  o.rect(box_x, y - margin, float(width) - box_x, bar_h + 2.0f * margin, paper);
  o.rect(title_x, title_y - margin, float(width) - title_x, Overlay::text_height(scale) + 2.0f * margin, paper);
  const int slices = 64;
  for (int i = 0; i < slices; ++i) {
    float t = 1.0f - (float(i) + 0.5f) / float(slices);  // top = max
    o.rect(x, y + bar_h * float(i) / float(slices), bar_w, bar_h / float(slices) + 0.5f, glm::vec4(colormap(map, t), 1.0f));
  }
  for (int k = 0; k < 3; ++k) {
    float ty = y + bar_h * 0.5f * float(k);
    o.rect(x + bar_w, ty - 0.5f * scale, margin * 0.5f, scale, ink);
    o.text(x + bar_w + 1.5f * margin, ty - 0.5f * Overlay::text_height(scale), ticks[k], scale, ink);
  }
  o.text(title_x + margin, title_y, label, scale, ink);
}

}  // namespace subdiv::render
