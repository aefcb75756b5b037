// overlay: 2D shapes and text drawn over the finished (tone-mapped) image, in pixels with
// the origin at the top left. Text comes from stb_easy_font (a 7-segment-style vector font
// that needs no font file). Colours are display (sRGB) values.
#pragma once

#include "render/core/color_bar.h"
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
  // `scale` multiplies stb_easy_font's size (about 6 x 7 pixels a glyph at scale 1).
  void text(float x, float y, const std::string& s, float scale, const glm::vec4& color);
  static float text_width(const std::string& s, float scale) { return render::text_width(s, scale); }
  static float text_height(float scale) { return render::text_height(scale); }
  // A colour bar's items (render/core/color_bar.h), in their order.
  void draw(const ColorBar& bar);

  // Draws everything queued into the bound framebuffer of the given size, then clears the queue.
  void flush(int width, int height);
  bool empty() const { return vertices_.empty(); }

 private:
  struct Vertex {
    float x, y;
    glm::vec4 color;
  };
  std::vector<Vertex> vertices_;
  ShaderProgram program_;
  unsigned vao_ = 0, vbo_ = 0;
};

}  // namespace subdiv::render
