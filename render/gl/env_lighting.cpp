#include "render/gl/env_lighting.h"

#include <epoxy/gl.h>

#include <cmath>
#include <string>

namespace subdiv::render {

EnvLighting::~EnvLighting() {
  if (cube_) glDeleteTextures(1, &cube_);
}

void EnvLighting::load(const EnvMap& map, const EnvLightingOptions& o) {
  PrefilterOptions po;
  po.base_size = o.base_size;
  po.levels = o.levels;
  po.supersample = o.supersample;
  prefiltered_ = prefilter_phong(map, po);
  sh_ = project_sh9(map);
  // E(n) = sum_i k_i P_i(n) over the polynomials 1, y, z, x, xy, yz, 3z^2 - 1, xz, x^2 - y^2:
  // k_i = A_l (cosine lobe, R&H eq. 8) * basis constant * L_i. The same E as eq. 12's
  // matrices in 24 multiply-adds a pixel instead of 60.
  const double A[3] = {M_PI, 2.0 * M_PI / 3.0, M_PI / 4.0};
  const double k[9] = {A[0] * 0.282095, A[1] * 0.488603, A[1] * 0.488603, A[1] * 0.488603, A[2] * 1.092548,
                       A[2] * 1.092548, A[2] * 0.315392, A[2] * 1.092548, A[2] * 0.546274};
  for (int i = 0; i < 9; ++i)
    sh_poly_[size_t(i)] = glm::vec3(float(k[i] * sh_.c[size_t(i)][0]), float(k[i] * sh_.c[size_t(i)][1]),
                                    float(k[i] * sh_.c[size_t(i)][2]));

  if (cube_) glDeleteTextures(1, &cube_);
  glGenTextures(1, &cube_);
  glBindTexture(GL_TEXTURE_CUBE_MAP, cube_);
  int n_levels = int(prefiltered_.levels.size());
  glTexParameteri(GL_TEXTURE_CUBE_MAP, GL_TEXTURE_BASE_LEVEL, 0);
  glTexParameteri(GL_TEXTURE_CUBE_MAP, GL_TEXTURE_MAX_LEVEL, n_levels - 1);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
  for (int level = 0; level < n_levels; ++level) {
    const CubeMap& c = prefiltered_.levels[size_t(level)];
    for (int f = 0; f < 6; ++f)
      glTexImage2D(GLenum(GL_TEXTURE_CUBE_MAP_POSITIVE_X + f), level, GL_RGB32F, c.size, c.size, 0, GL_RGB, GL_FLOAT,
                   c.faces[size_t(f)].data());
  }
  glTexParameteri(GL_TEXTURE_CUBE_MAP, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
  glTexParameteri(GL_TEXTURE_CUBE_MAP, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_CUBE_MAP, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_CUBE_MAP, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_CUBE_MAP, GL_TEXTURE_WRAP_R, GL_CLAMP_TO_EDGE);
  glBindTexture(GL_TEXTURE_CUBE_MAP, 0);
  glEnable(GL_TEXTURE_CUBE_MAP_SEAMLESS);
  ++loads_;
}

void EnvLighting::bind(ShaderProgram& p, int unit, float rotation, float intensity) const {
  p.set("u_env_loaded", loaded() ? 1 : 0);
  p.set("u_env_intensity", intensity);
  // Radiance that came from d comes from R_y(a) d after rotating (env_map.h), so a world
  // direction is looked up at R_y(-a) d.
  float c = std::cos(rotation), s = std::sin(rotation);
  glm::mat3 inv(glm::vec3(c, 0, s), glm::vec3(0, 1, 0), glm::vec3(-s, 0, c));  // columns of R_y(-a)
  p.set("u_env_from_world", inv);
  p.set("u_env_cube", unit);  // even when unused: sampler types must not share a unit
  if (!loaded()) return;
  glBindTextureUnit(GLuint(unit), cube_);
  glBindSampler(GLuint(unit), 0);
  p.set("u_env_cube", unit);
  p.set("u_env_levels", int(prefiltered_.levels.size()));
  p.set_array("u_sh", sh_poly_.data(), 9);
}

namespace {
// The sky drawn and lit when no map is loaded (default_sky(), env_map.h's default_sky_radiance).
constexpr const float (&kSkyLow)[3] = kDefaultSkyLow;
constexpr const float (&kSkyHigh)[3] = kDefaultSkyHigh;
std::string vec3_glsl(const float* c) {
  return "vec3(" + std::to_string(c[0]) + ", " + std::to_string(c[1]) + ", " + std::to_string(c[2]) + ")";
}
}  // namespace

glm::vec3 EnvLighting::irradiance_up() const {
  if (!loaded()) return float(M_PI) * glm::vec3(kSkyHigh[0], kSkyHigh[1], kSkyHigh[2]);  // smoothstep(..., 1) = 1
  return glm::max(sh_poly_[0] + sh_poly_[1] - sh_poly_[6] - sh_poly_[8], glm::vec3(0.0f));
}

std::string EnvLighting::glsl() {
  return R"(
uniform int u_env_loaded;
uniform float u_env_intensity;
uniform mat3 u_env_from_world;
uniform samplerCube u_env_cube;
uniform int u_env_levels;
uniform vec3 u_sh[9];  // irradiance polynomial coefficients (EnvLighting::load)

// Without a map: a soft sky over a darker floor, about 1 near the horizon.
vec3 default_sky(vec3 d) {
  return mix()" + vec3_glsl(kSkyLow) + ", " + vec3_glsl(kSkyHigh) + R"(, smoothstep(-0.3, 0.6, d.y));
}

vec3 env_radiance(vec3 d) {
  if (u_env_loaded == 0) return default_sky(d) * u_env_intensity;
  return textureLod(u_env_cube, u_env_from_world * d, 0.0).rgb * u_env_intensity;
}

vec3 env_irradiance(vec3 n) {
  if (u_env_loaded == 0) return 3.14159265 * default_sky(n) * u_env_intensity;
  vec3 d = u_env_from_world * n;
  vec3 E = u_sh[0] + u_sh[1] * d.y + u_sh[2] * d.z + u_sh[3] * d.x + u_sh[4] * (d.x * d.y) + u_sh[5] * (d.y * d.z) +
           u_sh[6] * (3.0 * d.z * d.z - 1.0) + u_sh[7] * (d.x * d.z) + u_sh[8] * (d.x * d.x - d.y * d.y);
  return max(E, vec3(0.0)) * u_env_intensity;
}

// The same for n = +y (the ground): the environment turns about +y, so no rotation.
vec3 env_irradiance_up() {
  if (u_env_loaded == 0) return 3.14159265 * default_sky(vec3(0.0, 1.0, 0.0)) * u_env_intensity;
  return max(u_sh[0] + u_sh[1] - u_sh[6] - u_sh[8], vec3(0.0)) * u_env_intensity;
}

// Roughness -> Phong exponent -> mip level, as documented in env_prefilter.h.
vec3 env_glossy(vec3 r, float roughness) {
  if (u_env_loaded == 0) return default_sky(r) * u_env_intensity;
  float r4 = roughness * roughness * roughness * roughness;
  float s = max(0.5 / max(r4, 1e-8) - 0.5, 1e-6);
  float lod = clamp(float(u_env_levels - 1) - 0.5 * log2(s), 0.0, float(u_env_levels - 1));
  return textureLod(u_env_cube, u_env_from_world * r, lod).rgb * u_env_intensity;
}
)";
}

}  // namespace subdiv::render
