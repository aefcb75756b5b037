// blinn_phong: energy-normalised Blinn-Phong (Blinn 1977; normalisation (n + 8) / (8 pi),
// Akenine-Moller et al., Real-Time Rendering) with Schlick's Fresnel, lit by the key light
// (with shadows) and by the environment's SH irradiance as ambient light.
#pragma once

#include "render/gl/shading_module.h"

namespace subdiv::render {

class BlinnPhongShading : public ShadingModule {
 public:
  std::string name() const override { return "blinn-phong"; }
  std::string glsl() const override;
};

}  // namespace subdiv::render
