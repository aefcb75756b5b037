// transfer: the per-vertex precompute of precomputed radiance transfer (PRT).
//
// For every vertex of the drawn mesh (position and exact normal n) and every basis function
// b_k of the lighting, the transfer coefficient is the irradiance that the lighting b_k
// produces there:
//   unshadowed      T_k = integral over the sphere of b_k(w) max(n.w, 0) dw
//   shadowed        T_k = integral of b_k(w) V(w) max(n.w, 0) dw, V(w) = 0 where the ray from
//                   the vertex towards w hits the mesh (Embree, ray_scene.h)
//   interreflected  shadowed plus B diffuse bounces: T^b(v) = albedo / pi * sum over the
//                   directions that hit the mesh's front at h of max(n.w, 0) dw T^(b-1)(h), the
//                   transfer at h interpolated from its triangle's corners (Sloan, Kautz &
//                   Snyder 2002, section 5); T = T^0 + ... + T^B, a series that converges for
//                   albedo < 1 (each bounce at most albedo times the previous one)
// so that a vertex's outgoing radiance under lighting L = sum_k L_k b_k is
//   L_out = albedo_rgb / pi * sum_k T_k L_k     (Lambertian; the renderer's albedo colours it)
// Bases: prt_settings.h. The integrals use one direction set for all vertices
// (prt_directions.h); lights are exact directional lights, one ray each. Vertices run in
// parallel (TBB), rays in Embree streams; the calling thread reports progress.
#pragma once

#include "render/core/surface_mesh.h"
#include "render/prt/sparse_transfer.h"
#include "render/prt/prt_settings.h"

#include <atomic>
#include <cstdint>
#include <functional>
#include <vector>

namespace subdiv::render {

struct PrtStats {
  std::uint64_t rays = 0;  // rays traced (occlusion and closest-hit)
  double seconds = 0.0;    // wall time of the precompute
  double rays_per_second = 0.0;  // rays / seconds
  double direct_seconds = 0.0;   // wall time of the direct pass (tracing and the transfer sums)
  std::uint64_t hits_stored = 0;     // interreflected: front hits kept for the bounces
  std::vector<double> bounce_norms;  // interreflected: ||T^b|| / ||T^0||, b = 1..B
  bool cancelled = false;            // `stop` was raised: the transfer is incomplete
};

struct PrtTransfer {
  PrtSettings settings;
  std::uint64_t key = 0;  // transfer_key(mesh, settings)
  size_t n_vertices = 0;
  int n_coefficients = 0;
  std::vector<float> dense;           // SH and lights: n_vertices x n_coefficients, vertex-major
  SparseTransfer haar;                // Haar: sparse rows by wavelet index (haar_cube.h)
  std::vector<glm::vec3> light_dirs;  // lights: the unit directions used
  PrtStats stats;
};

struct PrtRunOptions {
  //! Called from the calling thread about every 100 ms and at the end with (vertices done, all).
  std::function<void(size_t, size_t)> progress;
  //! When set to true (e.g. by a signal handler or a viewer's cancel button) the precompute
  //! stops within one block of vertices and returns with stats.cancelled.
  const std::atomic<bool>* stop = nullptr;
};

//! \brief The transfer of every vertex of `mesh` (its normals must be unit vectors).
//! \throw std::invalid_argument for settings out of range (check_prt_settings) or an empty mesh.
PrtTransfer compute_transfer(const SurfaceMesh& mesh, const PrtSettings& settings, const PrtRunOptions& run = {});

//! \brief 64-bit FNV-1a hash of the mesh (positions, normals, triangles) and of every setting
//! that changes the transfer (not haar_terms, which only the run time uses).
std::uint64_t transfer_key(const SurfaceMesh& mesh, const PrtSettings& settings);

//! \brief Memory the precompute and its result need, in bytes (for the CLI's resource guard).
double transfer_memory_estimate(size_t n_vertices, const PrtSettings& settings);

//! \brief Directions a vertex integrates over: `samples` (SH, lights), or for Haar
//! 6 haar_size^2 texels times prt_directions_per_texel (at least one a texel, samples rounded up).
long long prt_direction_count(const PrtSettings& s);
//! \brief Haar: the directions in each cube texel, ceil(samples / (6 haar_size^2)), at least 1.
int prt_directions_per_texel(const PrtSettings& s);

//! The directional lights of the lights basis: `s.light_dirs`, or n_lights spherical Fibonacci
//! directions (unturned, so that they are the same for every seed).
std::vector<glm::vec3> prt_light_directions(const PrtSettings& s);

}  // namespace subdiv::render
