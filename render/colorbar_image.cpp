#include "render/colorbar_image.h"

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

constexpr int kFontScale = 2;  // stb_easy_font glyphs are ~7 px high; drawn at 2x

void fill(ColorBarImage& im, int x0, int y0, int x1, int y1, const std::array<std::uint8_t, 3>& c) {
  x0 = std::max(x0, 0), y0 = std::max(y0, 0), x1 = std::min(x1, im.width), y1 = std::min(y1, im.height);
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) std::copy(c.begin(), c.end(), &im.rgb[3 * (size_t(y) * im.width + x)]);
}

// stb_easy_font emits axis-aligned quads (4 vertices of x, y, z, rgba); fill each one.
void text(ColorBarImage& im, int x, int y, const std::string& s) {
  std::vector<char> buffer(64 * 1000);
  std::string copy = s;
  const int quads = stb_easy_font_print(0, 0, copy.data(), nullptr, buffer.data(), int(buffer.size()));
  for (int q = 0; q < quads; ++q) {
    float v[10];
    std::memcpy(v, buffer.data() + q * 64, sizeof v);
    const float qx0 = v[0], qy0 = v[1], qx1 = v[8], qy1 = v[9];  // vertices 0 and 2 (16 bytes each)
    fill(im, x + int(std::lround(qx0 * kFontScale)), y + int(std::lround(qy0 * kFontScale)),
         x + int(std::lround(qx1 * kFontScale)), y + int(std::lround(qy1 * kFontScale)), {0, 0, 0});
  }
}

int text_width(const std::string& s) {
  std::string copy = s;
  return stb_easy_font_width(copy.data()) * kFontScale;
}

}  // namespace

std::string color_bar_label(double value) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", value);
  return buf;
}

ColorBarImage make_color_bar(TableMap map, const ColorScale& scale, const std::string& title) {
  ColorBarImage im;
  const int bar_h = 256, bar_w = 32, margin = 12, font_h = 7 * kFontScale;
  for (int i = 0; i <= 4; ++i) {
    const double v = unit_to_scale(scale, i / 4.0);
    im.ticks.emplace_back(v, color_bar_label(v));
  }
  int label_w = 0;
  for (auto& t : im.ticks) label_w = std::max(label_w, text_width(t.second));
  im.bar_x0 = margin;
  im.bar_x1 = margin + bar_w;
  im.bar_top = margin + font_h + margin;
  im.bar_bottom = im.bar_top + bar_h - 1;
  im.width = std::max(im.bar_x1 + 8 + label_w + margin, text_width(title) + 2 * margin);
  im.height = im.bar_bottom + 1 + margin + font_h / 2;
  im.rgb.assign(size_t(im.width) * im.height * 3, 255);
  text(im, margin, margin, title);
  for (int y = im.bar_top; y <= im.bar_bottom; ++y) {
    const double t = double(im.bar_bottom - y) / double(im.bar_bottom - im.bar_top);
    fill(im, im.bar_x0, y, im.bar_x1, y + 1, table_color8(map, t));
  }
  for (int i = 0; i <= 4; ++i) {
    const int y = im.bar_bottom - int(std::lround(i / 4.0 * (im.bar_bottom - im.bar_top)));
    fill(im, im.bar_x1, y, im.bar_x1 + 5, y + 1, {0, 0, 0});
    text(im, im.bar_x1 + 8, y - font_h / 2, im.ticks[i].second);
  }
  return im;
}

void write_color_bar_png(const ColorBarImage& im, const std::string& path) {
  std::vector<unsigned char> png;
  auto sink = [](void* ctx, void* data, int size) {
    auto* out = static_cast<std::vector<unsigned char>*>(ctx);
    out->insert(out->end(), static_cast<unsigned char*>(data), static_cast<unsigned char*>(data) + size);
  };
  if (!stbi_write_png_to_func(sink, &png, im.width, im.height, 3, im.rgb.data(), im.width * 3) || png.empty())
    throw std::runtime_error(path + ": cannot encode the PNG");
  AtomicFile f(path, true);
  f.stream().write(reinterpret_cast<const char*>(png.data()), std::streamsize(png.size()));
  f.commit();
}

}  // namespace subdiv::render
