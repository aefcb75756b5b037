// limit_approx: approximate limit evaluation, for faces the exact evaluator does not cover
// (neighbourhoods with boundaries, creases, corners or holes).
//
// The face is refined locally, around the evaluated point only, with the full sharpness
// rules of refine_level.h until the limit surface over the sub-face containing (u, v) is
// known to within the tolerance. The bound is the convex-hull property of Catmull-Clark
// (all rules use non-negative weights): the limit surface over a sub-face lies in the
// convex hull of the control points of the faces around it, so the distance from the
// estimate to the farthest of those points bounds the position error.
#pragma once

#include "mesh/mesh.h"
#include "subdiv/limit_point.h"

#include <memory>

namespace subdiv {

class ApproxEvaluator {
 public:
  ApproxEvaluator(const Mesh& mesh, double tolerance, int max_level);
  ~ApproxEvaluator();
  // (u, v) in the face's Bfr domain; fills p with exact = false and error_bound set.
  void evaluate(int face, double u, double v, LimitPoint& p) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace subdiv
