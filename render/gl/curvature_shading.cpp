#include "render/gl/curvature_shading.h"

#include <epoxy/gl.h>

namespace subdiv::render {

CurvatureShading::CurvatureShading(ColorMap map) : map_(map) { set_map(map); }

CurvatureShading::~CurvatureShading() {
  if (texture_) glDeleteTextures(1, &texture_);
}

void CurvatureShading::set_map(ColorMap map) {
  map_ = map;
  auto table = color_map_table(map, 256);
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
  p.set("u_field_min", float(scale.lo));
  p.set("u_field_max", float(scale.hi));
  p.set("u_scale_mode", !scale.log ? 0 : scale.lin > 0 ? 2 : 1);
  p.set("u_scale_lin", float(scale.lin > 0 ? scale.lin : 1.0));
}

std::string CurvatureShading::glsl() const {
  return R"(
uniform sampler1D u_colormap;
uniform float u_field_min, u_field_max;
uniform int u_scale_mode;  // 0 linear, 1 log10, 2 symmetric log (color_scale.h's scale_to_unit)
uniform float u_scale_lin;

float symlog(float x) { return sign(x) * log(1.0 + abs(x) / u_scale_lin); }

float field_to_unit(float v) {
  if (u_scale_mode == 0) return (v - u_field_min) / max(u_field_max - u_field_min, 1e-30);
  if (u_scale_mode == 2) return (symlog(v) - symlog(u_field_min)) / (symlog(u_field_max) - symlog(u_field_min));
  return v <= 0.0 ? 0.0 : (log(v) - log(u_field_min)) / (log(u_field_max) - log(u_field_min));
}

vec3 srgb_to_linear(vec3 c) {
  return mix(c / 12.92, pow((c + 0.055) / 1.055, vec3(2.4)), step(0.04045, c));
}

vec3 shade_surface(SurfacePoint s) {
  float t = field_to_unit(s.field);
  // Texel centres span [0.5/256, 255.5/256].
  vec3 c = srgb_to_linear(texture(u_colormap, (clamp(t, 0.0, 1.0) * 255.0 + 0.5) / 256.0).rgb);
  float lit = max(dot(s.N, u_to_light), 0.0) * key_light_visibility(s.P, s.N);
  float headlight = max(dot(s.N, s.V), 0.0);
  return c * (0.45 + 0.3 * headlight + 0.25 * lit);
}
)";
}

}  // namespace subdiv::render
