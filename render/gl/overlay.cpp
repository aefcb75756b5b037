#include "render/gl/overlay.h"

#include <epoxy/gl.h>

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wunused-function"
#include <stb_easy_font.h>
#pragma GCC diagnostic pop

namespace subdiv::render {

static const char* kVertex = R"(
layout(location = 0) in vec2 a_pos;
layout(location = 1) in vec4 a_color;
uniform vec2 u_size;
out vec4 v_color;
void main() {
  v_color = a_color;
  gl_Position = vec4(a_pos.x / u_size.x * 2.0 - 1.0, 1.0 - a_pos.y / u_size.y * 2.0, 0.0, 1.0);
}
)";
static const char* kFragment = R"(
in vec4 v_color;
out vec4 frag_color;
void main() { frag_color = v_color; }
)";

Overlay::Overlay() : program_("overlay", kVertex, kFragment) {
  glCreateVertexArrays(1, &vao_);
  glCreateBuffers(1, &vbo_);
}

Overlay::~Overlay() {
  glDeleteVertexArrays(1, &vao_);
  glDeleteBuffers(1, &vbo_);
}

void Overlay::rect(float x, float y, float w, float h, const glm::vec4& c) {
  Vertex a{x, y, c}, b{x + w, y, c}, d{x + w, y + h, c}, e{x, y + h, c};
  vertices_.insert(vertices_.end(), {a, b, d, a, d, e});
}

void Overlay::draw(const ColorBar& bar) {
  for (const ColorBarItem& it : bar.items) {
    const glm::vec4 c(it.rgba[0], it.rgba[1], it.rgba[2], it.rgba[3]);
    if (it.kind == ColorBarItem::Kind::Text)
      text(it.x, it.y, it.text, it.scale, c);
    else
      rect(it.x, it.y, it.w, it.h, c);
  }
}

void Overlay::text(float x, float y, const std::string& s, float scale, const glm::vec4& color) {
  struct EasyVertex {
    float x, y, z;
    unsigned char c[4];
  };
  std::vector<EasyVertex> buf(s.size() * 70 * 4 + 64);  // generous: at most ~70 quads a glyph
  std::string copy = s;
  unsigned char col[4] = {255, 255, 255, 255};
  int quads = stb_easy_font_print(0, 0, copy.data(), col, buf.data(), int(buf.size() * sizeof(EasyVertex)));
  for (int q = 0; q < quads; ++q) {
    Vertex v[4];
    for (int k = 0; k < 4; ++k)
      v[k] = {x + buf[size_t(q * 4 + k)].x * scale, y + buf[size_t(q * 4 + k)].y * scale, color};
    vertices_.insert(vertices_.end(), {v[0], v[1], v[2], v[0], v[2], v[3]});
  }
}

void Overlay::flush(int width, int height) {
  if (vertices_.empty()) return;
  glNamedBufferData(vbo_, GLsizeiptr(vertices_.size() * sizeof(Vertex)), vertices_.data(), GL_STREAM_DRAW);
  glVertexArrayVertexBuffer(vao_, 0, vbo_, 0, sizeof(Vertex));
  glEnableVertexArrayAttrib(vao_, 0);
  glVertexArrayAttribFormat(vao_, 0, 2, GL_FLOAT, GL_FALSE, 0);
  glVertexArrayAttribBinding(vao_, 0, 0);
  glEnableVertexArrayAttrib(vao_, 1);
  glVertexArrayAttribFormat(vao_, 1, 4, GL_FLOAT, GL_FALSE, offsetof(Vertex, color));
  glVertexArrayAttribBinding(vao_, 1, 0);
  glDisable(GL_DEPTH_TEST);
  glEnable(GL_BLEND);
  glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
  program_.use();
  program_.set("u_size", glm::vec2(float(width), float(height)));
  glBindVertexArray(vao_);
  glDrawArrays(GL_TRIANGLES, 0, GLsizei(vertices_.size()));
  glBindVertexArray(0);
  glDisable(GL_BLEND);
  vertices_.clear();
}

}  // namespace subdiv::render
