#include "render/core/camera.h"

#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <cmath>

namespace subdiv::render {

Camera Camera::framed(const Bounds& b, float az, float el, float dist, float aspect) {
  Camera c;
  c.aspect = aspect > 0 ? aspect : 1.0f;
  c.target = b.center();
  c.radius = std::max(b.radius(), 1e-6f);
  c.azimuth_deg = az;
  c.elevation_deg = el;
  c.distance = dist;
  return c;
}

float Camera::half_fov_min() const {
  const float half_y = glm::radians(fov_y_deg) * 0.5f;
  const float half_x = std::atan(std::tan(half_y) * std::max(aspect, 1e-3f));
  return std::min(half_y, half_x);
}

float Camera::absolute_distance() const {
  if (fit_distance > 0) return distance * fit_distance;
  // Sphere of radius r fits a cone of half-angle h at distance r / sin(h); 10% margin; h is the
  // smaller half-angle, so a portrait frame fits the sphere's width too.
  return distance * 1.1f * radius / std::sin(half_fov_min());
}

void Camera::fit_points(const std::vector<glm::vec3>& points, const std::vector<float>& azimuths) {
  // Eye at target + d * w (w toward the eye); a point q = p - target at depth d - q.w must
  // satisfy |q.r| <= (d - q.w) tan(hx) / 1.1 and |q.u| <= (d - q.w) tan(hy) / 1.1, so
  // d = max over points of q.w + 1.1 max(|q.r| / tan hx, |q.u| / tan hy).
  fit_distance = 0;
  const float sphere = 1.1f * radius / std::sin(half_fov_min());
  const float ty = std::tan(glm::radians(fov_y_deg) * 0.5f), tx = ty * std::max(aspect, 1e-3f);
  const float saved_az = azimuth_deg, saved_dist = distance;
  distance = 1.0f;
  float need = 0;
  const std::vector<float> dirs = azimuths.empty() ? std::vector<float>{azimuth_deg} : azimuths;
  for (float az : dirs) {
    azimuth_deg = az;
    const glm::mat4 v = view();
    const glm::vec3 r(v[0][0], v[1][0], v[2][0]), u(v[0][1], v[1][1], v[2][1]), w(v[0][2], v[1][2], v[2][2]);
    for (const glm::vec3& p : points) {
      const glm::vec3 q = p - target;
      const float d = glm::dot(q, w) + 1.1f * std::max(std::abs(glm::dot(q, r)) / tx, std::abs(glm::dot(q, u)) / ty);
      need = std::max(need, d);
    }
  }
  azimuth_deg = saved_az, distance = saved_dist;
  // Keep the eye outside the model's sphere (near plane) and never farther than the sphere rule.
  fit_distance = std::clamp(need, 1.05f * radius, sphere);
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

glm::mat4 Camera::projection(float frame_aspect) const {
  float d = absolute_distance();
  float near = std::max(d - 12.0f * radius, 0.01f * d);
  float far = d + 12.0f * radius;
  return glm::perspective(glm::radians(fov_y_deg), frame_aspect, near, far);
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
