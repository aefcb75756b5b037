// Legends and labels (issue 14, requirement 3): the label font (text_font.h: DejaVu Sans through
// stb_truetype, the segment-glyph fallback), numbers that cannot be read as signs (U+2212,
// superscript exponents, "nice" ticks, positive log ticks without a minus), tick marks inside
// the bar instead of dashes beside the labels, and the on-image bar inside its margin band.
#include "render/core/color_bar.h"
#include "render/core/text_font.h"
#include "subdiv/tessellate/curvature_field.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

using namespace subdiv;
using namespace subdiv::render;

namespace {

const std::string kMinus = "\u2212";

bool starts_with(const std::string& s, const std::string& prefix) { return s.compare(0, prefix.size(), prefix) == 0; }

int ink_of(TextFont& font, const std::string& text, float px) {
  int ink = 0;
  for (const GlyphQuad& q : font.layout(text, 0, 0, px))
    for (int j = 0; j < q.h; ++j)
      for (int i = 0; i < q.w; ++i)
        ink += font.atlas().coverage[size_t(q.atlas_y + j) * size_t(font.atlas().width) + size_t(q.atlas_x + i)] > 128;
  return ink;
}

TEST(LegendText, DecodesUtf8AndReplacesBadBytes) {
  EXPECT_EQ(decode_utf8("a\u2212b\u00b2"), (std::vector<char32_t>{'a', 0x2212, 'b', 0xB2}));
  EXPECT_EQ(decode_utf8("x\xff"), (std::vector<char32_t>{'x', 0xFFFD}));
  EXPECT_EQ(decode_utf8("\xe2\x88"), (std::vector<char32_t>{0xFFFD, 0xFFFD}));  // truncated
}

TEST(LegendText, LabelFontIsDejaVuWithTheMinusSign) {
  TextFont& font = label_font();
  ASSERT_TRUE(font.is_truetype()) << "no TrueType font (" << font.name() << "): install fonts-dejavu-core";
  for (char32_t c : {char32_t('1'), char32_t(0x2212), char32_t(0x207B), char32_t(0x00B2), char32_t(0x2081),
                     char32_t(0x00D7), char32_t(0x00A0), char32_t(0x2265)})
    EXPECT_TRUE(font.has_glyph(c)) << std::hex << unsigned(c);
  const float px = 16;
  const FontMetrics m = font.metrics(px);
  EXPECT_NEAR(m.ascent + m.descent, px, 0.01);
  EXPECT_GT(m.ascent, m.cap_height);
  EXPECT_GT(m.cap_height, 0.55f * px);
  EXPECT_GT(font.width("\u22121", px), font.width("1", px) + 0.3f * px);  // the minus is wide
  EXPECT_GT(font.width("\u2212", px), font.width("-", px));              // wider than a hyphen
  EXPECT_GT(ink_of(font, "1", px), 10);
  EXPECT_GT(ink_of(font, kMinus, px), 5);
  // A glyph lies on the line: its ink starts below the line top and ends above its bottom.
  const std::vector<GlyphQuad> q = font.layout("H", 3, 7, px);
  ASSERT_EQ(q.size(), 1u);
  EXPECT_NEAR(q[0].y, 7 + m.ascent - m.cap_height, 1.0);
  EXPECT_NEAR(q[0].y + q[0].h, 7 + m.ascent, 1.0);
  EXPECT_TRUE(font.layout("  ", 0, 0, px).empty());
}

TEST(LegendText, MissingFontFileFailsOnOneLineAndTheFallbackDraws) {
  try {
    TextFont bad("/nonexistent/font.ttf");
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()), "/nonexistent/font.ttf: cannot read the font file");
  }
  std::unique_ptr<TextFont> seg = TextFont::segment_font();
  EXPECT_FALSE(seg->is_truetype());
  EXPECT_FALSE(seg->has_glyph(0x2212));
  EXPECT_EQ(seg->layout("\u22121", 0, 0, 20).size(), 2u);  // drawn with its look-alike
  EXPECT_GT(ink_of(*seg, "8", 20), 20);
}

TEST(LegendText, NumbersUseTheMinusSignAndSuperscripts) {
  EXPECT_EQ(display_number(-13.06), kMinus + "13.06");
  EXPECT_EQ(display_number(13.06), "13.06");
  EXPECT_EQ(display_number(-0.0), "0");
  EXPECT_EQ(display_number(0.001), "0.001");
  EXPECT_EQ(display_number(1e-5, 1), "10\u207b\u2075");
  EXPECT_EQ(display_number(2.5e-5, 2), "2.5\u00d710\u207b\u2075");
  EXPECT_EQ(display_number(-1.25e5, 3), kMinus + "1.25\u00d710\u2075");
  EXPECT_EQ(display_number(30, 1), "30");  // whole numbers below 10^5 in full
  EXPECT_EQ(display_number(12500, 3), "12500");
  EXPECT_EQ(color_bar_label(-0.5), "-0.5");  // machine output stays ASCII
}

TEST(LegendText, NiceTicksAreRoundInsideTheRangeAndFew) {
  ColorScale s;
  s.lo = -13.06, s.hi = 13.06;
  auto ticks = nice_ticks(s);
  ASSERT_EQ(ticks.size(), 5u);
  EXPECT_EQ(ticks[0].second, kMinus + "10");
  EXPECT_EQ(ticks[2].second, "0");
  EXPECT_EQ(ticks[4].second, "10");
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> mag(-4, 4), frac(-1, 1);
  for (int i = 0; i < 500; ++i) {
    const double span = std::pow(10.0, mag(rng)), lo = frac(rng) * span;
    s.lo = lo, s.hi = lo + span;
    ticks = nice_ticks(s);
    ASSERT_GE(ticks.size(), 3u) << s.lo << " " << s.hi;
    ASSERT_LE(ticks.size(), 7u) << s.lo << " " << s.hi;
    const double step = ticks[1].first - ticks[0].first;
    for (size_t k = 0; k < ticks.size(); ++k) {
      EXPECT_GE(ticks[k].first, s.lo - 1e-9 * span);
      EXPECT_LE(ticks[k].first, s.hi + 1e-9 * span);
      if (k) {
        EXPECT_NEAR(ticks[k].first - ticks[k - 1].first, step, 1e-9 * span);
      }
      EXPECT_EQ(ticks[k].second.find('-'), std::string::npos) << ticks[k].second;  // no ASCII hyphen
      EXPECT_EQ(starts_with(ticks[k].second, kMinus), ticks[k].first < 0) << ticks[k].second;
    }
    // Distinct labels: the digits suffice for the step.
    for (size_t k = 1; k < ticks.size(); ++k) EXPECT_NE(ticks[k].second, ticks[k - 1].second);
  }
}

TEST(LegendText, PositiveLogTicksShowNothingSignLike) {
  ScaleOptions o;
  o.log = true;
  o.range = std::make_pair(1e-4, 2.0);
  const auto ticks = nice_ticks(make_color_scale({}, o));
  ASSERT_EQ(ticks.size(), 5u);  // 10^-4 .. 1
  EXPECT_EQ(ticks[0].second, "0.0001");
  EXPECT_EQ(ticks[1].second, "0.001");
  EXPECT_EQ(ticks[4].second, "1");
  for (const auto& [v, label] : ticks) {
    EXPECT_GT(v, 0);
    EXPECT_EQ(label.find('-'), std::string::npos);
    EXPECT_EQ(label.find(kMinus), std::string::npos);
  }
  o.range = std::make_pair(0.3, 4.0);  // under one decade: 1, 2 (and 0.5)
  EXPECT_GE(nice_ticks(make_color_scale({}, o)).size(), 3u);
  o.range = std::make_pair(-4.0, 4.0);  // symmetric log: 0 and +-decades down to 10 lin
  o.symmetric = true;
  const auto sym = nice_ticks(make_color_scale({}, o));
  ASSERT_EQ(sym.size(), 5u);
  EXPECT_EQ(sym[0].second, kMinus + "1");
  EXPECT_EQ(sym[2].second, "0");
  EXPECT_EQ(sym[3].second, "0.1");
}

// The items' boxes, and the bar's: no text on the bar.
bool overlaps_bar(const ColorBar& b, const ColorBarItem& it) {
  return it.x < float(b.bar_x1) && it.x + it.w > float(b.bar_x0) && it.y < float(b.bar_bottom + 1) &&
         it.y + it.h > float(b.bar_top);
}

TEST(LegendText, LegendLabelsBesideTheBarWithoutDashes) {
  ScaleOptions o;
  o.range = std::make_pair(-13.06, 13.06);
  const ColorBar bar = color_bar_legend(ColorMap::CoolWarm, make_color_scale({}, o),
                                        curvature_field_title(CurvatureField::Mean));
  ASSERT_EQ(bar.ticks.size(), 5u);
  EXPECT_EQ(bar.ticks.front().second, kMinus + "13.06");
  EXPECT_EQ(bar.ticks.back().second, "13.06");
  const std::vector<std::uint8_t> rgb = rasterize_color_bar(bar);
  auto dark = [&](int x, int y) {
    const std::uint8_t* p = &rgb[3 * (size_t(y) * bar.width + x)];
    return p[0] < 128 && p[1] < 128 && p[2] < 128;
  };
  float label_x = 1e9f;
  int title_lines = 0;
  for (const ColorBarItem& it : bar.items) {
    if (it.kind != ColorBarItem::Kind::Text) continue;
    EXPECT_FALSE(overlaps_bar(bar, it)) << it.text;
    EXPECT_LE(it.x + it.w, float(bar.width)) << it.text;
    if (it.y < float(bar.bar_top) - it.h)
      ++title_lines;
    else
      label_x = std::min(label_x, it.x);
  }
  EXPECT_GE(title_lines, 1);
  ASSERT_GT(label_x, float(bar.bar_x1));
  // Ink: labels right of the bar, the title above it; nothing dark in the gap between the bar
  // (and its 1-pixel frame) and the labels: no tick dash that could read as a minus.
  int label_ink = 0, title_ink = 0, gap_ink = 0;
  for (int y = 0; y < bar.height; ++y)
    for (int x = 0; x < bar.width; ++x) {
      if (!dark(x, y)) continue;
      if (y < bar.bar_top - 1) ++title_ink;
      else if (x >= int(label_x)) ++label_ink;
      else if (x > bar.bar_x1) ++gap_ink;
    }
  EXPECT_GT(title_ink, 100);
  EXPECT_GT(label_ink, 100);
  EXPECT_EQ(gap_ink, 0);
  // The tick marks are lines across the bar: the middle tick's row is black from edge to edge
  // (on coolwarm's light middle); a row between ticks shows the map.
  const int tick = bar.bar_bottom - int(std::lround(0.5 * (bar.bar_bottom - bar.bar_top)));
  for (int x = bar.bar_x0; x < bar.bar_x1; ++x) EXPECT_TRUE(dark(x, tick)) << x;
  const int between = bar.bar_bottom - (bar.bar_bottom - bar.bar_top) * 3 / 8, x = (bar.bar_x0 + bar.bar_x1) / 2;
  const std::uint8_t* c = &rgb[3 * (size_t(between) * bar.width + x)];
  const double t = double(bar.bar_bottom - between) / (bar.bar_bottom - bar.bar_top);
  EXPECT_EQ((std::array<std::uint8_t, 3>{c[0], c[1], c[2]}), color_map_color8(ColorMap::CoolWarm, t));
}

TEST(LegendText, OnImageBarStaysInItsMarginBand) {
  ScaleOptions o;
  o.range = std::make_pair(-16.7, 16.7);
  const ColorScale s = make_color_scale({}, o);
  for (auto [w, h] : {std::pair{320, 320}, std::pair{128, 128}, std::pair{1280, 720}, std::pair{400, 900}}) {
    for (CurvatureField f : kCurvatureFields) {
      const std::string title = curvature_field_title(f);
      const ColorBar bar = color_bar_on_image(w, h, ColorMap::CoolWarm, s, title);
      const int margin = color_bar_margin(w, h, title);
      EXPECT_EQ(bar.margin_x0, w - margin);
      EXPECT_GE(margin, int(0.16 * w) - 1);
      EXPECT_LE(margin, int(0.4 * w) + 1);
      EXPECT_GE(bar.ticks.size(), 3u);
      EXPECT_LE(bar.ticks.size(), 7u);
      for (const ColorBarItem& it : bar.items) {
        EXPECT_GE(it.x, float(bar.margin_x0) - 1.0f) << w << "x" << h << " " << it.text;
        EXPECT_LE(it.x + it.w, float(w) + 0.5f) << w << "x" << h << " " << it.text;
        EXPECT_GE(it.y, 0.0f) << it.text;
        EXPECT_LE(it.y + it.h, float(h)) << it.text;
        if (it.kind == ColorBarItem::Kind::Text) {
          EXPECT_FALSE(overlaps_bar(bar, it)) << it.text;
        }
      }
    }
  }
}

}  // namespace

// Captions fit any tile (the sheet at --tile 96 overlapped its neighbour's caption): the text
// as it is when it fits, smaller down to the floor, then cut at a code point with an ellipsis.
TEST(LegendText, CaptionsFitTheirWidth) {
  const std::string cap = "limit surface, mean curvature H = (k\u2081 + k\u2082)/2";
  const float px = 12;
  const float full = text_width(cap, px);
  EXPECT_EQ(fit_text(cap, px, full + 1).text, cap);
  EXPECT_EQ(fit_text(cap, px, full + 1).px, px);
  const FittedText smaller = fit_text(cap, px, 0.8f * full);
  EXPECT_EQ(smaller.text, cap);
  EXPECT_LT(smaller.px, px);
  EXPECT_LE(text_width(smaller.text, smaller.px), 0.8f * full + 0.5f);
  for (float room : {0.3f * full, 0.15f * full, 20.0f}) {
    const FittedText cut = fit_text(cap, px, room);
    EXPECT_LE(text_width(cut.text, cut.px), room + 0.5f) << room;
    EXPECT_EQ(cut.px, 7.0f);
    EXPECT_NE(cut.text.find("\u2026"), std::string::npos) << cut.text;
    const std::vector<char32_t> cps = decode_utf8(cut.text);
    EXPECT_EQ(std::count(cps.begin(), cps.end(), char32_t(0xFFFD)), 0) << "cut inside a code point";
  }
}
