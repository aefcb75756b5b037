// surface_shader: the GLSL programs the renderer assembles for the object, the ground,
// the background, overlay lines and the shadow probe.
//
// The surface fragment shader is: prelude (SurfacePoint, key-light uniforms,
// blinn_phong_key) + ShadowMap::glsl() + EnvLighting::glsl() + the shading module's
// shade_surface() + main(). The ground uses the same program (u_surface_kind = 1): a
// Lambertian disc lit by the key light (shadowed) and the environment, fading out at its rim.
#pragma once

#include "render/shading_module.h"

#include <string>

namespace subdiv::render {

std::string surface_vertex_glsl();
std::string surface_fragment_glsl(const ShadingModule& module);
// Writes vec4(world position, v): v = key-light visibility on the ground, -1 on the object.
std::string shadow_probe_fragment_glsl();
// Full-screen triangle; the fragment shader shows env_radiance (or a flat colour).
std::string background_vertex_glsl();
std::string background_fragment_glsl();
std::string line_vertex_glsl();
std::string line_fragment_glsl();

}  // namespace subdiv::render
