#include "render/gl/shadow_map.h"

#include <epoxy/gl.h>
#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace subdiv::render {

static const char* kDepthVertex = R"(
layout(location = 0) in vec3 a_pos;
uniform mat4 u_mvp;
void main() { gl_Position = u_mvp * vec4(a_pos, 1.0); }
)";
static const char* kDepthFragment = R"(
void main() {}
)";

ShadowMap::ShadowMap() : depth_program_("shadow depth", kDepthVertex, kDepthFragment) {
  glCreateSamplers(1, &sampler_cmp_);
  glCreateSamplers(1, &sampler_raw_);
  const float border[4] = {1, 1, 1, 1};  // outside the map: no occluder
  for (GLuint s : {sampler_cmp_, sampler_raw_}) {
    glSamplerParameteri(s, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_BORDER);
    glSamplerParameteri(s, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_BORDER);
    glSamplerParameterfv(s, GL_TEXTURE_BORDER_COLOR, border);
  }
  glSamplerParameteri(sampler_cmp_, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  glSamplerParameteri(sampler_cmp_, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glSamplerParameteri(sampler_cmp_, GL_TEXTURE_COMPARE_MODE, GL_COMPARE_REF_TO_TEXTURE);
  glSamplerParameteri(sampler_cmp_, GL_TEXTURE_COMPARE_FUNC, GL_LEQUAL);
  glSamplerParameteri(sampler_raw_, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  glSamplerParameteri(sampler_raw_, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
}

ShadowMap::~ShadowMap() {
  if (fbo_) glDeleteFramebuffers(1, &fbo_);
  if (depth_) glDeleteTextures(1, &depth_);
  glDeleteSamplers(1, &sampler_cmp_);
  glDeleteSamplers(1, &sampler_raw_);
}

void ShadowMap::allocate(int size) {
  if (fbo_) glDeleteFramebuffers(1, &fbo_);
  if (depth_) glDeleteTextures(1, &depth_);
  glCreateTextures(GL_TEXTURE_2D, 1, &depth_);
  glTextureStorage2D(depth_, 1, GL_DEPTH_COMPONENT32F, size, size);
  glCreateFramebuffers(1, &fbo_);
  glNamedFramebufferTexture(fbo_, GL_DEPTH_ATTACHMENT, depth_, 0);
  glNamedFramebufferDrawBuffer(fbo_, GL_NONE);
  glNamedFramebufferReadBuffer(fbo_, GL_NONE);
  if (glCheckNamedFramebufferStatus(fbo_, GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
    throw std::runtime_error("shadow map framebuffer is incomplete (size " + std::to_string(size) + ")");
  size_ = size;
}

void ShadowMap::update(const GpuMesh& casters, unsigned version, const Bounds& cb, const Bounds& rb,
                       const glm::vec3& to_light_in, const ShadowSettings& s, int closed) {
  glm::vec3 to_light = glm::normalize(to_light_in);
  if (s.map_size != size_) {
    allocate(s.map_size);
    drawn_version_ = ~0u;
  }
  if (version == drawn_version_ && to_light == drawn_light_ && s.slope_bias == drawn_slope_bias_) return;

  // Light view looking along -to_light; fit x/y to the casters, z to casters and receivers.
  glm::vec3 c = cb.center();
  float r = std::max(cb.radius(), 1e-6f);
  glm::vec3 up = std::abs(to_light.y) > 0.99f ? glm::vec3(1, 0, 0) : glm::vec3(0, 1, 0);
  glm::mat4 view = glm::lookAt(c + to_light * r, c, up);
  glm::vec3 lo(1e30f), hi(-1e30f);
  auto extend = [&](const Bounds& b, bool xy) {
    for (int i = 0; i < 8; ++i) {
      glm::vec3 p((i & 1) ? b.max.x : b.min.x, (i & 2) ? b.max.y : b.min.y, (i & 4) ? b.max.z : b.min.z);
      glm::vec3 q = glm::vec3(view * glm::vec4(p, 1.0f));
      if (xy) {
        lo.x = std::min(lo.x, q.x), hi.x = std::max(hi.x, q.x);
        lo.y = std::min(lo.y, q.y), hi.y = std::max(hi.y, q.y);
      }
      lo.z = std::min(lo.z, q.z), hi.z = std::max(hi.z, q.z);
    }
  };
  extend(cb, true);
  extend(rb, false);
  // Square texels: same extent in x and y, a texel of margin around the casters.
  float half = 0.5f * std::max(hi.x - lo.x, hi.y - lo.y) * (1.0f + 4.0f / s.map_size);
  glm::vec2 mid(0.5f * (lo.x + hi.x), 0.5f * (lo.y + hi.y));
  float near = -hi.z - 0.01f * r, far = -lo.z + 0.01f * r;  // view looks down -z
  glm::mat4 proj = glm::ortho(mid.x - half, mid.x + half, mid.y - half, mid.y + half, near, far);
  glm::mat4 to_tex = glm::translate(glm::mat4(1.0f), glm::vec3(0.5f)) * glm::scale(glm::mat4(1.0f), glm::vec3(0.5f));
  light_matrix_ = to_tex * proj * view;
  world_per_uv_ = 2.0f * half;
  depth_range_ = far - near;

  GLint prev_fbo = 0, vp[4];
  glGetIntegerv(GL_DRAW_FRAMEBUFFER_BINDING, &prev_fbo);
  glGetIntegerv(GL_VIEWPORT, vp);
  glBindFramebuffer(GL_FRAMEBUFFER, fbo_);
  glViewport(0, 0, size_, size_);
  glClearDepth(1.0);
  glClear(GL_DEPTH_BUFFER_BIT);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glDisable(GL_CULL_FACE);
  glEnable(GL_POLYGON_OFFSET_FILL);
  // Slope-scaled bias; faces turned away from the light (closed casters) need none: lit
  // surfaces lie a whole thickness in front of them.
  glPolygonOffset(closed != 0 ? 0.0f : s.slope_bias, 1.0f);
  depth_program_.use();
  depth_program_.set("u_mvp", proj * view);
  if (closed != 0) {
    glEnable(GL_CULL_FACE);
    glCullFace(closed > 0 ? GL_FRONT : GL_BACK);
  }
  casters.draw();
  glDisable(GL_CULL_FACE);
  glDisable(GL_POLYGON_OFFSET_FILL);
  glBindFramebuffer(GL_FRAMEBUFFER, GLuint(prev_fbo));
  glViewport(vp[0], vp[1], vp[2], vp[3]);

  drawn_version_ = version;
  drawn_light_ = to_light;
  drawn_slope_bias_ = s.slope_bias;
  ++redraws_;
}

void ShadowMap::bind(ShaderProgram& p, int unit, const ShadowSettings& s) const {
  glBindTextureUnit(GLuint(unit), depth_);
  glBindSampler(GLuint(unit), sampler_cmp_);
  glBindTextureUnit(GLuint(unit + 1), depth_);
  glBindSampler(GLuint(unit + 1), sampler_raw_);
  p.set("u_shadow_cmp", unit);
  p.set("u_shadow_raw", unit + 1);
  p.set("u_shadow_mode", int(s.mode));
  p.set("u_light_matrix", light_matrix_);
  float texel = 1.0f / float(std::max(size_, 1));
  p.set("u_shadow_texel", texel);
  p.set("u_pcf_radius", s.pcf_radius_texels * texel);
  // Penumbra (uv) per unit of depth-texture depth: depth range * tan(angle) / map width.
  p.set("u_penumbra_scale", s.light_size * depth_range_ / world_per_uv_);
  p.set("u_normal_offset", s.normal_offset_texels * world_per_uv_ * texel);
}

std::string ShadowMap::glsl() {
  return R"(
uniform int u_shadow_mode;  // 0 none, 1 hard, 2 pcf, 3 pcss
uniform mat4 u_light_matrix;
uniform sampler2DShadow u_shadow_cmp;
uniform sampler2D u_shadow_raw;
uniform float u_shadow_texel, u_pcf_radius, u_penumbra_scale, u_normal_offset;

const vec2 kPoisson[16] = vec2[](
  vec2(-0.94201624, -0.39906216), vec2(0.94558609, -0.76890725), vec2(-0.09418410, -0.92938870),
  vec2(0.34495938, 0.29387760), vec2(-0.91588581, 0.45771432), vec2(-0.81544232, -0.87912464),
  vec2(-0.38277543, 0.27676845), vec2(0.97484398, 0.75648379), vec2(0.44323325, -0.97511554),
  vec2(0.53742981, -0.47373420), vec2(-0.26496911, -0.41893023), vec2(0.79197514, 0.19090188),
  vec2(-0.24188840, 0.99706507), vec2(-0.81409955, 0.91437590), vec2(0.19984126, 0.78641367),
  vec2(0.14383161, -0.14100790));

// Per-pixel rotation of the Poisson disk (interleaved gradient noise, Jimenez 2014) turns
// banding into fine noise.
mat2 poisson_rotation() {
  float a = 6.2831853 * fract(52.9829189 * fract(dot(gl_FragCoord.xy, vec2(0.06711056, 0.00583715))));
  float c = cos(a), s = sin(a);
  return mat2(c, s, -s, c);
}

// Four outer taps first (one per quadrant); where they agree (fully lit or fully shadowed)
// the other twelve are skipped. The skip is a loop with a dynamic trip count of 0 or 1:
// llvmpipe runs both sides of an if (masked) but leaves a loop once no lane needs it.
float pcf(vec3 uvz, float radius, mat2 rot) {
  float sum = texture(u_shadow_cmp, vec3(uvz.xy + rot * kPoisson[0] * radius, uvz.z))
            + texture(u_shadow_cmp, vec3(uvz.xy + rot * kPoisson[1] * radius, uvz.z))
            + texture(u_shadow_cmp, vec3(uvz.xy + rot * kPoisson[7] * radius, uvz.z))
            + texture(u_shadow_cmp, vec3(uvz.xy + rot * kPoisson[13] * radius, uvz.z));
  int rest = (sum == 0.0 || sum == 4.0) ? 0 : 1;
  for (int k = 0; k < rest; ++k) {
    sum += texture(u_shadow_cmp, vec3(uvz.xy + rot * kPoisson[2] * radius, uvz.z))
         + texture(u_shadow_cmp, vec3(uvz.xy + rot * kPoisson[3] * radius, uvz.z))
         + texture(u_shadow_cmp, vec3(uvz.xy + rot * kPoisson[4] * radius, uvz.z))
         + texture(u_shadow_cmp, vec3(uvz.xy + rot * kPoisson[5] * radius, uvz.z))
         + texture(u_shadow_cmp, vec3(uvz.xy + rot * kPoisson[6] * radius, uvz.z))
         + texture(u_shadow_cmp, vec3(uvz.xy + rot * kPoisson[8] * radius, uvz.z))
         + texture(u_shadow_cmp, vec3(uvz.xy + rot * kPoisson[9] * radius, uvz.z))
         + texture(u_shadow_cmp, vec3(uvz.xy + rot * kPoisson[10] * radius, uvz.z))
         + texture(u_shadow_cmp, vec3(uvz.xy + rot * kPoisson[11] * radius, uvz.z))
         + texture(u_shadow_cmp, vec3(uvz.xy + rot * kPoisson[12] * radius, uvz.z))
         + texture(u_shadow_cmp, vec3(uvz.xy + rot * kPoisson[14] * radius, uvz.z))
         + texture(u_shadow_cmp, vec3(uvz.xy + rot * kPoisson[15] * radius, uvz.z));
    return sum / 16.0;
  }
  return sum / 4.0;
}

float key_light_visibility(vec3 P, vec3 N) {
  if (u_shadow_mode == 0) return 1.0;
  vec4 q = u_light_matrix * vec4(P + N * u_normal_offset, 1.0);
  vec3 uvz = q.xyz / q.w;
  if (uvz.x < 0.0 || uvz.x > 1.0 || uvz.y < 0.0 || uvz.y > 1.0 || uvz.z > 1.0) return 1.0;
  if (u_shadow_mode == 1) return texture(u_shadow_raw, uvz.xy).r < uvz.z ? 0.0 : 1.0;
  mat2 rot = poisson_rotation();
  if (u_shadow_mode == 2) return pcf(uvz, u_pcf_radius, rot);
  // PCSS: average blocker depth over the region the light can see through.
  float search = clamp(u_penumbra_scale * uvz.z, 2.0 * u_shadow_texel, 0.1);
  float blockers = 0.0, n = 0.0;
  for (int i = 0; i < 16; ++i) {
    float d = texture(u_shadow_raw, uvz.xy + rot * kPoisson[i] * search).r;
    if (d < uvz.z) { blockers += d; n += 1.0; }
  }
  if (n == 0.0) return 1.0;
  float penumbra = u_penumbra_scale * (uvz.z - blockers / n);
  return pcf(uvz, max(penumbra, u_shadow_texel), rot);
}
)";
}

}  // namespace subdiv::render
