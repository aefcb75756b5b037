// ray_scene: an Embree BVH over the triangles of a SurfaceMesh, queried from many threads.
//
// The one place the project talks to Embree (Wald et al., "Embree: A Kernel Framework for
// Efficient CPU Ray Tracing", SIGGRAPH 2014): the key-light shadow reference
// (shadow_reference.h) and the PRT precompute (render/prt/) trace through it. Queries take
// batches of rays and use Embree's stream API (rtcOccluded1M / rtcIntersect1M), which packs
// the rays into SIMD packets itself, or one rtcOccluded1 call a ray (the default for occlusion,
// see Batch); `occluded_single` is the bare rtcOccluded1 loop, the raw reference the benchmarks
// compare against.
//
// Threads: every query may run concurrently from any thread. Embree wants flush-to-zero and
// denormals-are-zero in each thread that traces (Embree 3 manual, "Performance
// Recommendations"): call flush_denormals() at the start of each worker task (the queries
// below do it themselves, it costs a few cycles).
#pragma once

#include "render/core/surface_mesh.h"

#include <glm/glm.hpp>

#include <cstddef>
#include <memory>

namespace subdiv::render {

//! One ray: origin, unit direction, and the parameter interval [t_near, t_far].
struct Ray {
  glm::vec3 origin{0.0f};
  glm::vec3 direction{0.0f, 0.0f, 1.0f};
  float t_near = 0.0f;
  float t_far = 1e30f;
};

//! The first surface a ray hits: triangle index (-1: none), barycentrics (u, v) of the
//! triangle's second and third corners, the distance and whether the ray met the triangle's
//! front (the side its counter-clockwise normal faces).
struct RayHit {
  int triangle = -1;
  float u = 0.0f, v = 0.0f, t = 0.0f;
  bool front = false;
};

//! Sets FTZ and DAZ in the calling thread's MXCSR (Embree's recommendation).
void flush_denormals();

class RayScene {
 public:
  //! \brief Builds the BVH over `mesh`'s triangles (positions only; the mesh is copied).
  //! \throw std::runtime_error when Embree cannot create a device.
  explicit RayScene(const SurfaceMesh& mesh);
  ~RayScene();
  RayScene(const RayScene&) = delete;
  RayScene& operator=(const RayScene&) = delete;

  //! How a batch goes to Embree. Measured (bench/prt_bench.cpp rays, PRT's hemisphere rays from
  //! one vertex at a time on Spot): one rtcOccluded1 call a ray is the fastest; the stream API
  //! (rtcOccluded1M, coherent hint) and 8-wide packets reach about 0.62 of it: the directions
  //! of a vertex's rays diverge, so packets gain nothing and pay for their set-up.
  enum class Batch { Single, Stream };
  //! \brief out[i] = 1 when rays[i] hits any triangle in [t_near, t_far], else 0.
  //! \param coherent  the rays start near one point (Embree's coherent-stream hint).
  void occluded(const Ray* rays, size_t n, unsigned char* out, bool coherent = true, Batch batch = Batch::Single) const;
  //! \brief The same with one rtcOccluded1 call per ray (the raw reference for benchmarks).
  void occluded_single(const Ray* rays, size_t n, unsigned char* out) const;
  //! \brief The closest hit of every ray (rtcIntersect1M).
  void intersect(const Ray* rays, size_t n, RayHit* out, bool coherent = true) const;

  size_t n_triangles() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace subdiv::render
