#include "render/core/color_bar.h"

#include "mesh/atomic_file.h"

#include <stb/stb_easy_font.h>
#include <stb/stb_image_write.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <stdexcept>

namespace subdiv::render {
namespace {

constexpr std::array<float, 4> kInk{0, 0, 0, 1};

ColorBarItem rect(float x, float y, float w, float h, const std::array<float, 4>& rgba) {
  ColorBarItem it;
  it.x = x, it.y = y, it.w = w, it.h = h, it.rgba = rgba;
  return it;
}

ColorBarItem text(float x, float y, const std::string& s, float scale, const std::array<float, 4>& rgba) {
  ColorBarItem it;
  it.kind = ColorBarItem::Kind::Text;
  it.x = x, it.y = y, it.text = s, it.scale = scale, it.rgba = rgba;
  return it;
}

std::array<float, 4> opaque(const std::array<float, 3>& c) { return {c[0], c[1], c[2], 1.0f}; }

// Integer box [x0, x1) x [y0, y1) of the canvas, colour blended over what is there.
void fill(std::vector<std::uint8_t>& rgb, int width, int height, int x0, int y0, int x1, int y1,
          const std::array<float, 4>& c) {
  x0 = std::max(x0, 0), y0 = std::max(y0, 0), x1 = std::min(x1, width), y1 = std::min(y1, height);
  std::uint8_t opaque8[3];
  for (int k = 0; k < 3; ++k)
    opaque8[k] = static_cast<std::uint8_t>(std::lround(std::clamp(c[k], 0.0f, 1.0f) * 255.0f));
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) {
      std::uint8_t* p = &rgb[3 * (size_t(y) * width + x)];
      for (int k = 0; k < 3; ++k)
        p[k] = c[3] >= 1.0f ? opaque8[k]
                            : static_cast<std::uint8_t>(std::lround(c[3] * opaque8[k] + (1.0f - c[3]) * p[k]));
    }
}

// stb_easy_font emits axis-aligned quads (4 vertices of x, y, z, rgba, 16 bytes each).
void fill_text(std::vector<std::uint8_t>& rgb, int width, int height, const ColorBarItem& t) {
  std::vector<char> buffer(64 * 1000);
  std::string copy = t.text;
  const int quads = stb_easy_font_print(0, 0, copy.data(), nullptr, buffer.data(), int(buffer.size()));
  const int x = int(std::lround(t.x)), y = int(std::lround(t.y));
  for (int q = 0; q < quads; ++q) {
    float v[10];
    std::memcpy(v, buffer.data() + q * 64, sizeof v);
    const float qx0 = v[0], qy0 = v[1], qx1 = v[8], qy1 = v[9];  // vertices 0 and 2
    fill(rgb, width, height, x + int(std::lround(qx0 * t.scale)), y + int(std::lround(qy0 * t.scale)),
         x + int(std::lround(qx1 * t.scale)), y + int(std::lround(qy1 * t.scale)), t.rgba);
  }
}

}  // namespace

float text_width(const std::string& s, float scale) {
  std::string copy = s;
  return float(stb_easy_font_width(copy.data())) * scale;
}

std::string color_bar_label(double value) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", value);
  return buf;
}

std::string format_tick(float v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", v == 0.0f ? 0.0 : double(v));  // never "-0"
  return buf;
}

ColorBar color_bar_legend(ColorMap map, const ColorScale& scale, const std::string& title) {
  ColorBar b;
  constexpr float kFont = 2;  // glyphs at twice their size
  const int bar_h = 256, bar_w = 32, margin = 12, font_h = int(text_height(kFont));
  for (int i = 0; i <= 4; ++i) {
    const double v = unit_to_scale(scale, i / 4.0);
    b.ticks.emplace_back(v, color_bar_label(v));
  }
  int label_w = 0;
  for (auto& t : b.ticks) label_w = std::max(label_w, int(text_width(t.second, kFont)));
  b.bar_x0 = margin;
  b.bar_x1 = margin + bar_w;
  b.bar_top = margin + font_h + margin;
  b.bar_bottom = b.bar_top + bar_h - 1;
  b.width = std::max(b.bar_x1 + 8 + label_w + margin, int(text_width(title, kFont)) + 2 * margin);
  b.height = b.bar_bottom + 1 + margin + font_h / 2;
  b.items.push_back(text(float(margin), float(margin), title, kFont, kInk));
  for (int y = b.bar_top; y <= b.bar_bottom; ++y) {
    const double t = double(b.bar_bottom - y) / double(b.bar_bottom - b.bar_top);
    b.items.push_back(rect(float(b.bar_x0), float(y), float(bar_w), 1, opaque(color_map_color(map, t))));
  }
  for (int i = 0; i <= 4; ++i) {
    const int y = b.bar_bottom - int(std::lround(i / 4.0 * (b.bar_bottom - b.bar_top)));
    b.items.push_back(rect(float(b.bar_x1), float(y), 5, 1, kInk));
    b.items.push_back(text(float(b.bar_x1 + 8), float(y - font_h / 2), b.ticks[i].second, kFont, kInk));
  }
  return b;
}

ColorBar color_bar_on_image(int width, int height, ColorMap map, const ColorScale& scale, const std::string& label) {
  ColorBar b;
  b.width = width, b.height = height;
  const float fmin = float(scale.lo), fmax = float(scale.hi);
  float mid = scale.log ? float(unit_to_scale(scale, 0.5)) : 0.5f * (fmin + fmax);
  if (!scale.log && std::abs(mid) < 1e-4f * (fmax - fmin)) mid = 0.0f;  // symmetric range: exactly 0
  const float px = std::max(1.0f, std::floor(float(std::min(width, height)) / 200.0f));
  const float bar_h = 0.5f * float(height), bar_w = std::max(6.0f, 0.025f * float(width));
  const std::string ticks[3] = {format_tick(fmax), format_tick(mid), format_tick(fmin)};  // top to bottom
  b.ticks = {{fmin, ticks[2]}, {mid, ticks[1]}, {fmax, ticks[0]}};
  float label_w = 0.0f;
  for (auto& t : ticks) label_w = std::max(label_w, text_width(t, px));
  const float margin = 4.0f * px;
  const float x = float(width) - margin - label_w - 1.5f * margin - bar_w;
  const float y = 0.5f * (float(height) - bar_h);
  const std::array<float, 4> ink{0.05f, 0.05f, 0.05f, 1.0f}, paper{1.0f, 1.0f, 1.0f, 0.75f};
  const float title_w = text_width(label, px);
  const float box_x = x - margin;
  const float title_x = std::min(box_x, float(width) - title_w - 2.0f * margin);
  const float title_y = y - 2.0f * margin - text_height(px);
  b.bar_x0 = int(x), b.bar_x1 = int(x + bar_w), b.bar_top = int(y), b.bar_bottom = int(y + bar_h) - 1;
  b.items.push_back(rect(box_x, y - margin, float(width) - box_x, bar_h + 2.0f * margin, paper));
  b.items.push_back(rect(title_x, title_y - margin, float(width) - title_x, text_height(px) + 2.0f * margin, paper));
  const int slices = 64;
  for (int i = 0; i < slices; ++i) {
    const float t = 1.0f - (float(i) + 0.5f) / float(slices);  // top = max
    b.items.push_back(rect(x, y + bar_h * float(i) / float(slices), bar_w, bar_h / float(slices) + 0.5f,
                           opaque(color_map_color(map, t))));
  }
  for (int k = 0; k < 3; ++k) {
    const float ty = y + bar_h * 0.5f * float(k);
    b.items.push_back(rect(x + bar_w, ty - 0.5f * px, margin * 0.5f, px, ink));
    b.items.push_back(text(x + bar_w + 1.5f * margin, ty - 0.5f * text_height(px), ticks[k], px, ink));
  }
  b.items.push_back(text(title_x + margin, title_y, label, px, ink));
  return b;
}

std::vector<std::uint8_t> rasterize_color_bar(const ColorBar& b) {
  std::vector<std::uint8_t> rgb(size_t(b.width) * b.height * 3, 255);
  for (const ColorBarItem& it : b.items) {
    if (it.kind == ColorBarItem::Kind::Text) {
      fill_text(rgb, b.width, b.height, it);
    } else {
      fill(rgb, b.width, b.height, int(std::lround(it.x)), int(std::lround(it.y)), int(std::lround(it.x + it.w)),
           int(std::lround(it.y + it.h)), it.rgba);
    }
  }
  return rgb;
}

void write_color_bar_png(const ColorBar& b, const std::string& path) {
  const std::vector<std::uint8_t> rgb = rasterize_color_bar(b);
  std::vector<unsigned char> png;
  auto sink = [](void* ctx, void* data, int size) {
    auto* out = static_cast<std::vector<unsigned char>*>(ctx);
    out->insert(out->end(), static_cast<unsigned char*>(data), static_cast<unsigned char*>(data) + size);
  };
  if (!stbi_write_png_to_func(sink, &png, b.width, b.height, 3, rgb.data(), b.width * 3) || png.empty())
    throw std::runtime_error(path + ": cannot encode the PNG");
  AtomicFile f(path, true);
  f.stream().write(reinterpret_cast<const char*>(png.data()), std::streamsize(png.size()));
  f.commit();
}

}  // namespace subdiv::render
