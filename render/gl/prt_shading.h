// prt_shading: the shading module of precomputed radiance transfer. The CPU relights every
// vertex (render/prt/relight.h) and hands the irradiance to the renderer as per-vertex RGB
// (Renderer::set_vertex_rgb); the module turns it into Lambertian radiance
//     L = albedo / pi * E * scale      (scale: RenderSettings::env_intensity)
// interpolated across each triangle (Sloan et al. 2002 shade per vertex the same way). The key
// light, the shadow map and the environment textures take no part: PRT's lighting is the
// environment (or the lights) it was relit with.
#pragma once

#include "render/gl/shading_module.h"

namespace subdiv::render {

class PrtShading : public ShadingModule {
 public:
  std::string name() const override { return "prt"; }
  std::string glsl() const override;
};

}  // namespace subdiv::render
