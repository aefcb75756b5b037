// color_bar: the legend of a colour-mapped field, the one colour-bar writer of the project: a
// vertical bar of the colour map, tick values and the field's title (name, definition, unit),
// laid out once as a list of rectangles and texts in pixels, origin top left. Text is set in
// label_font() (render/core/text_font.h: DejaVu Sans through stb_truetype). Two layouts:
//   legend     a stand-alone image (`subdiv curvature`'s OUT-legend.png): five ticks from lo to
//              hi with four significant digits, rasterised here on the CPU and written as PNG
//   on image   the bar in a margin band at the right edge of a rendered frame
//              (color_bar_margin): the renderer frames the object in the part left of it, so
//              the bar never covers the object; 3 to 7 "nice" ticks (round numbers; powers of
//              ten on a log scale); drawn by the renderer's 2D overlay (render/gl/overlay.h)
// Both take the same ColorMap and ColorScale, so a bar always shows what the surface shows.
//
// Labels cannot be read as signs: negative numbers carry U+2212 MINUS SIGN, exponents are
// superscripts (10⁻³, never "1e-03"), and the tick marks are drawn inside the bar, on its
// label side, in black or white against the bar's colour, so no dash stands next to a label.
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
  float x = 0, y = 0, w = 0, h = 0;       // rect: the box; text: its line's top left (w, h: its size)
  std::array<float, 4> rgba{0, 0, 0, 1};  // sRGB colour and opacity
  std::string text;                       // UTF-8
  float size = 12;                        // text: pixel size (line height) in label_font()
};

struct ColorBar {
  int width = 0, height = 0;        // the canvas: the legend's own size, or the frame's
  std::vector<ColorBarItem> items;  // in drawing order
  // The bar's pixel rectangle [x0, x1) x [top, bottom]: row `top` shows t = 1 (scale.hi), row
  // `bottom` t = 0 (scale.lo).
  int bar_x0 = 0, bar_x1 = 0, bar_top = 0, bar_bottom = 0;
  std::vector<std::pair<double, std::string>> ticks;  // value and its label, bottom to top
  // On image: the margin band [margin_x0, width) the bar and its texts lie in (the legend: 0).
  int margin_x0 = 0;
};

//! \brief The stand-alone legend (white background, black ink, bar 32 x 256 px).
ColorBar color_bar_legend(ColorMap map, const ColorScale& scale, const std::string& title);
//! \brief The bar over a width x height frame, in the band color_bar_margin(width, height,
//! title) wide at its right edge; the title is wrapped to the band (and set smaller if a word
//! does not fit).
ColorBar color_bar_on_image(int width, int height, ColorMap map, const ColorScale& scale, const std::string& title);
//! \brief Width in pixels of the on-image bar's margin band for a width x height frame: 16% of
//! the width, at least what the bar with its labels and the title's longest unbreakable part
//! (words are split at ASCII spaces only) need, at most 40% of the width.
int color_bar_margin(int width, int height, const std::string& title);
//! \brief Pixel size of the on-image bar's labels (and of the renderer's caption) for a frame.
float label_text_size(int width, int height);

//! \brief Number as plain ASCII, 4 significant digits ("-0.0125", "1.25e+04"): machine output.
std::string color_bar_label(double value);
//! \brief A number for display: `significant` digits, U+2212 for a minus, exponents outside
//! [1e-3, 1e5) as superscripts ("1.25×10⁴", "10⁻⁵"), never "−0".
std::string display_number(double value, int significant = 4);
//! \brief The ticks of the on-image bar: 3 to 7 round values inside [lo, hi] (steps 1, 2, 2.5,
//! 5 times a power of ten; powers of ten, with 2 and 5 times them when few, on a log scale), each
//! with its display label, in increasing order.
std::vector<std::pair<double, std::string>> nice_ticks(const ColorScale& scale);

//! \brief The bar's items rasterised on the CPU: width * height * 3 bytes, row 0 at the top,
//! white where nothing is drawn (translucent items are blended over white).
std::vector<std::uint8_t> rasterize_color_bar(const ColorBar& bar);

//! \brief The rasterised bar as a PNG, written atomically.
//! \throw std::runtime_error "path: cannot write ..." (no file left)
void write_color_bar_png(const ColorBar& bar, const std::string& path);

}  // namespace subdiv::render
