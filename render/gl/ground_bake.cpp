#include "render/gl/ground_bake.h"

#include "render/gl/surface_shader.h"

#include <epoxy/gl.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace subdiv::render {

// Full-screen triangle over the texture; each texel is the ground point at its centre.
static const char* kBakeVertex = R"(
uniform vec4 u_rect;  // xz min, xz max
uniform float u_ground_y;
out vec3 v_pos;
void main() {
  vec2 p = vec2(float((gl_VertexID << 1) & 2), float(gl_VertexID & 2)) * 2.0 - 1.0;
  vec2 uv = 0.5 * p + 0.5;
  v_pos = vec3(mix(u_rect.x, u_rect.z, uv.x), u_ground_y, mix(u_rect.y, u_rect.w, uv.y));
  gl_Position = vec4(p, 0.0, 1.0);
}
)";
static const char* kBakeFragment = R"(
in vec3 v_pos;
out vec4 frag_vis;
void main() { frag_vis = vec4(key_light_visibility(v_pos, vec3(0.0, 1.0, 0.0))); }
)";

bool GroundBake::Key::operator==(const Key& o) const {
  return map_redraws == o.map_redraws && mode == o.mode && size == o.size && pcf_radius == o.pcf_radius &&
         light_size == o.light_size && normal_offset == o.normal_offset && lookup_bias == o.lookup_bias &&
         min_taps == o.min_taps && max_taps == o.max_taps && blocker_taps == o.blocker_taps && rotation == o.rotation &&
         rect == o.rect;
}

GroundBake::GroundBake() { glCreateVertexArrays(1, &vao_); }

GroundBake::~GroundBake() {
  if (fbo_) glDeleteFramebuffers(1, &fbo_);
  if (tex_) glDeleteTextures(1, &tex_);
  glDeleteVertexArrays(1, &vao_);
}

void GroundBake::update(const ShadowMap& map, const ShadowSettings& s, const Bounds& cb, const glm::vec3& to_light_in,
                        const glm::vec3& gc, float gr, int size) {
  glm::vec3 L = glm::normalize(to_light_in);
  // Region the casters can shadow: their box's corners projected along the light onto the
  // plane, grown by the filter's reach, clipped to the ground. A grazing light lights
  // nothing (n.l ~ 0), so the whole ground is fine there.
  glm::vec4 rect(gc.x - gr, gc.z - gr, gc.x + gr, gc.z + gr);
  if (L.y > 0.05f) {
    glm::vec2 lo(1e30f), hi(-1e30f);
    for (int i = 0; i < 8; ++i) {
      glm::vec3 p((i & 1) ? cb.max.x : cb.min.x, (i & 2) ? cb.max.y : cb.min.y, (i & 4) ? cb.max.z : cb.min.z);
      glm::vec3 q = p - L * ((p.y - gc.y) / L.y);
      lo = glm::min(lo, glm::vec2(q.x, q.z)), hi = glm::max(hi, glm::vec2(q.x, q.z));
    }
    float margin = 0.1f * std::max(cb.radius(), 1e-6f) + 0.05f * std::max(hi.x - lo.x, hi.y - lo.y);
    rect = glm::vec4(std::max(rect.x, lo.x - margin), std::max(rect.y, lo.y - margin), std::min(rect.z, hi.x + margin),
                     std::min(rect.w, hi.y + margin));
    if (rect.z <= rect.x || rect.w <= rect.y)
      rect = glm::vec4(gc.x - gr, gc.z - gr, gc.x - gr * 0.99f, gc.z - gr * 0.99f);
  }
  Key key;
  key.map_redraws = map.redraw_count(), key.mode = int(s.mode), key.size = size;
  key.pcf_radius = s.pcf_radius_texels, key.light_size = s.light_size, key.normal_offset = s.normal_offset_texels;
  key.lookup_bias = s.lookup_bias_texels, key.rotation = int(s.rotation);
  key.min_taps = s.min_taps, key.max_taps = s.max_taps, key.blocker_taps = s.blocker_taps;
  key.rect = rect;
  if (key == drawn_ && ground_y_ == gc.y) return;

  if (size != size_) {
    if (fbo_) glDeleteFramebuffers(1, &fbo_);
    if (tex_) glDeleteTextures(1, &tex_);
    glCreateTextures(GL_TEXTURE_2D, 1, &tex_);
    glTextureStorage2D(tex_, 1, GL_R8, size, size);  // 1/255 visibility steps: below one 8-bit output step
    glTextureParameteri(tex_, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    glTextureParameteri(tex_, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glTextureParameteri(tex_, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glTextureParameteri(tex_, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    glCreateFramebuffers(1, &fbo_);
    glNamedFramebufferTexture(fbo_, GL_COLOR_ATTACHMENT0, tex_, 0);
    if (glCheckNamedFramebufferStatus(fbo_, GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
      throw std::runtime_error("ground bake framebuffer is incomplete");
    size_ = size;
  }
  auto it = programs_.find(key.mode);
  if (it == programs_.end()) {
    std::string fs = specialize_int_uniform(ShadowMap::glsl(), "u_shadow_mode", key.mode) + kBakeFragment;
    it = programs_.emplace(key.mode, ShaderProgram("ground bake", kBakeVertex, fs)).first;
  }
  ShaderProgram& p = it->second;

  GLint prev_fbo = 0, vp[4];
  glGetIntegerv(GL_DRAW_FRAMEBUFFER_BINDING, &prev_fbo);
  glGetIntegerv(GL_VIEWPORT, vp);
  glBindFramebuffer(GL_FRAMEBUFFER, fbo_);
  glViewport(0, 0, size_, size_);
  glDisable(GL_DEPTH_TEST);
  glDisable(GL_BLEND);
  glDisable(GL_CULL_FACE);
  p.use();
  map.bind(p, 0, s);
  p.set("u_rect", rect);
  p.set("u_ground_y", gc.y);
  glBindVertexArray(vao_);
  glDrawArrays(GL_TRIANGLES, 0, 3);
  glBindVertexArray(0);
  glBindFramebuffer(GL_FRAMEBUFFER, GLuint(prev_fbo));
  glViewport(vp[0], vp[1], vp[2], vp[3]);
  rect_ = rect;
  ground_y_ = gc.y;
  drawn_ = key;
  ++redraws_;
}

void GroundBake::bind(ShaderProgram& p, int unit) const {
  glBindTextureUnit(GLuint(unit), tex_);
  glBindSampler(GLuint(unit), 0);
  p.set("u_ground_vis", unit);
  p.set("u_ground_vis_rect", glm::vec4(rect_.x, rect_.y, 1.0f / (rect_.z - rect_.x), 1.0f / (rect_.w - rect_.y)));
}

std::string GroundBake::glsl() {
  return R"(
uniform sampler2D u_ground_vis;
uniform vec4 u_ground_vis_rect;  // xz min, 1 / xz size
float baked_ground_visibility(vec3 P) {
  vec2 uv = (P.xz - u_ground_vis_rect.xy) * u_ground_vis_rect.zw;
  float inside = step(0.0, uv.x) * step(uv.x, 1.0) * step(0.0, uv.y) * step(uv.y, 1.0);
  return mix(1.0, texture(u_ground_vis, uv).r, inside);
}
)";
}

}  // namespace subdiv::render
