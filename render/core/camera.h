// camera: a turntable camera framed to a bounding sphere.
//
// The eye orbits the target at azimuth (about +y, 0 = looking along -z from +z, i.e. at the
// front of a model in the display frame of render/core/model_frame.h) and elevation (above the
// ground plane). `distance` is relative: 1 puts the eye where the model just fits the frame
// with a 10% margin, in both directions for the frame's aspect ratio, so the same --camera
// values frame any model: either its bounding sphere (`framed`) or, tighter, its points as
// seen from this direction (`fit_points`: a long thin model fills the frame). Pan moves the
// target in the image plane.
#pragma once

#include <glm/glm.hpp>

#include <vector>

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
  float aspect = 1.0f;        // width / height of the frame the distance is fitted to
  float fit_distance = 0.0f;  // absolute eye distance at distance 1; 0: the bounding-sphere rule

  //! \brief Framed to the bounding sphere of `b` for a frame of the given aspect ratio.
  static Camera framed(const Bounds& b, float azimuth_deg = 35.0f, float elevation_deg = 20.0f, float distance = 1.0f,
                       float aspect = 1.0f);
  //! \brief Sets `fit_distance` so that every point lies inside the frame (10% margin) seen from
  //! the current direction, never farther than the bounding-sphere rule; the target stays.
  //! With `azimuths` given, the farthest fit over those azimuths (a turntable keeps one size).
  void fit_points(const std::vector<glm::vec3>& points, const std::vector<float>& azimuths = {});
  //! \brief Half the smaller of the vertical and horizontal fields of view, in radians.
  float half_fov_min() const;

  float absolute_distance() const;
  glm::vec3 eye() const;
  glm::mat4 view() const;
  glm::mat4 projection(float frame_aspect) const;

  // Viewer interaction: degrees, factor (> 1 moves away), fractions of the view height.
  void orbit(float d_azimuth_deg, float d_elevation_deg);
  void zoom(float factor);
  void pan(float dx, float dy);
};

}  // namespace subdiv::render
