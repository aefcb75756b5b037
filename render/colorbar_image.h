// colorbar_image: the legend of a colour-mapped field as a stand-alone PNG (CPU only):
// a vertical bar of the colour map, the range's ends and three inner ticks as numbers
// (stb_easy_font), and the field's name. Written atomically.
#pragma once

#include "render/colormap_tables.h"
#include "subdiv/tessellate/curvature_field.h"

#include <cstdint>
#include <string>
#include <vector>

namespace subdiv::render {

struct ColorBarImage {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgb;  // width * height * 3, row 0 at the top
  // The bar's pixel rectangle [x0, x1) x [top, bottom]: row `top` shows t = 1 (scale.hi),
  // row `bottom` t = 0 (scale.lo); row y shows t = (bottom - y) / (bottom - top).
  int bar_x0 = 0, bar_x1 = 0, bar_top = 0, bar_bottom = 0;
  std::vector<std::pair<double, std::string>> ticks;  // value and its label, bottom to top
};

ColorBarImage make_color_bar(TableMap map, const ColorScale& scale, const std::string& title);

// Tick label: 4 significant digits ("-0.0125", "1.25e+04").
std::string color_bar_label(double value);

// PNG through stb_image_write; throws std::runtime_error "path: cannot write ..." (no file left).
void write_color_bar_png(const ColorBarImage& image, const std::string& path);

}  // namespace subdiv::render
