#include "render/core/shadow_reference.h"

#include "render/core/ray_scene.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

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

}  // namespace subdiv::render
