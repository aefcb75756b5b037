#include "render/gl/overlay.h"

#include <epoxy/gl.h>

#include <cstddef>

namespace subdiv::render {

static const char* kVertex = R"(
layout(location = 0) in vec2 a_pos;
layout(location = 1) in vec2 a_uv;
layout(location = 2) in vec4 a_color;
uniform vec2 u_size;
out vec2 v_uv;
out vec4 v_color;
void main() {
  v_uv = a_uv;
  v_color = a_color;
  gl_Position = vec4(a_pos.x / u_size.x * 2.0 - 1.0, 1.0 - a_pos.y / u_size.y * 2.0, 0.0, 1.0);
}
)";
// Glyph quads sit on whole pixels with one texel a pixel: texelFetch reads the texel the
// pixel covers. Rectangles carry u < 0 and full coverage.
static const char* kFragment = R"(
in vec2 v_uv;
in vec4 v_color;
uniform sampler2D u_atlas;
out vec4 frag_color;
void main() {
  float coverage = v_uv.x < 0.0 ? 1.0 : texelFetch(u_atlas, ivec2(floor(v_uv)), 0).r;
  frag_color = vec4(v_color.rgb, v_color.a * coverage);
}
)";

// The overlay's texture unit: above those the renderer's shading uses.
constexpr GLuint kAtlasUnit = 15;

Overlay::Overlay() : program_("overlay", kVertex, kFragment) {
  glCreateVertexArrays(1, &vao_);
  glCreateBuffers(1, &vbo_);
}

Overlay::~Overlay() {
  glDeleteVertexArrays(1, &vao_);
  glDeleteBuffers(1, &vbo_);
  if (atlas_tex_) glDeleteTextures(1, &atlas_tex_);
}

void Overlay::rect(float x, float y, float w, float h, const glm::vec4& c) {
  Vertex a{x, y, -1, -1, c}, b{x + w, y, -1, -1, c}, d{x + w, y + h, -1, -1, c}, e{x, y + h, -1, -1, c};
  vertices_.insert(vertices_.end(), {a, b, d, a, d, e});
}

void Overlay::draw(const ColorBar& bar) {
  for (const ColorBarItem& it : bar.items) {
    const glm::vec4 c(it.rgba[0], it.rgba[1], it.rgba[2], it.rgba[3]);
    if (it.kind == ColorBarItem::Kind::Text)
      text(it.x, it.y, it.text, it.size, c);
    else
      rect(it.x, it.y, it.w, it.h, c);
  }
}

void Overlay::text(float x, float y, const std::string& s, float px, const glm::vec4& color) {
  for (const GlyphQuad& q : label_font().layout(s, x, y, px)) {
    const float x0 = float(q.x), y0 = float(q.y), x1 = float(q.x + q.w), y1 = float(q.y + q.h);
    const float u0 = float(q.atlas_x), v0 = float(q.atlas_y), u1 = float(q.atlas_x + q.w), v1 = float(q.atlas_y + q.h);
    Vertex a{x0, y0, u0, v0, color}, b{x1, y0, u1, v0, color}, d{x1, y1, u1, v1, color}, e{x0, y1, u0, v1, color};
    vertices_.insert(vertices_.end(), {a, b, d, a, d, e});
  }
}

void Overlay::upload_atlas() {
  const GlyphAtlas& atlas = label_font().atlas();
  if (atlas.version == atlas_version_) return;
  if (!atlas_tex_ || atlas.width != atlas_w_ || atlas.height != atlas_h_) {
    if (atlas_tex_) glDeleteTextures(1, &atlas_tex_);
    glCreateTextures(GL_TEXTURE_2D, 1, &atlas_tex_);
    glTextureStorage2D(atlas_tex_, 1, GL_R8, atlas.width, atlas.height);
    glTextureParameteri(atlas_tex_, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glTextureParameteri(atlas_tex_, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    atlas_w_ = atlas.width, atlas_h_ = atlas.height;
  }
  GLint alignment = 4;
  glGetIntegerv(GL_UNPACK_ALIGNMENT, &alignment);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glTextureSubImage2D(atlas_tex_, 0, 0, 0, atlas.width, atlas.height, GL_RED, GL_UNSIGNED_BYTE, atlas.coverage.data());
  glPixelStorei(GL_UNPACK_ALIGNMENT, alignment);
  atlas_version_ = atlas.version;
}

void Overlay::flush(int width, int height) {
  if (vertices_.empty()) return;
  upload_atlas();
  glNamedBufferData(vbo_, GLsizeiptr(vertices_.size() * sizeof(Vertex)), vertices_.data(), GL_STREAM_DRAW);
  glVertexArrayVertexBuffer(vao_, 0, vbo_, 0, sizeof(Vertex));
  const GLuint offsets[] = {offsetof(Vertex, x), offsetof(Vertex, u), offsetof(Vertex, color)};
  const GLint sizes[] = {2, 2, 4};
  for (GLuint k = 0; k < 3; ++k) {
    glEnableVertexArrayAttrib(vao_, k);
    glVertexArrayAttribFormat(vao_, k, sizes[k], GL_FLOAT, GL_FALSE, offsets[k]);
    glVertexArrayAttribBinding(vao_, k, 0);
  }
  glDisable(GL_DEPTH_TEST);
  glEnable(GL_BLEND);
  glBlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ZERO, GL_ONE);  // the frame stays opaque
  program_.use();
  program_.set("u_size", glm::vec2(float(width), float(height)));
  program_.set("u_atlas", int(kAtlasUnit));
  glBindTextureUnit(kAtlasUnit, atlas_tex_);
  glBindSampler(kAtlasUnit, 0);
  glBindVertexArray(vao_);
  glDrawArrays(GL_TRIANGLES, 0, GLsizei(vertices_.size()));
  glBindVertexArray(0);
  glDisable(GL_BLEND);
  vertices_.clear();
}

}  // namespace subdiv::render
