// surface_shader: the GLSL programs the renderer assembles for the object, the ground,
// the background, overlay lines and the shadow probe.
//
// The surface fragment shader is: prelude (SurfacePoint, key-light uniforms,
// blinn_phong_key) + ShadowMap::glsl() + EnvLighting::glsl() + the shading module's
// shade_surface() + main(). The ground uses the same source (u_surface_kind = 1): a
// Lambertian disc lit by the key light (shadowed) and the environment, fading out at its rim.
// The renderer compiles it specialised (see SurfaceVariant): one program for the object and
// one for the ground, per shadow mode.
#pragma once

#include "render/gl/shading_module.h"

#include <string>

namespace subdiv::render {

std::string surface_vertex_glsl();
std::string surface_fragment_glsl(const ShadingModule& module);
// The same with the switches the renderer knows per draw (u_surface_kind, u_shadow_mode,
// u_env_loaded) turned from uniforms into constants. llvmpipe runs both sides of a branch on
// a uniform (masked), so a generic shader pays for every shadow filter and for ground and
// object shading at each pixel; a specialised one compiles the unused code away. Setting
// a uniform that became a constant is a no-op (location -1).
struct SurfaceVariant {
  int surface_kind = 0;  // 0 object, 1 ground
  int shadow_mode = 0;   // ShadowMode as int
  int env_loaded = 0;
  int ground_baked = 0;  // ground: visibility from GroundBake instead of the shadow-map filter
  int deferred = 0;      // object: read the surface point from the G-buffer (one shade a pixel)
};
std::string surface_fragment_glsl(const ShadingModule& module, const SurfaceVariant& v);
// Replaces the declaration "uniform int NAME;" in src with "const int NAME = value;".
std::string specialize_int_uniform(std::string src, const std::string& name, int value);
// Deferred object shading: the G-buffer pass writes (position, field) and the normal; the
// MSAA coverage pass gives each fragment the per-pixel colour of its nearest G-buffer point.
std::string gbuffer_fragment_glsl();
std::string coverage_copy_fragment_glsl();
// Writes vec4(world position, v) (u_probe_output 0: v = key-light visibility on the ground, -1
// on the object; 1: visibility on both) or (u_probe_output 2) vec4(normal, 1 object / 0 ground).
std::string shadow_probe_fragment_glsl();
// Full-screen triangle at depth 1 (v_ndc: its NDC position).
std::string background_vertex_glsl();
// The background: full-screen triangle with the view ray; env_radiance (or a flat colour).
std::string sky_vertex_glsl();
std::string background_fragment_glsl();
// Wire and cage lines: the geometry stage fades each segment by its length on screen
// (u_viewport in pixels, full opacity from u_fade_px, at least 0.15; 0 turns fading off); blend them.
std::string line_vertex_glsl();
std::string line_geometry_glsl();
std::string line_fragment_glsl();

}  // namespace subdiv::render
