#include "render/gl/blinn_phong.h"

namespace subdiv::render {

std::string BlinnPhongShading::glsl() const {
  return R"(
vec3 shade_surface(SurfacePoint s) {
  vec3 ambient = s.albedo / 3.14159265 * env_irradiance(s.N);
  return ambient + blinn_phong_key(s);
}
)";
}

}  // namespace subdiv::render
