// shadow_map: shadows from the directional key light.
//
// A depth texture rendered from the light with an orthographic frustum fitted to the
// casters' bounding box (and deep enough to reach every receiver); a closed mesh draws only
// its faces turned towards the light. Against acne and leaks (docs/RENDERING.md, "Shadows"):
// slope-scaled polygon offset while drawing; at lookup a normal offset of about a texel
// (growing towards grazing light), a slope-scaled depth bias and, for the filters, the
// receiver's tangent plane (each tap compares the plane's depth at the tap). Lookups (GLSL
// from glsl()):
//   Hard  one nearest-texel depth comparison (no filtering: the reference for tests),
//   Pcf   percentage-closer filtering (Reeves et al. 1987) over golden-angle (Vogel) discs
//         rotated per pixel by a blue-noise tile, the hardware 2x2 comparison on each tap:
//         8 taps, then where they disagree 4 taps per texel of radius (min_taps..max_taps),
//   Pcss  percentage-closer soft shadows (Fernando 2005): blocker search (blocker_taps),
//         penumbra width from the light's angular size, then that PCF over that width.
// The map is redrawn only when the light direction, the casters or the map size change.
#pragma once

#include "render/core/camera.h"
#include "render/gl/gpu_mesh.h"
#include "render/gl/shader_program.h"

#include <glm/glm.hpp>

#include <string>

namespace subdiv::render {

enum class ShadowMode { None, Hard, Pcf, Pcss };

//! Per-pixel rotation of the filter's tap discs.
enum class ShadowRotation {
  None,        //!< the same discs everywhere: banding (ghost copies of the edge) instead of noise
  Gradient,    //!< interleaved gradient noise (Jimenez 2014), the former default
  BlueNoise,   //!< a 64 x 64 void-and-cluster blue-noise tile (Ulichney 1993)
};

struct ShadowSettings {
  ShadowMode mode = ShadowMode::Pcf;
  int map_size = 2048;
  float pcf_radius_texels = 2.5f;     //!< Pcf kernel radius
  float light_size = 0.04f;           //!< Pcss: tangent of the light's angular radius
  float slope_bias = 2.0f;            //!< glPolygonOffset factor while drawing the map
  float normal_offset_texels = 1.0f;  //!< receiver offset along its normal, in texels, x sin(angle to the light)
  float lookup_bias_texels = 0.5f;    //!< depth bias: the receiver plane's depth change over this many texels
  int min_taps = 16, max_taps = 64;   //!< second filter disc: 4 taps per texel of radius, clamped to these
  int blocker_taps = 32;              //!< Pcss blocker search
  ShadowRotation rotation = ShadowRotation::BlueNoise;
};

class ShadowMap {
 public:
  //! Texture unit of the blue-noise tile (bind() binds it; fixed, outside the renderer's units).
  static constexpr int kNoiseUnit = 9;
  static constexpr int kNoiseSize = 64;

  ShadowMap();
  ~ShadowMap();
  ShadowMap(const ShadowMap&) = delete;
  ShadowMap& operator=(const ShadowMap&) = delete;

  //! Redraws the map when needed. `to_light` points towards the light. `casters_version`
  //! must change whenever the caster geometry changes. `closed` (closed_orientation() of the
  //! casters, +-1 or 0): a closed mesh draws only its faces turned towards the light, half
  //! the triangles for the same depths (the light is outside: it is directional).
  void update(const GpuMesh& casters, unsigned casters_version, const Bounds& casters_bounds,
              const Bounds& receivers_bounds, const glm::vec3& to_light, const ShadowSettings& s, int closed = 0);
  //! Binds the depth texture to units `unit` (comparison sampler) and `unit + 1` (raw
  //! depth), the blue-noise tile to kNoiseUnit, and sets the lookup uniforms of glsl().
  void bind(ShaderProgram& p, int unit, const ShadowSettings& s) const;

  //! GLSL defining `float key_light_visibility(vec3 P, vec3 N)` (1 lit, 0 shadowed) and the
  //! global `float shadow_facing` (default 1): the cosine between the light and the normal of
  //! the triangle under P, which main() sets (shadow_geometric_facing() in uniform control
  //! flow, or from the G-buffer); below 0 the point is in its own shadow. Includes facing_glsl().
  static std::string glsl();
  //! GLSL of `uniform vec3 u_shadow_light` and `float shadow_geometric_facing(vec3 P, vec3 eye)`
  //! (screen-space derivatives of P: call it in uniform control flow). bind() sets the uniform.
  static std::string facing_glsl();

  const glm::mat4& light_matrix() const { return light_matrix_; }  //!< world -> [0,1]^3 texture space
  int redraw_count() const { return redraws_; }

 private:
  void allocate(int size);
  unsigned fbo_ = 0, depth_ = 0, sampler_cmp_ = 0, sampler_raw_ = 0, noise_ = 0;
  int size_ = 0;
  glm::mat4 light_matrix_{1.0f};
  float world_per_uv_ = 1.0f, depth_range_ = 1.0f;
  ShaderProgram depth_program_;
  // Cache key of the current map.
  unsigned drawn_version_ = ~0u;
  glm::vec3 drawn_light_{0.0f};
  float drawn_slope_bias_ = -1.0f;
  int redraws_ = 0;
};

}  // namespace subdiv::render
