// shading_module: the interface every surface shading mode implements (Blinn-Phong,
// curvature colours, environment lighting, mirror, precomputed radiance transfer).
//
// A module contributes GLSL defining
//     vec3 shade_surface(SurfacePoint s);   // linear HDR radiance towards the eye
// The renderer's fragment prelude (surface_shader.h) provides, before the module's code:
//     struct SurfacePoint { vec3 P; vec3 N; vec3 V; float field; vec3 albedo; float roughness;
//                           vec3 rgb; };
//       (world position, unit normal facing the viewer, unit direction to the eye, the
//        per-vertex scalar field, linear albedo, perceptual roughness in [0, 1], the per-vertex
//        RGB the CPU wrote (PRT irradiance; zero otherwise))
//     uniform vec3 u_to_light, u_light_radiance;  // key light: unit direction, radiance
//     float key_light_visibility(vec3 P, vec3 N); // shadow_map.h
//     vec3 env_radiance(vec3 d), env_irradiance(vec3 n), env_glossy(vec3 r, float roughness);
//     vec3 blinn_phong_key(SurfacePoint s);       // key-light Blinn-Phong term incl. shadow
// and the module sets its own uniforms in set_uniforms().
#pragma once

#include "render/gl/shader_program.h"

#include <string>

namespace subdiv::render {

class ShadingModule {
 public:
  virtual ~ShadingModule() = default;
  virtual std::string name() const = 0;  // also the program's name in error messages
  virtual std::string glsl() const = 0;
  virtual void set_uniforms(ShaderProgram& p) const { (void)p; }
};

}  // namespace subdiv::render
