#include "render/curvature_shading.h"

#include <epoxy/gl.h>

namespace subdiv::render {

CurvatureShading::CurvatureShading(ColorMap map) : map_(map) { set_map(map); }

CurvatureShading::~CurvatureShading() {
  if (texture_) glDeleteTextures(1, &texture_);
}

void CurvatureShading::set_map(ColorMap map) {
  map_ = map;
  auto table = colormap_table(map, 256);
  if (!texture_) {
    glCreateTextures(GL_TEXTURE_1D, 1, &texture_);
    glTextureStorage1D(texture_, 1, GL_RGB32F, 256);
    glTextureParameteri(texture_, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    glTextureParameteri(texture_, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glTextureParameteri(texture_, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  }
  glTextureSubImage1D(texture_, 0, 0, 256, GL_RGB, GL_FLOAT, table.data());
}

void CurvatureShading::set_uniforms(ShaderProgram& p) const {
  glBindTextureUnit(kTextureUnit, texture_);
  glBindSampler(kTextureUnit, 0);
  p.set("u_colormap", kTextureUnit);
  p.set("u_field_min", range.min);
  p.set("u_field_max", range.max);
}

std::string CurvatureShading::glsl() const {
  return R"(
uniform sampler1D u_colormap;
uniform float u_field_min, u_field_max;

vec3 srgb_to_linear(vec3 c) {
  return mix(c / 12.92, pow((c + 0.055) / 1.055, vec3(2.4)), step(0.04045, c));
}

vec3 shade_surface(SurfacePoint s) {
  float t = (s.field - u_field_min) / max(u_field_max - u_field_min, 1e-30);
  // Texel centres span [0.5/256, 255.5/256].
  vec3 c = srgb_to_linear(texture(u_colormap, (clamp(t, 0.0, 1.0) * 255.0 + 0.5) / 256.0).rgb);
  float lit = max(dot(s.N, u_to_light), 0.0) * key_light_visibility(s.P, s.N);
  float headlight = max(dot(s.N, s.V), 0.0);
  return c * (0.45 + 0.3 * headlight + 0.25 * lit);
}
)";
}

}  // namespace subdiv::render
