#include "render/gl/shadow_map.h"

#include <epoxy/gl.h>
#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <vector>

namespace subdiv::render {

static const char* kDepthVertex = R"(
layout(location = 0) in vec3 a_pos;
uniform mat4 u_mvp;
void main() { gl_Position = u_mvp * vec4(a_pos, 1.0); }
)";
static const char* kDepthFragment = R"(
void main() {}
)";

// Blue-noise ranks on an n x n torus by void and cluster (Ulichney 1993): a random initial
// pattern relaxed until its tightest cluster is its largest void, then ranked by removing
// tightest clusters and adding into largest voids (energy: a Gaussian of sigma 1.5 pixels).
// Values (rank + 0.5) / n^2 in [0, 1); deterministic (fixed seed, xorshift).
static std::vector<float> blue_noise(int n) {
  const int N = n * n, R = 5, W = 2 * R + 1;
  std::vector<float> g(size_t(W * W));
  for (int dy = -R; dy <= R; ++dy)
    for (int dx = -R; dx <= R; ++dx) g[size_t((dy + R) * W + dx + R)] = std::exp(-float(dx * dx + dy * dy) / 4.5f);
  std::vector<char> on(size_t(N), 0);
  std::vector<float> energy(size_t(N), 0.0f);
  auto splat = [&](int i, bool add) {
    on[size_t(i)] = add;
    for (int dy = -R; dy <= R; ++dy)
      for (int dx = -R; dx <= R; ++dx) {
        int x = (i % n + dx + n) % n, y = (i / n + dy + n) % n;
        energy[size_t(y * n + x)] += (add ? 1.0f : -1.0f) * g[size_t((dy + R) * W + dx + R)];
      }
  };
  auto extreme = [&](bool cluster) {  // tightest cluster among the points, largest void among the rest
    int best = -1;
    for (int i = 0; i < N; ++i) {
      if (bool(on[size_t(i)]) != cluster) continue;
      float e = energy[size_t(i)];
      if (best < 0 || (cluster ? e > energy[size_t(best)] : e < energy[size_t(best)])) best = i;
    }
    return best;
  };
  uint32_t state = 12345u;
  int ones = 0;
  while (ones < N / 10) {
    state ^= state << 13, state ^= state >> 17, state ^= state << 5;
    int i = int(state % uint32_t(N));
    if (!on[size_t(i)]) splat(i, true), ++ones;
  }
  for (int iter = 0; iter < N; ++iter) {
    int c = extreme(true);
    splat(c, false);
    int v = extreme(false);
    splat(v, true);
    if (v == c) break;
  }
  const std::vector<char> proto = on;
  const std::vector<float> proto_energy = energy;
  std::vector<float> rank(size_t(N), 0.0f);
  for (int r = ones - 1; r >= 0; --r) {
    int c = extreme(true);
    splat(c, false);
    rank[size_t(c)] = float(r);
  }
  on = proto, energy = proto_energy;
  for (int r = ones; r < N; ++r) {
    int v = extreme(false);
    splat(v, true);
    rank[size_t(v)] = float(r);
  }
  for (float& r : rank) r = (r + 0.5f) / float(N);
  return rank;
}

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
  // One blue-noise tile for every map (computed once per process, a few ms), read with texelFetch.
  static const std::vector<float> noise = blue_noise(kNoiseSize);
  glCreateTextures(GL_TEXTURE_2D, 1, &noise_);
  glTextureStorage2D(noise_, 1, GL_R32F, kNoiseSize, kNoiseSize);
  glTextureSubImage2D(noise_, 0, 0, 0, kNoiseSize, kNoiseSize, GL_RED, GL_FLOAT, noise.data());
}

ShadowMap::~ShadowMap() {
  if (fbo_) glDeleteFramebuffers(1, &fbo_);
  if (depth_) glDeleteTextures(1, &depth_);
  glDeleteTextures(1, &noise_);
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
  // Slope-scaled bias: each texel's depth is pushed back by slope_bias times its steepest
  // depth change per texel (plus one unit). A closed mesh draws only the faces turned
  // towards the light (the light is outside). Drawing only those turned away, unbiased, left
  // lit faces free of acne but leaked light into concave creases: beside the crease line
  // the map holds only the far side of the solid, and filter taps there saw the receiver lit.
  glPolygonOffset(s.slope_bias, 1.0f);
  depth_program_.use();
  depth_program_.set("u_mvp", proj * view);
  if (closed != 0) {
    glEnable(GL_CULL_FACE);
    glCullFace(closed > 0 ? GL_BACK : GL_FRONT);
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
  glBindTextureUnit(GLuint(kNoiseUnit), noise_);
  glBindSampler(GLuint(kNoiseUnit), 0);
  p.set("u_shadow_cmp", unit);
  p.set("u_shadow_raw", unit + 1);
  p.set("u_shadow_noise", kNoiseUnit);
  p.set("u_shadow_mode", int(s.mode));
  p.set("u_light_matrix", light_matrix_);
  // World normals to texture-space plane normals (inverse transpose), for receiver slopes.
  p.set("u_light_normal", glm::transpose(glm::inverse(glm::mat3(light_matrix_))));
  p.set("u_shadow_light", drawn_light_);
  float texel = 1.0f / float(std::max(size_, 1));
  p.set("u_shadow_texel", texel);
  p.set("u_pcf_radius", s.pcf_radius_texels * texel);
  // Penumbra (uv) per unit of depth-texture depth: depth range * tan(angle) / map width.
  p.set("u_penumbra_scale", s.light_size * depth_range_ / world_per_uv_);
  p.set("u_normal_offset", s.normal_offset_texels * world_per_uv_ * texel);
  // Steepest receiver slope (depth per uv) the lookup follows: 85 degrees from the light.
  p.set("u_max_slope", 11.43f * world_per_uv_ / depth_range_);
  p.set("u_lookup_bias", s.lookup_bias_texels * texel);
  p.set("u_min_taps", std::clamp(s.min_taps, 1, s.max_taps));
  p.set("u_max_taps", std::max(s.max_taps, 1));
  p.set("u_blocker_taps", std::max(s.blocker_taps, 1));
  p.set("u_kernel_rotation", int(s.rotation));
}

std::string ShadowMap::facing_glsl() {
  return R"(
uniform vec3 u_shadow_light;  // towards the light (world)
// Cosine between the light and the normal of the triangle under P (from the screen-space
// derivatives of P, turned towards the eye); 1 where they are degenerate.
float shadow_geometric_facing(vec3 P, vec3 eye) {
  vec3 n = cross(dFdx(P), dFdy(P));
  float l = length(n);
  if (!(l > 0.0) || l > 1e20) return 1.0;
  n /= l;
  return dot(n, eye - P) < 0.0 ? -dot(n, u_shadow_light) : dot(n, u_shadow_light);
}
)";
}

std::string ShadowMap::glsl() {
  return facing_glsl() + R"(
uniform int u_shadow_mode;  // 0 none, 1 hard, 2 pcf, 3 pcss
uniform mat4 u_light_matrix;
uniform mat3 u_light_normal;  // world normal -> texture-space plane normal
uniform sampler2DShadow u_shadow_cmp;
uniform sampler2D u_shadow_raw;
uniform sampler2D u_shadow_noise;  // 64 x 64 blue-noise ranks in [0, 1)
uniform float u_shadow_texel, u_pcf_radius, u_penumbra_scale, u_normal_offset, u_max_slope, u_lookup_bias;
uniform int u_min_taps, u_max_taps, u_blocker_taps, u_kernel_rotation;

// Per-pixel rotation (cos, sin) of the tap discs: a tiled blue-noise texture (its error
// pattern has no low frequencies and no checker at the pixel rate), or interleaved gradient
// noise (Jimenez 2014), or none. `shift` decorrelates the discs of one pixel.
vec2 shadow_rotation(float shift) {
  float b = 0.0;
  if (u_kernel_rotation == 2) b = texelFetch(u_shadow_noise, ivec2(gl_FragCoord.xy) & 63, 0).r;
  else if (u_kernel_rotation == 1) b = fract(52.9829189 * fract(dot(gl_FragCoord.xy, vec2(0.06711056, 0.00583715))));
  float a = 6.2831853 * fract(b + shift);
  return vec2(cos(a), sin(a));
}

// Depth slope d(depth)/d(uv) of the receiver's tangent plane (receiver-plane depth bias,
// Isidoro 2006): a tap compares the plane's depth at the tap, not the centre's, so wide
// kernels do not shadow sloped receivers themselves. Clamped near grazing incidence.
vec2 receiver_slope(vec3 N) {
  vec3 n = u_light_normal * N;
  vec2 g = -n.xy / min(n.z, -1e-6 * length(n));
  float l = length(g);
  return l > u_max_slope ? g * (u_max_slope / l) : g;
}

// Sum of the hardware 2x2 comparisons at the n taps of a Vogel (golden-angle) disc of the
// given radius, rotated by dir: evenly spread for every n, so n can follow the penumbra.
float vogel_pcf(vec3 uvz, vec2 slope, float radius, vec2 dir, int n) {
  const vec2 golden = vec2(-0.73736887, 0.67549029);  // cos, sin of 2.39996323
  float sum = 0.0, inv = 1.0 / float(n);
  vec2 d = dir;
  for (int i = 0; i < n; ++i) {
    vec2 o = d * (radius * sqrt((float(i) + 0.5) * inv));
    sum += texture(u_shadow_cmp, vec3(uvz.xy + o, uvz.z + dot(slope, o)));
    d = vec2(d.x * golden.x - d.y * golden.y, d.x * golden.y + d.y * golden.x);
  }
  return sum;
}

// Eight taps first; where they agree (fully lit or fully shadowed) the rest is skipped.
// Otherwise a second disc of 4 taps per texel of radius (u_min_taps..u_max_taps): wide
// penumbrae get enough taps. The skip is a loop with a dynamic trip count of 0 or 1:
// llvmpipe runs both sides of an if (masked) but leaves a loop once no lane needs it.
float pcf(vec3 uvz, vec2 slope, float radius) {
  vec2 dir = shadow_rotation(0.0);
  float sum = vogel_pcf(uvz, slope, radius, dir, 8);
  int rest = (sum == 0.0 || sum == 8.0) ? 0 : 1;
  for (int k = 0; k < rest; ++k) {
    int n = clamp(int(ceil(4.0 * radius / u_shadow_texel)), u_min_taps, u_max_taps);
    return (sum + vogel_pcf(uvz, slope, radius, vec2(-dir.y, dir.x), n)) / float(8 + n);
  }
  return sum / 8.0;
}

// The triangle's own facing (shadow_geometric_facing), set by main() where it knows it. A
// triangle turned away from the light is in its own shadow, also where the interpolated
// normal N (bent along creases and at the terminator) is turned towards the light: there
// the normal offset and the biases would light it (bright pixels along creases). The cut
// fades over facings -0.1..0, so that the facets of a coarse mesh just past the terminator
// do not turn black at once (tried: Chiang et al. 2019's g (1 + g - g^2), g = facing / N.L,
// also darkens facets turned towards the light: 15 times the acne against the rays on Spot).
float shadow_facing = 1.0;

// Normal offset (Holbert 2011) of sin(angle to the light) texels: none where the light falls
// head-on (it would only shrink the shadow), a texel at grazing light where acne starts.
float shadow_map_visibility(vec3 P, vec3 N, float ndl) {
  vec4 q = u_light_matrix * vec4(P + N * (u_normal_offset * sqrt(1.0 - ndl * ndl)), 1.0);
  vec3 uvz = q.xyz / q.w;
  if (uvz.x < 0.0 || uvz.x > 1.0 || uvz.y < 0.0 || uvz.y > 1.0 || uvz.z > 1.0) return 1.0;
  vec2 slope = receiver_slope(N);
  // Slope-scaled lookup bias: the depth change of the receiver plane over u_lookup_bias.
  uvz.z -= u_lookup_bias * length(slope) + 1e-5;
  if (u_shadow_mode == 1) return texture(u_shadow_raw, uvz.xy).r < uvz.z ? 0.0 : 1.0;
  if (u_shadow_mode == 2) return pcf(uvz, slope, u_pcf_radius);
  // PCSS: average blocker depth over the region the light can see through.
  float search = clamp(u_penumbra_scale * uvz.z, 2.0 * u_shadow_texel, 0.1);
  const vec2 golden = vec2(-0.73736887, 0.67549029);
  vec2 d = shadow_rotation(0.5);
  float blockers = 0.0, n = 0.0, inv = 1.0 / float(u_blocker_taps);
  for (int i = 0; i < u_blocker_taps; ++i) {
    vec2 o = d * (search * sqrt((float(i) + 0.5) * inv));
    float z = texture(u_shadow_raw, uvz.xy + o).r;
    if (z < uvz.z + dot(slope, o)) { blockers += z; n += 1.0; }
    d = vec2(d.x * golden.x - d.y * golden.y, d.x * golden.y + d.y * golden.x);
  }
  if (n == 0.0) return 1.0;
  float penumbra = u_penumbra_scale * (uvz.z - blockers / n);
  return pcf(uvz, slope, max(penumbra, u_shadow_texel));
}

float key_light_visibility(vec3 P, vec3 N) {
  if (u_shadow_mode == 0) return 1.0;
  float terminator = smoothstep(-0.1, 0.0, shadow_facing);
  if (terminator <= 0.0) return 0.0;
  return terminator * shadow_map_visibility(P, N, clamp(dot(N, u_shadow_light), 0.0, 1.0));
}
)";
}

}  // namespace subdiv::render
