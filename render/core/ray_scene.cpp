#include "render/core/ray_scene.h"

#include <embree3/rtcore.h>
#include <pmmintrin.h>
#include <xmmintrin.h>

#include <stdexcept>
#include <vector>

namespace subdiv::render {

void flush_denormals() {
  _MM_SET_FLUSH_ZERO_MODE(_MM_FLUSH_ZERO_ON);
  _MM_SET_DENORMALS_ZERO_MODE(_MM_DENORMALS_ZERO_ON);
}

struct RayScene::Impl {
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;
  std::vector<glm::vec3> face_normals;  // cross(p1 - p0, p2 - p0): the front side
  ~Impl() {
    if (scene) rtcReleaseScene(scene);
    if (device) rtcReleaseDevice(device);
  }
};

RayScene::RayScene(const SurfaceMesh& m) : impl_(std::make_unique<Impl>()) {
  impl_->device = rtcNewDevice(nullptr);
  if (!impl_->device) throw std::runtime_error("Embree: cannot create a device");
  impl_->scene = rtcNewScene(impl_->device);
  rtcSetSceneBuildQuality(impl_->scene, RTC_BUILD_QUALITY_HIGH);
  RTCGeometry geom = rtcNewGeometry(impl_->device, RTC_GEOMETRY_TYPE_TRIANGLE);
  auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                        3 * sizeof(float), m.positions.size()));
  for (size_t i = 0; i < m.positions.size(); ++i)
    v[3 * i] = m.positions[i].x, v[3 * i + 1] = m.positions[i].y, v[3 * i + 2] = m.positions[i].z;
  auto* idx = static_cast<unsigned*>(
      rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned), m.n_triangles()));
  std::copy(m.triangles.begin(), m.triangles.end(), idx);
  rtcCommitGeometry(geom);
  rtcAttachGeometry(impl_->scene, geom);
  rtcReleaseGeometry(geom);
  rtcCommitScene(impl_->scene);
  impl_->face_normals.resize(m.n_triangles());
  for (size_t t = 0; t < m.n_triangles(); ++t) {
    const glm::vec3 &p0 = m.positions[m.triangles[3 * t]], &p1 = m.positions[m.triangles[3 * t + 1]],
                    &p2 = m.positions[m.triangles[3 * t + 2]];
    impl_->face_normals[t] = glm::cross(p1 - p0, p2 - p0);
  }
}

RayScene::~RayScene() = default;

size_t RayScene::n_triangles() const { return impl_->face_normals.size(); }

namespace {

void to_embree(const Ray& r, RTCRay& e) {
  e.org_x = r.origin.x, e.org_y = r.origin.y, e.org_z = r.origin.z;
  e.dir_x = r.direction.x, e.dir_y = r.direction.y, e.dir_z = r.direction.z;
  e.tnear = r.t_near;
  e.tfar = r.t_far;
  e.time = 0.0f;
  e.mask = 0xFFFFFFFFu;
  e.id = 0;
  e.flags = 0;
}

// Rays go to Embree in chunks that fit a thread's stack-side buffer.
constexpr size_t kChunk = 256;

}  // namespace

void RayScene::occluded(const Ray* rays, size_t n, unsigned char* out, bool coherent, Batch batch) const {
  if (batch == Batch::Single) return occluded_single(rays, n, out);
  flush_denormals();
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  ctx.flags = coherent ? RTC_INTERSECT_CONTEXT_FLAG_COHERENT : RTC_INTERSECT_CONTEXT_FLAG_INCOHERENT;
  RTCRay buf[kChunk];
  for (size_t first = 0; first < n; first += kChunk) {
    const size_t m = std::min(kChunk, n - first);
    for (size_t i = 0; i < m; ++i) to_embree(rays[first + i], buf[i]);
    rtcOccluded1M(impl_->scene, &ctx, buf, static_cast<unsigned>(m), sizeof(RTCRay));
    for (size_t i = 0; i < m; ++i) out[first + i] = buf[i].tfar < 0.0f;  // Embree sets -inf on a hit
  }
}

void RayScene::occluded_single(const Ray* rays, size_t n, unsigned char* out) const {
  flush_denormals();
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  for (size_t i = 0; i < n; ++i) {
    RTCRay e;
    to_embree(rays[i], e);
    rtcOccluded1(impl_->scene, &ctx, &e);
    out[i] = e.tfar < 0.0f;
  }
}

void RayScene::intersect(const Ray* rays, size_t n, RayHit* out, bool coherent) const {
  flush_denormals();
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  ctx.flags = coherent ? RTC_INTERSECT_CONTEXT_FLAG_COHERENT : RTC_INTERSECT_CONTEXT_FLAG_INCOHERENT;
  RTCRayHit buf[kChunk];
  for (size_t first = 0; first < n; first += kChunk) {
    const size_t m = std::min(kChunk, n - first);
    for (size_t i = 0; i < m; ++i) {
      to_embree(rays[first + i], buf[i].ray);
      buf[i].hit.geomID = RTC_INVALID_GEOMETRY_ID;
      buf[i].hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
    }
    rtcIntersect1M(impl_->scene, &ctx, buf, static_cast<unsigned>(m), sizeof(RTCRayHit));
    for (size_t i = 0; i < m; ++i) {
      RayHit& h = out[first + i];
      if (buf[i].hit.geomID == RTC_INVALID_GEOMETRY_ID) {
        h = RayHit{};
        continue;
      }
      h.triangle = static_cast<int>(buf[i].hit.primID);
      h.u = buf[i].hit.u, h.v = buf[i].hit.v, h.t = buf[i].ray.tfar;
      h.front = glm::dot(impl_->face_normals[h.triangle], rays[first + i].direction) < 0.0f;
    }
  }
}

}  // namespace subdiv::render
