// ground_bake: the key light's shadow visibility on the ground, baked into a texture.
//
// The ground is a static horizontal plane, so its visibility (hard / PCF / PCSS lookup of
// the shadow map, exactly ShadowMap::glsl()'s key_light_visibility with the up normal)
// depends only on the light, the casters and the shadow settings, not on the camera. It
// is rendered once into an R8 texture covering the part of the ground the casters can
// shadow (their bounding box projected along the light onto the plane, plus a margin;
// everywhere else is lit), and the per-frame ground shader does one bilinear lookup
// instead of a 4-16 tap filter. The environment's irradiance stays per pixel (a few
// ALU ops), so turning or dimming the environment never re-bakes.
#pragma once

#include "render/core/camera.h"
#include "render/gl/shader_program.h"
#include "render/gl/shadow_map.h"

#include <glm/glm.hpp>

#include <map>
#include <string>

namespace subdiv::render {

class GroundBake {
 public:
  GroundBake();
  ~GroundBake();
  GroundBake(const GroundBake&) = delete;
  GroundBake& operator=(const GroundBake&) = delete;

  // Re-bakes when the shadow map was redrawn or the settings, the ground or the size
  // changed. `map` must be up to date; ground: plane y = center.y, square of half-size radius.
  void update(const ShadowMap& map, const ShadowSettings& s, const Bounds& casters, const glm::vec3& to_light,
              const glm::vec3& ground_center, float ground_radius, int size);
  // Binds the texture to `unit` and sets the uniforms of glsl().
  void bind(ShaderProgram& p, int unit) const;
  // GLSL defining `float baked_ground_visibility(vec3 P)` (P on the ground plane).
  static std::string glsl();

  int redraw_count() const { return redraws_; }
  // World xz rectangle the texture covers: min.x, min.z, max.x, max.z.
  const glm::vec4& rect() const { return rect_; }

 private:
  struct Key {
    int map_redraws = -1, mode = -1, size = 0;
    float pcf_radius = 0, light_size = 0, normal_offset = 0, lookup_bias = 0;
    int min_taps = 0, max_taps = 0, blocker_taps = 0, rotation = -1;
    glm::vec4 rect{0.0f};
    bool operator==(const Key& o) const;
  };
  unsigned fbo_ = 0, tex_ = 0, vao_ = 0;
  int size_ = 0;
  glm::vec4 rect_{0.0f};
  float ground_y_ = 0.0f;
  Key drawn_;
  std::map<int, ShaderProgram> programs_;  // per shadow mode
  int redraws_ = 0;
};

}  // namespace subdiv::render
