// camera: a turntable camera framed to a bounding sphere.
//
// The eye orbits the target at azimuth (about +y, 0 = looking along -z from +z) and
// elevation (above the ground plane). `distance` is relative: 1 puts the eye where the
// framed sphere just fits the vertical field of view with a small margin, so the same
// --camera values frame any model. Pan moves the target in the image plane.
#pragma once

#include <glm/glm.hpp>

namespace subdiv::render {

struct Bounds {
  glm::vec3 min{0.0f}, max{0.0f};
  glm::vec3 center() const { return 0.5f * (min + max); }
  float radius() const { return 0.5f * glm::length(max - min); }
};

struct Camera {
  glm::vec3 target{0.0f};
  float radius = 1.0f;  // radius of the framed sphere (world units)
  float azimuth_deg = 35.0f;
  float elevation_deg = 20.0f;
  float distance = 1.0f;  // relative to the framing distance
  float fov_y_deg = 35.0f;

  static Camera framed(const Bounds& b, float azimuth_deg = 35.0f, float elevation_deg = 20.0f, float distance = 1.0f);

  float absolute_distance() const;
  glm::vec3 eye() const;
  glm::mat4 view() const;
  glm::mat4 projection(float aspect) const;

  // Viewer interaction: degrees, factor (> 1 moves away), fractions of the view height.
  void orbit(float d_azimuth_deg, float d_elevation_deg);
  void zoom(float factor);
  void pan(float dx, float dy);
};

}  // namespace subdiv::render
