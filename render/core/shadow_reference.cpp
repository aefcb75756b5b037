#include "render/core/shadow_reference.h"

#include "render/core/ray_scene.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace subdiv::render {

struct RayShadowReference::Impl {
  explicit Impl(const SurfaceMesh& m) : scene(m) {}
  RayScene scene;
};

RayShadowReference::RayShadowReference(const SurfaceMesh& m) : impl_(std::make_unique<Impl>(m)) {}

RayShadowReference::~RayShadowReference() = default;

std::vector<char> RayShadowReference::occluded(const std::vector<glm::vec3>& points, const glm::vec3& to_light_in,
                                               float t_near) const {
  const glm::vec3 d = glm::normalize(to_light_in);
  std::vector<char> out(points.size(), 0);
  tbb::parallel_for(tbb::blocked_range<size_t>(0, points.size(), 1024), [&](const tbb::blocked_range<size_t>& r) {
    std::vector<Ray> rays(r.size());
    std::vector<unsigned char> hit(r.size());
    for (size_t i = r.begin(); i != r.end(); ++i)
      rays[i - r.begin()] = Ray{points[i], d, t_near, std::numeric_limits<float>::infinity()};
    impl_->scene.occluded(rays.data(), rays.size(), hit.data(), false);
    for (size_t i = r.begin(); i != r.end(); ++i) out[i] = static_cast<char>(hit[i - r.begin()]);
  });
  return out;
}

std::vector<float> RayShadowReference::visibility(const std::vector<glm::vec3>& points, const glm::vec3& to_light_in,
                                                  float light_size, int n_directions, float t_near) const {
  const glm::vec3 L = glm::normalize(to_light_in);
  // Directions over the light's disc: Vogel's golden-angle spiral, uniform in area.
  glm::vec3 t = std::abs(L.y) > 0.9f ? glm::vec3(1, 0, 0) : glm::vec3(0, 1, 0);
  glm::vec3 u = glm::normalize(glm::cross(t, L)), v = glm::cross(L, u);
  const int n = light_size > 0.0f ? std::max(n_directions, 1) : 1;
  std::vector<glm::vec3> dirs(static_cast<size_t>(n), L);
  for (int k = 0; k < n && light_size > 0.0f; ++k) {
    float r = light_size * std::sqrt((float(k) + 0.5f) / float(n));
    float a = 2.39996323f * float(k);
    dirs[size_t(k)] = glm::normalize(L + r * (std::cos(a) * u + std::sin(a) * v));
  }
  std::vector<float> out(points.size(), 1.0f);
  tbb::parallel_for(tbb::blocked_range<size_t>(0, points.size(), 256), [&](const tbb::blocked_range<size_t>& range) {
    std::vector<Ray> rays(static_cast<size_t>(n));
    std::vector<unsigned char> hit(static_cast<size_t>(n));
    for (size_t i = range.begin(); i != range.end(); ++i) {
      for (int k = 0; k < n; ++k)
        rays[size_t(k)] = Ray{points[i], dirs[size_t(k)], t_near, std::numeric_limits<float>::infinity()};
      impl_->scene.occluded(rays.data(), rays.size(), hit.data(), true);
      int blocked = 0;
      for (unsigned char h : hit) blocked += h;
      out[i] = 1.0f - float(blocked) / float(n);
    }
  });
  return out;
}

}  // namespace subdiv::render
