#include "render/core/text_font.h"

#include <stb/stb_easy_font.h>
#include <stb/stb_truetype.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <stdexcept>

namespace subdiv::render {

std::vector<char32_t> decode_utf8(const std::string& s) {
  std::vector<char32_t> out;
  out.reserve(s.size());
  for (size_t i = 0; i < s.size();) {
    const auto b = static_cast<unsigned char>(s[i]);
    const int extra = b < 0x80 ? 0 : (b >> 5) == 0x6 ? 1 : (b >> 4) == 0xE ? 2 : (b >> 3) == 0x1E ? 3 : -1;
    if (extra < 0 || i + size_t(extra) >= s.size() + size_t(extra == 0)) {  // bad lead byte or truncated
      out.push_back(0xFFFD);
      ++i;
      continue;
    }
    char32_t c = extra == 0 ? b : char32_t(b & (0x3F >> extra));
    bool ok = true;
    for (int k = 1; k <= extra; ++k) {
      const auto n = static_cast<unsigned char>(s[i + size_t(k)]);
      ok = ok && (n >> 6) == 0x2;
      c = (c << 6) | (n & 0x3F);
    }
    out.push_back(ok ? c : char32_t(0xFFFD));
    i += ok ? size_t(extra) + 1 : 1;
  }
  return out;
}

// Where glyphs come from: outlines of a TrueType font, or stb_easy_font's segments.
class GlyphSource {
 public:
  virtual ~GlyphSource() = default;
  virtual int glyph_index(char32_t c) const = 0;  // 0: none of its own (drawn as a stand-in)
  virtual FontMetrics metrics(float px) const = 0;
  virtual float advance(int glyph, float px) const = 0;
  virtual float kern(int left, int right, float px) const = 0;
  // Coverage bitmap w x h of the glyph at px; (x0, y0): its top left relative to the pen on
  // the baseline.
  virtual void rasterize(int glyph, float px, std::vector<std::uint8_t>& bitmap, int& w, int& h, int& x0,
                         int& y0) const = 0;
};

namespace {

class TrueTypeSource final : public GlyphSource {
 public:
  explicit TrueTypeSource(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw std::runtime_error(path + ": cannot read the font file");
    data_.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    static const unsigned char kTags[][4] = {{0, 1, 0, 0}, {'t', 'r', 'u', 'e'}, {'O', 'T', 'T', 'O'}, {'t', 't', 'c', 'f'}};
    bool tagged = false;
    for (const auto& tag : kTags) tagged = tagged || (data_.size() >= 12 && std::memcmp(data_.data(), tag, 4) == 0);
    const int offset = tagged ? stbtt_GetFontOffsetForIndex(data_.data(), 0) : -1;
    if (offset < 0 || !stbtt_InitFont(&info_, data_.data(), offset))
      throw std::runtime_error(path + ": not a TrueType font");
    stbtt_GetFontVMetrics(&info_, &ascent_, &descent_, &line_gap_);
    int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
    cap_ = stbtt_GetCodepointBox(&info_, 'H', &x0, &y0, &x1, &y1) ? y1 : int(0.7 * ascent_);
  }
  int glyph_index(char32_t c) const override { return stbtt_FindGlyphIndex(&info_, int(c)); }
  FontMetrics metrics(float px) const override {
    const float s = scale(px);
    return {float(ascent_) * s, float(-descent_) * s, float(cap_) * s};
  }
  float advance(int glyph, float px) const override {
    int adv = 0, lsb = 0;
    stbtt_GetGlyphHMetrics(&info_, glyph, &adv, &lsb);
    return float(adv) * scale(px);
  }
  float kern(int left, int right, float px) const override {
    return float(stbtt_GetGlyphKernAdvance(&info_, left, right)) * scale(px);
  }
  void rasterize(int glyph, float px, std::vector<std::uint8_t>& bitmap, int& w, int& h, int& x0,
                 int& y0) const override {
    const float s = scale(px);
    int x1 = 0, y1 = 0;
    stbtt_GetGlyphBitmapBox(&info_, glyph, s, s, &x0, &y0, &x1, &y1);
    w = std::max(0, x1 - x0), h = std::max(0, y1 - y0);
    bitmap.assign(size_t(w) * size_t(h), 0);
    if (w > 0 && h > 0) stbtt_MakeGlyphBitmap(&info_, bitmap.data(), w, h, w, s, s, glyph);
  }

 private:
  float scale(float px) const { return stbtt_ScaleForPixelHeight(&info_, px); }
  std::vector<unsigned char> data_;
  stbtt_fontinfo info_{};
  int ascent_ = 0, descent_ = 0, line_gap_ = 0, cap_ = 0;
};

// The ASCII look-alike the segment font draws for a code point (0: none).
char ascii_stand_in(char32_t c) {
  if (c >= 32 && c < 127) return char(c);
  if (c == 0x2212 || c == 0x207B || c == 0x208B || c == 0x2013) return '-';
  if (c == 0x00D7) return 'x';
  if (c == 0x00A0) return ' ';
  if (c == 0x2265) return '>';
  if (c == 0x2264) return '<';
  if (c == 0x00B9) return '1';
  if (c == 0x00B2 || c == 0x00B3) return char('0' + int(c - 0x00B0));
  if (c >= 0x2070 && c <= 0x2079) return char('0' + int(c - 0x2070));
  if (c >= 0x2080 && c <= 0x2089) return char('0' + int(c - 0x2080));
  if (c == 0x03BA) return 'k';
  return 0;
}

// stb_easy_font: glyphs about 7 units high above the baseline in a line of 10 units.
class SegmentSource final : public GlyphSource {
 public:
  int glyph_index(char32_t c) const override { return ascii_stand_in(c); }
  FontMetrics metrics(float px) const override { return {0.85f * px, 0.15f * px, 0.7f * px}; }
  float advance(int glyph, float px) const override {
    char s[2] = {char(glyph ? glyph : '?'), 0};
    return float(stb_easy_font_width(s)) * px / 10.0f;
  }
  float kern(int, int, float) const override { return 0.0f; }
  void rasterize(int glyph, float px, std::vector<std::uint8_t>& bitmap, int& w, int& h, int& x0,
                 int& y0) const override {
    char s[2] = {char(glyph ? glyph : '?'), 0};
    std::vector<char> buffer(64 * 200);
    const int quads = stb_easy_font_print(0, 0, s, nullptr, buffer.data(), int(buffer.size()));
    const float u = px / 10.0f;  // pixels a unit
    w = int(std::ceil(advance(glyph, px))) + 1, h = int(std::ceil(px));
    x0 = 0, y0 = -int(std::lround(0.85f * px));
    bitmap.assign(size_t(w) * size_t(h), 0);
    const float top = 1.5f * u;  // the cell's glyphs start 1.5 units below the line top
    for (int q = 0; q < quads; ++q) {
      float v[10];
      std::memcpy(v, buffer.data() + q * 64, sizeof v);  // vertices 0 and 2: x, y, z, colour
      const int qx0 = int(std::lround(v[0] * u)), qy0 = int(std::lround(v[1] * u + top));
      const int qx1 = int(std::lround(v[8] * u)), qy1 = int(std::lround(v[9] * u + top));
      for (int y = std::max(qy0, 0); y < std::min(std::max(qy1, qy0 + 1), h); ++y)
        for (int x = std::max(qx0, 0); x < std::min(std::max(qx1, qx0 + 1), w); ++x) bitmap[size_t(y) * w + x] = 255;
    }
  }
};

constexpr int kAtlasWidth = 1024;

}  // namespace

TextFont::TextFont(const std::string& path) : TextFont(std::make_unique<TrueTypeSource>(path), path) {}

TextFont::TextFont(std::unique_ptr<GlyphSource> source, std::string name)
    : source_(std::move(source)), name_(std::move(name)) {
  atlas_.width = kAtlasWidth;
  reserve_atlas_rows(128);
}

TextFont::~TextFont() = default;

std::unique_ptr<TextFont> TextFont::segment_font() {
  return std::unique_ptr<TextFont>(new TextFont(std::make_unique<SegmentSource>(), "stb_easy_font"));
}

bool TextFont::is_truetype() const { return dynamic_cast<const TrueTypeSource*>(source_.get()) != nullptr; }

bool TextFont::has_glyph(char32_t c) const {
  return is_truetype() ? source_->glyph_index(c) != 0 : c >= 32 && c < 127;  // the fallback's look-alikes aside
}

FontMetrics TextFont::metrics(float px) const { return source_->metrics(px); }

void TextFont::reserve_atlas_rows(int rows) {
  if (rows <= atlas_.height) return;
  int h = std::max(atlas_.height, 128);
  while (h < rows) h *= 2;
  atlas_.coverage.resize(size_t(atlas_.width) * size_t(h), 0);  // rows are appended below
  atlas_.height = h;
  ++atlas_.version;
}

const TextFont::CachedGlyph& TextFont::glyph(int index, int size_key) {
  const std::uint64_t key = (std::uint64_t(std::uint32_t(index)) << 32) | std::uint32_t(size_key);
  auto found = cache_.find(key);
  if (found != cache_.end()) return found->second;
  CachedGlyph g;
  std::vector<std::uint8_t> bitmap;
  source_->rasterize(index, float(size_key) / 4.0f, bitmap, g.w, g.h, g.x0, g.y0);
  if (g.w > atlas_.width - 2) g.w = 0;  // cannot be drawn at this size
  if (g.w > 0 && g.h > 0) {
    if (shelf_x_ + g.w + 1 > atlas_.width) shelf_y_ += shelf_h_ + 1, shelf_x_ = 0, shelf_h_ = 0;
    reserve_atlas_rows(shelf_y_ + g.h + 1);
    g.atlas_x = shelf_x_ + 1, g.atlas_y = shelf_y_ + 1;
    for (int y = 0; y < g.h; ++y)
      std::copy_n(&bitmap[size_t(y) * size_t(g.w)], g.w,
                  &atlas_.coverage[size_t(g.atlas_y + y) * size_t(atlas_.width) + size_t(g.atlas_x)]);
    shelf_x_ += g.w + 1, shelf_h_ = std::max(shelf_h_, g.h + 1);
    ++atlas_.version;
  } else {
    g.w = g.h = 0;
  }
  return cache_.emplace(key, g).first->second;
}

// Walks `text` from pen position x, adding quads to *out when given; returns the end of the pen.
float TextFont::advance_layout(const std::vector<char32_t>& text, float x, float px, std::vector<GlyphQuad>* out,
                               float baseline) {
  const int size_key = std::max(1, int(std::lround(px * 4.0f)));
  const float size = float(size_key) / 4.0f;
  const int fallback = source_->glyph_index(0xFFFD) ? source_->glyph_index(0xFFFD) : source_->glyph_index('?');
  float pen = x;
  int previous = -1;
  for (char32_t c : text) {
    if (c == '\n' || c == '\r') continue;
    int index = source_->glyph_index(c);
    if (index == 0 && c != ' ') index = fallback;
    if (previous >= 0) pen += source_->kern(previous, index, size);
    if (out) {
      const CachedGlyph& g = glyph(index, size_key);
      if (g.w > 0)
        out->push_back({int(std::lround(pen)) + g.x0, int(std::lround(baseline)) + g.y0, g.w, g.h, g.atlas_x,
                        g.atlas_y});
    }
    pen += source_->advance(index, size);
    previous = index;
  }
  return pen;
}

float TextFont::width(const std::string& text, float px) {
  std::lock_guard<std::mutex> lock(mutex_);
  return advance_layout(decode_utf8(text), 0.0f, px, nullptr, 0.0f);
}

std::vector<GlyphQuad> TextFont::layout(const std::string& text, float x, float y, float px) {
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<GlyphQuad> quads;
  advance_layout(decode_utf8(text), x, px, &quads, y + metrics(px).ascent);
  return quads;
}

void TextFont::blend(std::vector<std::uint8_t>& rgb, int width, int height, const std::string& text, float x, float y,
                     float px, const std::array<float, 4>& rgba) {
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<GlyphQuad> quads;
  advance_layout(decode_utf8(text), x, px, &quads, y + metrics(px).ascent);
  float ink[3];
  for (int k = 0; k < 3; ++k) ink[k] = std::clamp(rgba[size_t(k)], 0.0f, 1.0f) * 255.0f;
  for (const GlyphQuad& q : quads)
    for (int j = std::max(0, -q.y); j < q.h && q.y + j < height; ++j)
      for (int i = std::max(0, -q.x); i < q.w && q.x + i < width; ++i) {
        const std::uint8_t c = atlas_.coverage[size_t(q.atlas_y + j) * size_t(atlas_.width) + size_t(q.atlas_x + i)];
        if (!c) continue;
        const float a = rgba[3] * float(c) / 255.0f;
        std::uint8_t* p = &rgb[3 * (size_t(q.y + j) * size_t(width) + size_t(q.x + i))];
        for (int k = 0; k < 3; ++k) p[k] = static_cast<std::uint8_t>(std::lround(a * ink[k] + (1.0f - a) * p[k]));
      }
}

TextFont& label_font() {
  static const std::unique_ptr<TextFont> font = [] {
    const char* env = std::getenv("SUBDIV_FONT");
    const std::string path = env && *env ? env : kDefaultFontPath;
    try {
      return std::make_unique<TextFont>(path);
    } catch (const std::runtime_error& e) {
      std::fprintf(stderr,
                   "warning: %s (install fonts-dejavu-core or set SUBDIV_FONT); labels use stb_easy_font's segment "
                   "glyphs\n",
                   e.what());
      return TextFont::segment_font();
    }
  }();
  return *font;
}

float text_width(const std::string& text, float px) { return label_font().width(text, px); }

FittedText fit_text(const std::string& text, float px, float max_width, float min_px) {
  const float w = text_width(text, px);
  if (w <= max_width || text.empty()) return {text, px};
  const float smaller = std::max(min_px, std::min(px, px * max_width / w));
  if (text_width(text, smaller) <= max_width) return {text, smaller};
  // Cut whole code points (UTF-8 continuation bytes are 10xxxxxx) until it fits with the ellipsis.
  std::string cut = text;
  while (!cut.empty()) {
    do cut.pop_back();
    while (!cut.empty() && (static_cast<unsigned char>(cut.back()) & 0xC0) == 0x80);
    while (!cut.empty() && (cut.back() == ' ' || cut.back() == ',')) cut.pop_back();
    if (text_width(cut + "\u2026", smaller) <= max_width) return {cut + "\u2026", smaller};
  }
  return {"", smaller};
}

void blend_text(std::vector<std::uint8_t>& rgb, int width, int height, const std::string& text, float x, float y,
                float px, const std::array<float, 4>& rgba) {
  label_font().blend(rgb, width, height, text, x, y, px, rgba);
}

}  // namespace subdiv::render
