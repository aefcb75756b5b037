// shadow_reference: ray-traced visibility of the directional key light (Embree, through
// ray_scene.h), the independent reference the shadow-map tests and benchmarks compare against.
#pragma once

#include "render/core/surface_mesh.h"

#include <glm/glm.hpp>

#include <memory>
#include <vector>

namespace subdiv::render {

class RayShadowReference {
 public:
  explicit RayShadowReference(const SurfaceMesh& occluders);
  ~RayShadowReference();
  RayShadowReference(const RayShadowReference&) = delete;
  RayShadowReference& operator=(const RayShadowReference&) = delete;

  //! For each point: 1 if the ray from it towards the light (unit `to_light`, starting at
  //! t = t_near) hits an occluder, else 0. TBB-parallel.
  std::vector<char> occluded(const std::vector<glm::vec3>& points, const glm::vec3& to_light, float t_near) const;

  //! \brief Visibility in [0, 1] of a disc-shaped directional light: the fraction of
  //! `n_directions` rays, spread evenly (Vogel spiral) over the cone of half-angle
  //! atan(`light_size`) around `to_light`, that reach no occluder (starting at t = t_near).
  //! Every point uses the same directions, so the result is smooth across the image (steps
  //! of 1 / n_directions), the reference for PCSS (ShadowSettings::light_size has the same
  //! meaning). `light_size` 0 gives 1 - occluded(). TBB-parallel.
  std::vector<float> visibility(const std::vector<glm::vec3>& points, const glm::vec3& to_light, float light_size,
                                int n_directions, float t_near) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace subdiv::render
