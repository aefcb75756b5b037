#include "render/core/camera.h"

#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <cmath>

namespace subdiv::render {

Camera Camera::framed(const Bounds& b, float az, float el, float dist) {
  Camera c;
  c.target = b.center();
  c.radius = std::max(b.radius(), 1e-6f);
  c.azimuth_deg = az;
  c.elevation_deg = el;
  c.distance = dist;
  return c;
}

float Camera::absolute_distance() const {
  // Sphere of radius r fits a cone of half-angle fov/2 at distance r / sin(fov/2); 10% margin.
  float half = glm::radians(fov_y_deg) * 0.5f;
  return distance * 1.1f * radius / std::sin(half);
}

glm::vec3 Camera::eye() const {
  float az = glm::radians(azimuth_deg), el = glm::radians(elevation_deg);
  glm::vec3 dir(std::cos(el) * std::sin(az), std::sin(el), std::cos(el) * std::cos(az));
  return target + absolute_distance() * dir;
}

glm::mat4 Camera::view() const {
  // Up stays +y except straight overhead, where the turntable would be singular.
  glm::vec3 up = std::abs(elevation_deg) > 89.9f ? glm::vec3(0, 0, -1) : glm::vec3(0, 1, 0);
  return glm::lookAt(eye(), target, up);
}

glm::mat4 Camera::projection(float aspect) const {
  float d = absolute_distance();
  float near = std::max(d - 12.0f * radius, 0.01f * d);
  float far = d + 12.0f * radius;
  return glm::perspective(glm::radians(fov_y_deg), aspect, near, far);
}

void Camera::orbit(float daz, float del) {
  azimuth_deg = std::fmod(azimuth_deg + daz, 360.0f);
  elevation_deg = std::clamp(elevation_deg + del, -89.0f, 89.0f);
}

void Camera::zoom(float factor) { distance = std::clamp(distance * factor, 0.05f, 20.0f); }

void Camera::pan(float dx, float dy) {
  glm::mat4 v = view();
  glm::vec3 right(v[0][0], v[1][0], v[2][0]), up(v[0][1], v[1][1], v[2][1]);
  float h = 2.0f * absolute_distance() * std::tan(glm::radians(fov_y_deg) * 0.5f);
  target += (-dx * right + dy * up) * h;
}

}  // namespace subdiv::render
