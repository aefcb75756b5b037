// color_bar: the legend of a colour-mapped field, the one colour-bar writer of the project: a
// vertical bar of the colour map, tick values and the field's name, laid out once as a list of
// rectangles and texts (stb_easy_font glyphs) in pixels, origin top left. Two layouts:
//   legend     a stand-alone image (`subdiv curvature`'s OUT-legend.png): five ticks with four
//              significant digits, rasterised here on the CPU and written as PNG
//   on image   the bar at the right edge of a rendered frame, sized to it, three ticks (min, mid,
//              max) with three digits on a translucent panel; the renderer draws its items with
//              its 2D overlay (render/gl/overlay.h)
// Both take the same ColorMap and ColorScale, so a bar always shows what the surface shows.
#pragma once

#include "render/core/color_scale.h"
#include "render/core/colormap.h"

#include <array>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace subdiv::render {

struct ColorBarItem {
  enum class Kind { Rect, Text } kind = Kind::Rect;
  float x = 0, y = 0, w = 0, h = 0;       // rect: the box; text: its top left (w, h unused)
  std::array<float, 4> rgba{0, 0, 0, 1};  // sRGB colour and opacity
  std::string text;
  float scale = 1;  // text: glyph scale (stb_easy_font glyphs are 7 px high at scale 1)
};

struct ColorBar {
  int width = 0, height = 0;        // the canvas: the legend's own size, or the frame's
  std::vector<ColorBarItem> items;  // in drawing order
  // The bar's pixel rectangle [x0, x1) x [top, bottom]: row `top` shows t = 1 (scale.hi), row
  // `bottom` t = 0 (scale.lo).
  int bar_x0 = 0, bar_x1 = 0, bar_top = 0, bar_bottom = 0;
  std::vector<std::pair<double, std::string>> ticks;  // value and its label, bottom to top
};

//! \brief The stand-alone legend (white background, black ink, bar 32 x 256 px).
ColorBar color_bar_legend(ColorMap map, const ColorScale& scale, const std::string& title);
//! \brief The bar drawn over a width x height frame, at its right edge, sized to it.
ColorBar color_bar_on_image(int width, int height, ColorMap map, const ColorScale& scale, const std::string& label);

//! \brief Tick label of the legend: 4 significant digits ("-0.0125", "1.25e+04").
std::string color_bar_label(double value);
//! \brief Tick label on the image: 3 significant digits, never "-0".
std::string format_tick(float value);

//! \brief Width and height in pixels of `text` in stb_easy_font at `scale`.
float text_width(const std::string& text, float scale);
inline float text_height(float scale) { return 7.0f * scale; }

//! \brief The bar's items rasterised on the CPU: width * height * 3 bytes, row 0 at the top,
//! white where nothing is drawn (translucent items are blended over white).
std::vector<std::uint8_t> rasterize_color_bar(const ColorBar& bar);

//! \brief The rasterised bar as a PNG, written atomically.
//! \throw std::runtime_error "path: cannot write ..." (no file left)
void write_color_bar_png(const ColorBar& bar, const std::string& path);

}  // namespace subdiv::render
