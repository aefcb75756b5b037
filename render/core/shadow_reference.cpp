#include "render/core/shadow_reference.h"

#include <embree3/rtcore.h>
#include <pmmintrin.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <xmmintrin.h>

#include <limits>
#include <stdexcept>

namespace subdiv::render {

struct RayShadowReference::Impl {
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;
  ~Impl() {
    if (scene) rtcReleaseScene(scene);
    if (device) rtcReleaseDevice(device);
  }
};

RayShadowReference::RayShadowReference(const SurfaceMesh& m) : impl_(std::make_unique<Impl>()) {
  impl_->device = rtcNewDevice(nullptr);
  if (!impl_->device) throw std::runtime_error("Embree: cannot create a device");
  impl_->scene = rtcNewScene(impl_->device);
  RTCGeometry geom = rtcNewGeometry(impl_->device, RTC_GEOMETRY_TYPE_TRIANGLE);
  auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                        3 * sizeof(float), m.positions.size()));
  for (size_t i = 0; i < m.positions.size(); ++i) {
    v[3 * i] = m.positions[i].x, v[3 * i + 1] = m.positions[i].y, v[3 * i + 2] = m.positions[i].z;
  }
  auto* idx = static_cast<unsigned*>(
      rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned), m.n_triangles()));
  std::copy(m.triangles.begin(), m.triangles.end(), idx);
  rtcCommitGeometry(geom);
  rtcAttachGeometry(impl_->scene, geom);
  rtcReleaseGeometry(geom);
  rtcCommitScene(impl_->scene);
}

RayShadowReference::~RayShadowReference() = default;

std::vector<char> RayShadowReference::occluded(const std::vector<glm::vec3>& points, const glm::vec3& to_light_in,
                                               float t_near) const {
  glm::vec3 d = glm::normalize(to_light_in);
  std::vector<char> out(points.size(), 0);
  RTCScene scene = impl_->scene;
  tbb::parallel_for(tbb::blocked_range<size_t>(0, points.size(), 1024), [&](const tbb::blocked_range<size_t>& r) {
    // Embree asks for flush-to-zero and denormals-are-zero in every thread that traces.
    _MM_SET_FLUSH_ZERO_MODE(_MM_FLUSH_ZERO_ON);
    _MM_SET_DENORMALS_ZERO_MODE(_MM_DENORMALS_ZERO_ON);
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    for (size_t i = r.begin(); i != r.end(); ++i) {
      RTCRay ray{};
      ray.org_x = points[i].x, ray.org_y = points[i].y, ray.org_z = points[i].z;
      ray.dir_x = d.x, ray.dir_y = d.y, ray.dir_z = d.z;
      ray.tnear = t_near;
      ray.tfar = std::numeric_limits<float>::infinity();
      ray.mask = 0xFFFFFFFFu;
      rtcOccluded1(scene, &ctx, &ray);
      out[i] = ray.tfar < 0.0f;  // Embree sets tfar = -inf on a hit
    }
  });
  return out;
}

}  // namespace subdiv::render
