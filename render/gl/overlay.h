// overlay: 2D shapes and text drawn over the finished (tone-mapped) image, in pixels with
// the origin at the top left. Text is set in label_font() (render/core/text_font.h, DejaVu
// Sans through stb_truetype): its glyph atlas is uploaded as an 8-bit texture (again whenever
// glyphs were added) and each glyph drawn as a textured quad on whole pixels, the same pixels
// the CPU legend writer sets. Rectangles and glyphs go into one batch, drawn in the order they
// were queued. Colours are display (sRGB) values.
#pragma once

#include "render/core/color_bar.h"
#include "render/core/text_font.h"
#include "render/gl/shader_program.h"

#include <glm/glm.hpp>

#include <string>
#include <vector>

namespace subdiv::render {

class Overlay {
 public:
  Overlay();
  ~Overlay();
  Overlay(const Overlay&) = delete;
  Overlay& operator=(const Overlay&) = delete;

  void rect(float x, float y, float w, float h, const glm::vec4& color);
  //! \brief UTF-8 text with its line's top left at (x, y), `px` the font's pixel size (line height).
  void text(float x, float y, const std::string& s, float px, const glm::vec4& color);
  static float text_width(const std::string& s, float px) { return render::text_width(s, px); }
  static float text_height(float px) { return render::text_height(px); }
  //! \brief A colour bar's items (render/core/color_bar.h), in their order.
  void draw(const ColorBar& bar);

  //! \brief Draws everything queued into the bound framebuffer of the given size, then clears the queue.
  void flush(int width, int height);
  bool empty() const { return vertices_.empty(); }

 private:
  struct Vertex {
    float x, y;
    float u, v;  // atlas texel coordinates; u < 0: a plain rectangle
    glm::vec4 color;
  };
  void upload_atlas();
  std::vector<Vertex> vertices_;
  ShaderProgram program_;
  unsigned vao_ = 0, vbo_ = 0;
  unsigned atlas_tex_ = 0;
  int atlas_w_ = 0, atlas_h_ = 0;
  unsigned atlas_version_ = ~0u;
};

}  // namespace subdiv::render
