#include "render/gl/prt_shading.h"

namespace subdiv::render {

std::string PrtShading::glsl() const {
  // u_env_intensity is EnvLighting's uniform (declared in its GLSL, set in every frame).
  return R"(
vec3 shade_surface(SurfacePoint s) {
  // The transferred light plus the key light with its shadow map, as in the other modes
  // (--light-intensity 0: the transferred light alone).
  return s.albedo / 3.14159265 * max(s.rgb, vec3(0.0)) * u_env_intensity + blinn_phong_key(s);
}
)";
}

}  // namespace subdiv::render
