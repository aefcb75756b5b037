#include "render/core/color_bar.h"

#include "mesh/atomic_file.h"
#include "render/core/text_font.h"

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

ColorBarItem text(float x, float y, const std::string& s, float px, const std::array<float, 4>& rgba) {
  ColorBarItem it;
  it.kind = ColorBarItem::Kind::Text;
  it.x = x, it.y = y, it.text = s, it.size = px, it.rgba = rgba;
  it.w = text_width(s, px), it.h = text_height(px);
  return it;
}

std::array<float, 4> opaque(const std::array<float, 3>& c) { return {c[0], c[1], c[2], 1.0f}; }

// A tick mark's colour: black over light bar colours, white over dark ones.
std::array<float, 4> contrast(const std::array<float, 3>& c) {
  const float luma = 0.2126f * c[0] + 0.7152f * c[1] + 0.0722f * c[2];
  return luma > 0.45f ? std::array<float, 4>{0.05f, 0.05f, 0.05f, 1} : std::array<float, 4>{1, 1, 1, 1};
}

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

std::vector<std::string> split_words(const std::string& s) {
  std::vector<std::string> words;
  size_t start = 0;
  while (start <= s.size()) {
    const size_t end = std::min(s.find(' ', start), s.size());
    if (end > start) words.push_back(s.substr(start, end - start));
    start = end + 1;
  }
  return words;
}

// Greedy line breaking at ASCII spaces; a word wider than max_w gets a line of its own.
std::vector<std::string> wrap_text(const std::string& s, float max_w, float px) {
  std::vector<std::string> lines;
  for (const std::string& w : split_words(s)) {
    if (!lines.empty() && text_width(lines.back() + " " + w, px) <= max_w)
      lines.back() += " " + w;
    else
      lines.push_back(w);
  }
  return lines;
}

float widest_word(const std::string& s, float px) {
  float w = 0;
  for (const std::string& word : split_words(s)) w = std::max(w, text_width(word, px));
  return w;
}

// The label's line top for a number centred on pixel row y (the digits' ink centre at y).
float label_top(float y, float px) {
  const FontMetrics m = label_font().metrics(px);
  return y - (m.ascent - 0.5f * m.cap_height);
}

std::string superscript(const std::string& digits) {
  static const char* kSup[] = {"⁰", "¹", "²", "³", "⁴", "⁵", "⁶", "⁷", "⁸", "⁹"};
  std::string out;
  for (char c : digits) {
    if (c == '-') out += "⁻";
    if (c >= '0' && c <= '9') out += kSup[c - '0'];
  }
  return out;
}

std::string with_minus_signs(const std::string& s) {
  std::string out;
  for (char c : s) out += c == '-' ? std::string("−") : std::string(1, c);
  return out;
}

// Tick marks: thin lines across the bar, black or white against its colour, so that no dash
// stands beside a label to be read as a minus. None on the bar's end rows: the end marks those.
void push_tick_mark(ColorBar& b, ColorMap map, double t, float y, float thickness) {
  const float y0 = std::round(y - 0.5f * (thickness - 1.0f));
  if (y0 <= float(b.bar_top) || y0 + thickness > float(b.bar_bottom)) return;
  b.items.push_back(rect(float(b.bar_x0), y0, float(b.bar_x1 - b.bar_x0), thickness, contrast(color_map_color(map, t))));
}

}  // namespace

std::string color_bar_label(double value) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", value);
  return buf;
}

std::string display_number(double value, int significant) {
  if (value == 0.0) return "0";  // also -0
  // Whole numbers below 10^5 in full ("30", not "3×10¹"): at least their integer digits.
  const int integer_digits = int(std::floor(std::log10(std::abs(value)))) + 1;
  if (integer_digits >= 1 && integer_digits <= 5) significant = std::max(significant, integer_digits);
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.*g", std::clamp(significant, 1, 17), value);
  std::string s = buf;
  const size_t e = s.find('e');
  if (e == std::string::npos) return with_minus_signs(s);
  std::string mantissa = s.substr(0, e), exponent = s.substr(e + 1);
  const bool negative_exponent = exponent[0] == '-';
  exponent.erase(0, exponent.find_first_not_of("+-0"));  // "+04" -> "4", "-05" -> "5"
  const std::string power = "10" + superscript((negative_exponent ? "-" : "") + (exponent.empty() ? "0" : exponent));
  if (mantissa == "1") return power;
  if (mantissa == "-1") return "−" + power;
  return with_minus_signs(mantissa) + "×" + power;
}

namespace {

std::vector<std::pair<double, std::string>> linear_ticks(double lo, double hi, int max_ticks) {
  const double span = hi - lo;
  const int e0 = int(std::floor(std::log10(span)));
  for (int e = e0 - 3; e <= e0 + 1; ++e)
    for (double m : {1.0, 2.0, 2.5, 5.0}) {
      const double step = m * std::pow(10.0, e);
      const double k0 = std::ceil(lo / step - 1e-9), k1 = std::floor(hi / step + 1e-9);
      if (k1 - k0 + 1 > max_ticks) continue;
      const int step_digits = int(std::floor(std::log10(step))) - (m == 2.5 ? 1 : 0);
      std::vector<std::pair<double, std::string>> out;
      for (double k = k0; k <= k1; ++k) {
        const double v = k * step;
        const int digits = v == 0 ? 1 : int(std::floor(std::log10(std::abs(v)))) - step_digits + 1;
        out.emplace_back(v, display_number(v, std::clamp(digits, 1, 6)));
      }
      return out;
    }
  return {{lo, display_number(lo, 3)}, {hi, display_number(hi, 3)}};
}

// Powers of ten in [lo, hi] (lo > 0), with 2 and 5 times them when fewer than 3; thinned to
// every n-th decade when more than max_ticks.
std::vector<std::pair<double, std::string>> log_ticks(double lo, double hi, int max_ticks) {
  std::vector<double> v;
  for (int d = int(std::floor(std::log10(lo))); d <= int(std::ceil(std::log10(hi))); ++d) v.push_back(std::pow(10.0, d));
  auto inside = [&](double x) { return x >= lo * (1 - 1e-9) && x <= hi * (1 + 1e-9); };
  std::vector<double> decades;
  for (double x : v)
    if (inside(x)) decades.push_back(x);
  std::vector<double> picked = decades;
  if (decades.size() < 3) {
    picked.clear();
    for (double x : v)
      for (double m : {1.0, 2.0, 5.0})
        if (inside(m * x)) picked.push_back(m * x);
  } else if (int(decades.size()) > max_ticks) {
    const size_t every = (decades.size() + size_t(max_ticks) - 1) / size_t(max_ticks);
    picked.clear();
    for (size_t i = 0; i < decades.size(); i += every) picked.push_back(decades[i]);
  }
  if (picked.size() < 2 || int(picked.size()) > max_ticks) return linear_ticks(lo, hi, max_ticks);
  std::vector<std::pair<double, std::string>> out;
  for (double x : picked) out.emplace_back(x, display_number(x, 1));
  return out;
}

// Symmetric log: 0 and +-10^d from the largest decade down, while 10^d >= 10 lin (closer to
// zero the decades crowd together), at most (max_ticks - 1) / 2 on a side.
std::vector<std::pair<double, std::string>> symlog_ticks(const ColorScale& s, int max_ticks) {
  std::vector<std::pair<double, std::string>> out;
  if (s.lo <= 0 && s.hi >= 0) out.emplace_back(0.0, "0");
  const int per_side = std::max(1, (max_ticks - 1) / 2);
  for (int sign : {-1, 1}) {
    const double end = sign > 0 ? s.hi : -s.lo;
    if (end <= 0) continue;
    int n = 0;
    for (int d = int(std::floor(std::log10(end))); n < per_side && std::pow(10.0, d) >= 10.0 * s.lin; --d, ++n) {
      const double v = sign * std::pow(10.0, d);
      out.emplace_back(v, display_number(v, 1));
    }
  }
  std::sort(out.begin(), out.end());
  if (out.size() < 3) return linear_ticks(s.lo, s.hi, max_ticks);
  return out;
}

}  // namespace

std::vector<std::pair<double, std::string>> nice_ticks(const ColorScale& scale) {
  constexpr int kMaxTicks = 7;
  if (!(scale.hi > scale.lo)) return {{scale.lo, display_number(scale.lo, 3)}};
  if (!scale.log) return linear_ticks(scale.lo, scale.hi, kMaxTicks);
  if (scale.lin > 0) return symlog_ticks(scale, kMaxTicks);
  return log_ticks(scale.lo, scale.hi, kMaxTicks);
}

float label_text_size(int width, int height) {
  return std::clamp(std::round(float(std::min(width, height)) / 32.0f), 7.0f, 20.0f);
}

namespace {
// The on-image band's pieces at label size px: padding, bar width, gap to the labels.
struct BandMetrics {
  float pad, bar_w, gap;
};
BandMetrics band_metrics(float px) {
  return {std::round(0.6f * px), std::max(6.0f, std::round(1.2f * px)), std::max(3.0f, std::round(0.6f * px))};
}
}  // namespace

int color_bar_margin(int width, int height, const std::string& title) {
  const float px = label_text_size(width, height);
  const BandMetrics m = band_metrics(px);
  const float labels = m.pad + m.bar_w + m.gap + text_width("−0.000", px) + m.pad;
  const float words = widest_word(title, px) + 2.0f * m.pad;
  const float want = std::max({0.16f * float(width), labels, words});
  return int(std::lround(std::min(want, 0.4f * float(width))));
}

ColorBar color_bar_legend(ColorMap map, const ColorScale& scale, const std::string& title) {
  ColorBar b;
  constexpr float kPx = 18;  // labels and title
  const int bar_h = 256, bar_w = 32, margin = 12, gap = 10;
  for (int i = 0; i <= 4; ++i) {
    const double v = unit_to_scale(scale, i / 4.0);
    b.ticks.emplace_back(v, display_number(v, 4));
  }
  float label_w = 0;
  for (auto& t : b.ticks) label_w = std::max(label_w, text_width(t.second, kPx));
  const float block_w = float(bar_w + gap) + label_w;
  const std::vector<std::string> lines = wrap_text(title, std::max(block_w, 300.0f), kPx);
  float title_w = 0;
  for (const std::string& l : lines) title_w = std::max(title_w, text_width(l, kPx));
  b.bar_x0 = margin;
  b.bar_x1 = margin + bar_w;
  b.bar_top = margin + int(std::ceil(float(lines.size()) * kPx + 0.75f * kPx));
  b.bar_bottom = b.bar_top + bar_h - 1;
  b.width = int(std::ceil(std::max(float(margin) + block_w, title_w) + float(margin)));
  b.height = b.bar_bottom + 1 + int(std::ceil(0.6f * kPx)) + margin;
  for (size_t i = 0; i < lines.size(); ++i) b.items.push_back(text(float(margin), float(margin) + float(i) * kPx, lines[i], kPx, kInk));
  const std::array<float, 4> frame{0.35f, 0.35f, 0.35f, 1};
  b.items.push_back(rect(float(b.bar_x0 - 1), float(b.bar_top - 1), float(bar_w + 2), float(bar_h + 2), frame));
  for (int y = b.bar_top; y <= b.bar_bottom; ++y) {
    const double t = double(b.bar_bottom - y) / double(b.bar_bottom - b.bar_top);
    b.items.push_back(rect(float(b.bar_x0), float(y), float(bar_w), 1, opaque(color_map_color(map, t))));
  }
  for (int i = 0; i <= 4; ++i) {
    const int y = b.bar_bottom - int(std::lround(i / 4.0 * (b.bar_bottom - b.bar_top)));
    push_tick_mark(b, map, i / 4.0, float(y), 1.0f);
    b.items.push_back(text(float(b.bar_x1 + gap), label_top(float(y), kPx), b.ticks[size_t(i)].second, kPx, kInk));
  }
  return b;
}

ColorBar color_bar_on_image(int width, int height, ColorMap map, const ColorScale& scale, const std::string& title) {
  ColorBar b;
  b.width = width, b.height = height;
  const float px = label_text_size(width, height);
  const BandMetrics m = band_metrics(px);
  b.margin_x0 = width - color_bar_margin(width, height, title);
  const float band_w = float(width - b.margin_x0), x = float(b.margin_x0) + m.pad;
  // The title: wrapped to the band, smaller when its longest word is wider than the band.
  const float room = band_w - 2.0f * m.pad;
  const float title_px = std::max(5.0f, std::min(px, std::floor(px * room / std::max(widest_word(title, px), 1.0f))));
  const std::vector<std::string> lines = wrap_text(title, room, title_px);
  const float title_h = float(lines.size()) * title_px, gap_below_title = 0.9f * px;
  const float bar_h = std::floor(std::min(0.5f * float(height), float(height) - title_h - gap_below_title - 2.0f * px));
  const float top = std::max(m.pad, std::floor(0.5f * (float(height) - title_h - gap_below_title - bar_h)));
  for (size_t i = 0; i < lines.size(); ++i)
    b.items.push_back(text(x, top + float(i) * title_px, lines[i], title_px, {0.05f, 0.05f, 0.05f, 1}));
  b.bar_x0 = int(x), b.bar_x1 = int(x + m.bar_w);
  b.bar_top = int(top + title_h + gap_below_title), b.bar_bottom = b.bar_top + int(bar_h) - 1;
  const float bh = float(b.bar_bottom - b.bar_top + 1);
  b.items.push_back(rect(float(b.bar_x0 - 1), float(b.bar_top - 1), m.bar_w + 2, bh + 2, {0.15f, 0.15f, 0.15f, 1}));
  const int slices = std::max(2, int(bh));
  for (int i = 0; i < slices; ++i) {
    const float t = 1.0f - (float(i) + 0.5f) / float(slices);  // top = hi
    b.items.push_back(rect(float(b.bar_x0), float(b.bar_top) + bh * float(i) / float(slices), m.bar_w,
                           bh / float(slices) + 0.5f, opaque(color_map_color(map, t))));
  }
  const float thickness = std::max(1.0f, std::round(px / 10.0f));
  for (const auto& [value, label] : nice_ticks(scale)) {
    const double t = scale_to_unit(scale, value);
    const float y = float(b.bar_bottom) - float(t) * (bh - 1.0f);
    push_tick_mark(b, map, t, y, thickness);
    b.items.push_back(text(float(b.bar_x1) + m.gap, label_top(y, px), label, px, {0.05f, 0.05f, 0.05f, 1}));
    b.ticks.emplace_back(value, label);
  }
  return b;
}

std::vector<std::uint8_t> rasterize_color_bar(const ColorBar& b) {
  std::vector<std::uint8_t> rgb(size_t(b.width) * b.height * 3, 255);
  for (const ColorBarItem& it : b.items) {
    if (it.kind == ColorBarItem::Kind::Text) {
      blend_text(rgb, b.width, b.height, it.text, it.x, it.y, it.size, it.rgba);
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
