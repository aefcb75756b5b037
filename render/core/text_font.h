// text_font: the typeface of legends and labels, without GL. A TrueType font (stb_truetype,
// linked from libstb; by default DejaVu Sans from Debian's fonts-dejavu-core) is measured and
// its glyphs rasterised on demand into one 8-bit coverage atlas, shared by every size: the CPU
// legend writer blends glyphs from it into RGB images (blend_text), the GL overlay uploads it
// as a texture and draws one textured quad a glyph (render/gl/overlay.h). Text is UTF-8; the
// legends use U+2212 MINUS SIGN, superscript digits and subscripts, which DejaVu Sans has.
//
// Sizes are pixel heights: `px` is the height from the font's ascender to its descender line
// (stbtt_ScaleForPixelHeight), which is also the height of one line; a digit's ink is about
// 0.63 px high. Glyph quads are placed on whole pixels, so the CPU and GL paths set the same
// pixels.
//
// When no TrueType font can be read (fonts-dejavu-core missing, or $SUBDIV_FONT naming a bad
// file), label_font() warns once on stderr and falls back to stb_easy_font's segment glyphs
// (ASCII only: U+2212 and superscripts are drawn with their ASCII look-alikes), so that the
// viewer and `subdiv curvature` keep working.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <unordered_map>
#include <vector>

namespace subdiv::render {

//! The default font file; $SUBDIV_FONT replaces it.
inline constexpr const char* kDefaultFontPath = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";

//! \brief Unicode code points of UTF-8 text; an invalid or truncated sequence gives U+FFFD.
std::vector<char32_t> decode_utf8(const std::string& text);

//! Vertical metrics at a pixel size, in pixels: baseline at `ascent` below the line's top.
struct FontMetrics {
  float ascent = 0;      //!< line top to baseline
  float descent = 0;     //!< baseline to line bottom (positive)
  float cap_height = 0;  //!< height of the ink of 'H' (and about that of the digits)
};

//! One glyph of laid-out text: a w x h box of the atlas at (atlas_x, atlas_y) to be drawn with
//! its top left at pixel (x, y) of the canvas, coverage as the alpha.
struct GlyphQuad {
  int x = 0, y = 0, w = 0, h = 0;
  int atlas_x = 0, atlas_y = 0;
};

//! The glyph atlas: width * height coverage bytes, row 0 at the top. `version` grows whenever
//! glyphs are added (a texture copy of it is stale when its version differs).
struct GlyphAtlas {
  int width = 0, height = 0;
  std::vector<std::uint8_t> coverage;
  unsigned version = 0;
};

class GlyphSource;  // text_font.cpp: TrueType or segment glyphs

//! A font with its glyph cache. Layout and measuring lock an internal mutex; the atlas
//! returned by atlas() must not be read while another thread lays out text.
class TextFont {
 public:
  //! \brief The TrueType font in `path` (the first font of a collection).
  //! \throw std::runtime_error "PATH: cannot read the font file" or "PATH: not a TrueType font"
  explicit TextFont(const std::string& path);
  //! \brief stb_easy_font's segment glyphs (no file; ASCII, look-alikes for the rest).
  static std::unique_ptr<TextFont> segment_font();
  ~TextFont();
  TextFont(const TextFont&) = delete;
  TextFont& operator=(const TextFont&) = delete;

  //! \brief True for a TrueType font, false for the segment fallback.
  bool is_truetype() const;
  //! \brief What was loaded: the font file, or "stb_easy_font".
  const std::string& name() const { return name_; }
  //! \brief True when the font has a glyph of its own for `c` (the fallback: ASCII only).
  bool has_glyph(char32_t c) const;

  //! \brief Ascent, descent and cap height at pixel size px.
  FontMetrics metrics(float px) const;
  //! \brief Advance width in pixels of `text` at size px (kerning included), as layout places it.
  float width(const std::string& text, float px);
  //! \brief The glyphs of `text` with the line's top left at (x, y), size px; adds missing
  //! glyphs to the atlas. Spaces and glyphs without ink give no quad.
  std::vector<GlyphQuad> layout(const std::string& text, float x, float y, float px);
  //! \brief The atlas the quads of layout() point into.
  const GlyphAtlas& atlas() const { return atlas_; }
  //! \brief Lays out `text` as layout() does and blends it into an RGB image (see blend_text).
  void blend(std::vector<std::uint8_t>& rgb, int width, int height, const std::string& text, float x, float y, float px,
             const std::array<float, 4>& rgba);

 private:
  explicit TextFont(std::unique_ptr<GlyphSource> source, std::string name);
  struct CachedGlyph {
    int atlas_x = 0, atlas_y = 0, w = 0, h = 0;  // box in the atlas (w = 0: no ink)
    int x0 = 0, y0 = 0;                          // box offset from the pen on the baseline
  };
  const CachedGlyph& glyph(int index, int size_key);
  void reserve_atlas_rows(int rows);
  float advance_layout(const std::vector<char32_t>& text, float x, float px, std::vector<GlyphQuad>* out,
                       float baseline);

  std::unique_ptr<GlyphSource> source_;
  std::string name_;
  GlyphAtlas atlas_;
  int shelf_x_ = 0, shelf_y_ = 0, shelf_h_ = 0;  // shelf packing of the atlas
  std::unordered_map<std::uint64_t, CachedGlyph> cache_;
  std::mutex mutex_;
};

//! \brief The font of legends, labels and captions: $SUBDIV_FONT if set, else kDefaultFontPath,
//! loaded once. If it cannot be read: one warning on stderr, then stb_easy_font's glyphs.
TextFont& label_font();

//! \brief Width in pixels of `text` at size px in label_font().
float text_width(const std::string& text, float px);
//! \brief Height of a line at size px (the size itself).
inline float text_height(float px) { return px; }

//! \brief A one-line label that fits `max_width` pixels: `text` at size `px`, else at a smaller
//! size down to `min_px`, else cut at a code point and ended with an ellipsis (U+2026) at min_px.
struct FittedText {
  std::string text;
  float px = 0;
};
FittedText fit_text(const std::string& text, float px, float max_width, float min_px = 7.0f);

//! \brief Blends `text` (label_font(), line top left at (x, y), size px) into an RGB image of
//! width x height (3 bytes a pixel, row 0 at the top) in colour rgba (sRGB, opacity), each
//! pixel by its glyph coverage; clipped to the image.
void blend_text(std::vector<std::uint8_t>& rgb, int width, int height, const std::string& text, float x, float y,
                float px, const std::array<float, 4>& rgba);

}  // namespace subdiv::render
