#include "render/gl/env_shading.h"

namespace subdiv::render {

std::string EnvShading::glsl() const {
  return R"(
vec3 shade_surface(SurfacePoint s) {
  vec3 R = reflect(-s.V, s.N);
  float F = 0.04 + 0.96 * pow(1.0 - max(dot(s.N, s.V), 0.0), 5.0);
  vec3 diffuse = s.albedo / 3.14159265 * env_irradiance(s.N);
  return (1.0 - F) * diffuse + F * env_glossy(R, s.roughness) + blinn_phong_key(s);
}
)";
}

std::string MirrorShading::glsl() const {
  return R"(
vec3 shade_surface(SurfacePoint s) { return env_radiance(reflect(-s.V, s.N)); }
)";
}

}  // namespace subdiv::render
