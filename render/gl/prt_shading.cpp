#include "render/gl/prt_shading.h"

namespace subdiv::render {

std::string PrtShading::glsl() const {
  // u_env_intensity is EnvLighting's uniform (declared in its GLSL, set in every frame).
  return R"(
vec3 shade_surface(SurfacePoint s) {
  return s.albedo / 3.14159265 * max(s.rgb, vec3(0.0)) * u_env_intensity;
}
)";
}

}  // namespace subdiv::render
