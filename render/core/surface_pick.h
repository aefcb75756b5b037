//! \file
//! surface_pick: what a click on the limit surface reads, exactly: the base face and its Bfr
//! (u, v), the position, normal, Gaussian and mean curvature, principal curvatures and
//! directions (subdiv/eval/differential.h) of the point where a ray meets the limit surface.
//! No GL: the viewer (apps/viewer) turns a pixel into a ray (pixel_ray) and draws the marker.
//!
//! Method: a uniform exact limit tessellation (subdiv/tessellate/tessellate.h, N x N per patch,
//! every vertex on the limit surface, each triangle tagged with its base face and the (u, v) of
//! its corners) in an Embree BVH (ray_scene.h) finds the first triangle the ray crosses; the
//! hit's barycentrics interpolate (u, v) inside the base face; Gauss-Newton on the exact limit
//! surface (LimitEvaluator) then moves (u, v) until the limit point lies on the ray (to 1e-12
//! of the model's size where the surface crosses the ray inside that patch), and the point is
//! evaluated there. The tessellation and the BVH are built once per mesh (a SurfacePicker).
#pragma once

#include "mesh/mesh.h"
#include "render/core/ray_scene.h"
#include "render/core/surface_mesh.h"
#include "subdiv/eval/differential.h"
#include "subdiv/eval/limit_eval.h"
#include "subdiv/tessellate/tessellate.h"

#include <glm/glm.hpp>

#include <memory>
#include <optional>

namespace subdiv::render {

//! \brief One picked point of the limit surface.
struct SurfacePick {
  int face = -1;        //!< base face of the control mesh
  double u = 0, v = 0;  //!< Bfr (u, v) in that face (limit_eval.h)
  Vec3 position{0, 0, 0};
  Differential geometry;  //!< normal, K, H, k1 >= k2, dir1, dir2 and their flags at (face, u, v)
  double distance = 0;    //!< from the ray's origin to `position`, along the ray
  double ray_offset = 0;  //!< distance of `position` from the ray (0 up to rounding once converged)
  int newton_steps = 0;   //!< Gauss-Newton steps taken from the tessellation's estimate
  bool exact = true;      //!< LimitPoint::exact of the evaluation
};

//! A ray in double precision: origin and unit direction.
struct PickRay {
  glm::dvec3 origin{0.0}, direction{0.0, 0.0, -1.0};
};

//! \brief The pick structure of one control mesh: its evaluator, a uniform limit tessellation and
//! the BVH over it.
class SurfacePicker {
 public:
  //! \brief Builds the evaluator, the tessellation and the BVH.
  //! \param mesh              the control mesh (copied as needed; it need not outlive the picker).
  //! \param samples_per_edge  segments per base-face edge of the tessellation (>= 1); 0 picks
  //!                          8, 4, 2 or 1 so that it stays under about a million triangles.
  //! \throw EvalError from the tessellation (e.g. a mesh with only hole faces gives no triangles,
  //!        which is not an error: every pick then misses).
  explicit SurfacePicker(const Mesh& mesh, int samples_per_edge = 0);
  ~SurfacePicker();
  SurfacePicker(const SurfacePicker&) = delete;
  SurfacePicker& operator=(const SurfacePicker&) = delete;

  //! \brief The first point where the ray meets the limit surface, or nothing when it misses.
  //! \param origin     ray origin.
  //! \param direction  ray direction (need not be unit).
  std::optional<SurfacePick> pick(const glm::dvec3& origin, const glm::dvec3& direction) const;
  std::optional<SurfacePick> pick(const PickRay& ray) const { return pick(ray.origin, ray.direction); }

  //! \brief Triangles of the pick tessellation.
  size_t n_triangles() const { return tess_.n_polygons(); }
  //! \brief Segments per base-face edge the tessellation was built with.
  int samples_per_edge() const { return samples_per_edge_; }
  //! \brief The exact evaluator picks are evaluated with.
  const LimitEvaluator& evaluator() const { return eval_; }

 private:
  LimitEvaluator eval_;
  Tessellation tess_;
  std::unique_ptr<RayScene> scene_;
  int samples_per_edge_ = 1;
  double diagonal_ = 1;
};

//! \brief The ray through a point of the frame drawn with `view_proj` (clip = view_proj * world,
//! OpenGL depth range [-1, 1]).
//! \param x, y  frame coordinates in pixels from the top-left corner (pixel i spans [i, i + 1):
//!              its centre is i + 0.5).
//! \return origin on the near plane and unit direction towards the far plane.
PickRay pixel_ray(const glm::mat4& view_proj, int width, int height, double x, double y);

//! \brief What the viewer draws at a pick: a small square in the tangent plane at the point and
//! the two principal directions as segments through it (empty at an extraordinary vertex, where
//! they are undefined).
struct PickMarker {
  LineSet point, dir1, dir2;
};
//! \brief The marker of `pick`, its direction segments `length` long (the square
//! 0.16 of that a side).
PickMarker pick_marker(const SurfacePick& pick, double length);

}  // namespace subdiv::render
