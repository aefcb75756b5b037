// env_shading: shading modes lit by the environment (env_lighting.h).
//   EnvShading     diffuse from 9 SH irradiance coefficients (Ramamoorthi & Hanrahan 2001)
//                  plus glossy reflection from the Phong-prefiltered cube map, weighted by
//                  Schlick's Fresnel, plus the key light with shadows
//   MirrorShading  perfect mirror: the environment's radiance in the reflected direction
#pragma once

#include "render/gl/shading_module.h"

namespace subdiv::render {

class EnvShading : public ShadingModule {
 public:
  std::string name() const override { return "env"; }
  std::string glsl() const override;
};

class MirrorShading : public ShadingModule {
 public:
  std::string name() const override { return "mirror"; }
  std::string glsl() const override;
};

}  // namespace subdiv::render
