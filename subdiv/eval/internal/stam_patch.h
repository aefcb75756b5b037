// stam_patch: evaluation of one quad patch whose corner 0 is an interior extraordinary
// vertex, by J. Stam, "Exact Evaluation of Catmull-Clark Subdivision Surfaces at Arbitrary
// Parameter Values", SIGGRAPH 1998, plus the local-frame bookkeeping the evaluator's tiles
// share (a tile's own frame is a quarter-turn rotation of the base face's axes).
//
// Near the EV, at Stam level n (the sub-patch of side 2^-n), the position is the eigen
// expansion sum_t f_t(n - 1) phi_t c_t (f_t = lambda_t^m, or m lambda_t^(m-1) for Jordan
// terms, computed per term in the log domain), so it stays exact in double down to
// (u, v) ~ 1e-300; the derivatives are returned in a parameterization scaled by a power
// of two chosen so that first and second derivatives are both representable. Levels up to
// kCachedLevels use the sub-patches' B-spline control points, precomputed from A^(n-1).
// Internal to subdiv/ (used by limit_eval.cpp).
#pragma once

#include "mesh/mesh.h"
#include "subdiv/eval/internal/bspline_patch.h"
#include "subdiv/eval/internal/pow2.h"
#include "subdiv/eval/limit_point.h"
#include "subdiv/eval/internal/stam_eigen.h"

#include <cstdint>
#include <cmath>
#include <cstring>
#include <limits>
#include <vector>

namespace subdiv::patch {

// A quad frame rotated by r quarter turns: own (s, t) axes and origin in the aligned
// (base-oriented) unit square.
struct Frame {
  int sx, sy, tx, ty, cx, cy;
};
constexpr Frame kFrames[4] = {{1, 0, 0, 1, 0, 0}, {0, 1, -1, 0, 1, 0}, {-1, 0, 0, -1, 1, 1}, {0, -1, 1, 0, 0, 1}};

inline void to_own(int r, double a, double b, double& s, double& t) {
  const Frame& F = kFrames[r];
  const double da = a - F.cx, db = b - F.cy;
  s = F.sx * da + F.sy * db;
  t = F.tx * da + F.ty * db;
}

// Inverse of to_own: own (s, t) of frame r -> aligned (a, b) in the same unit square.
inline void from_own(int r, double s, double t, double& a, double& b) {
  const Frame& F = kFrames[r];
  a = F.cx + F.sx * s + F.tx * t;
  b = F.cy + F.sy * s + F.ty * t;
}

// A 4x4 B-spline grid given in frame r, re-indexed to the aligned frame (the same patch:
// eval(aligned, a, b) == eval(own, to_own(r, a, b))).
template <class T>
inline void align_grid(int r, const T* own, T* aligned) {
  const Frame& F = kFrames[r];
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 4; ++x) {
      const int xs = 1 + F.sx * (x - 1 - F.cx) + F.sy * (y - 1 - F.cy);
      const int ys = 1 + F.tx * (x - 1 - F.cx) + F.ty * (y - 1 - F.cy);
      aligned[4 * y + x] = own[4 * ys + xs];
    }
}

// Value and derivatives in some local frame; true derivative = d * 2^exp (first), 4^exp (second).
struct Local {
  Vec3 P{0, 0, 0};
  Vec3 d[5] = {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}, {0, 0, 0}, {0, 0, 0}};  // s, t, ss, st, tt
  Vec3 c[3] = {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}};  // curvature second derivatives (LimitPoint::duu_c..)
  bool has_c = false;                             // else c = d[2..4]
  int exp = 0;
  int level = 0;
  bool at_ev = false;
  Vec3 normal{0, 0, 0};
};

// Own-frame derivatives -> aligned-frame derivatives (the frame is a rotation).
inline void rotate_to_aligned(Local& L, int r) {
  if (r == 0) return;
  const Frame& F = kFrames[r];
  const double sx = F.sx, sy = F.sy, tx = F.tx, ty = F.ty;
  const Vec3 ds = L.d[0], dt = L.d[1], dss = L.d[2], dst = L.d[3], dtt = L.d[4];
  L.d[0] = sx * ds + tx * dt;
  L.d[1] = sy * ds + ty * dt;
  L.d[2] = sx * sx * dss + 2 * sx * tx * dst + tx * tx * dtt;
  L.d[3] = sx * sy * dss + (sx * ty + tx * sy) * dst + tx * ty * dtt;
  L.d[4] = sy * sy * dss + 2 * sy * ty * dst + ty * ty * dtt;
  if (L.has_c) {
    const Vec3 css = L.c[0], cst = L.c[1], ctt = L.c[2];
    L.c[0] = sx * sx * css + 2 * sx * tx * cst + tx * tx * ctt;
    L.c[1] = sx * sy * css + (sx * ty + tx * sy) * cst + tx * ty * ctt;
    L.c[2] = sy * sy * css + 2 * sy * ty * cst + ty * ty * ctt;
  }
}

inline Local from_patch(const PatchValue& pv) {
  Local L;
  L.P = pv.P;
  L.d[0] = pv.Du;
  L.d[1] = pv.Dv;
  L.d[2] = pv.Duu;
  L.d[3] = pv.Duv;
  L.d[4] = pv.Dvv;
  return L;
}

inline bool finite3(const Vec3& v) { return std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]); }

constexpr int kCachedLevels = 6;  // Stam levels 1..6 kept as B-spline control points

struct StamPatch {
  const StamEigen* E = nullptr;
  std::vector<Vec3> coef;        // per expansion term
  std::vector<Vec3> cp;          // [level 1..kCachedLevels][sub-patch 1..3][16]
  std::vector<Vec3> cp_aligned;  // the same grids in the caller's aligned frame (align_cached)
  int aligned_rot = 0;           // the patch frame's rotation relative to that frame
  double orientation = 1;        // sign making (t_cos, orientation * t_sin) follow du x dv
};

// Expansion coefficients and cached control points of a patch (2N+8 points, stam_eigen order).
StamPatch make_stam_patch(const StamEigen& E, const std::vector<Vec3>& C0);

// A LimitPoint from a B-spline value in the base-aligned frame of a tile at `level` (side
// 2^-level: D = d 2^level exactly; levels are small wherever this is used).
inline void fill_bspline_point(const PatchValue& pv, int level, LimitPoint& p) {
  const double f1 = pow2(level), f2 = f1 * f1;
  p.P = pv.P;
  p.du = pv.Du;
  p.dv = pv.Dv;
  p.duu = p.duu_c = pv.Duu;
  p.duv = p.duv_c = pv.Duv;
  p.dvv = p.dvv_c = pv.Dvv;
  p.Du = f1 * pv.Du;
  p.Dv = f1 * pv.Dv;
  p.Duu = f2 * pv.Duu;
  p.Duv = f2 * pv.Duv;
  p.Dvv = f2 * pv.Dvv;
  p.depth = p.level = level;
  p.exact = true;
  p.error_bound = 0;
  p.at_ev = p.overflow = false;
  p.normal_at_ev = Vec3(0, 0, 0);
}

// Store the cached sub-patch grids re-indexed to the frame the patch frame is rotated by
// `rot` quarter turns from (the evaluator's base-aligned frame), for cached_point().
void align_cached(StamPatch& sp, int rot);

// Fast path for levels 1..kCachedLevels: the B-spline sub-patch containing own (s, t),
// evaluated in the aligned frame. Returns false (p untouched) at (0,0), deeper levels or
// without align_cached. `level` is the patch's own tile level (added to the sub-patch's).
bool cached_point(const StamPatch& sp, double s, double t, int level, LimitPoint& p);

// Stam's evaluation in the patch frame (EV at (0,0)); derivatives are returned rotated by
// a further `rot` quarter turns (the patch frame's rotation relative to the caller's).
Local eval_stam(const StamPatch& sp, double s, double t, int rot = 0);

// LimitPoint from a local result whose derivatives are already in base orientation.
inline void fill_limit_point(const Local& L, LimitPoint& p) {
  p.P = L.P;
  p.du = L.d[0];
  p.dv = L.d[1];
  p.duu = L.d[2];
  p.duv = L.d[3];
  p.dvv = L.d[4];
  p.duu_c = L.has_c ? L.c[0] : L.d[2];
  p.duv_c = L.has_c ? L.c[1] : L.d[3];
  p.dvv_c = L.has_c ? L.c[2] : L.d[4];
  p.depth = L.exp;
  p.level = L.level;
  p.exact = true;
  p.error_bound = 0;
  p.normal_at_ev = Vec3(0, 0, 0);
  if (L.at_ev) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    p.at_ev = true;
    p.normal_at_ev = L.normal;
    p.Du = p.Dv = p.Duu = p.Duv = p.Dvv = Vec3(nan, nan, nan);
  } else {
    p.at_ev = false;
    if (L.exp >= -250 && L.exp <= 250) {  // exact power-of-two factors, f1 * f1 finite
      const double f1 = pow2(L.exp), f2 = f1 * f1;
      p.Du = f1 * p.du;
      p.Dv = f1 * p.dv;
      p.Duu = f2 * p.duu;
      p.Duv = f2 * p.duv;
      p.Dvv = f2 * p.dvv;
    } else {
      p.Du = ldexp3(p.du, L.exp);
      p.Dv = ldexp3(p.dv, L.exp);
      p.Duu = ldexp3(p.duu, 2 * L.exp);
      p.Duv = ldexp3(p.duv, 2 * L.exp);
      p.Dvv = ldexp3(p.dvv, 2 * L.exp);
    }
    // Components are never NaN here, so one sum tells whether any saturated.
    const Vec3 sum = p.Du + p.Dv + p.Duu + p.Duv + p.Dvv;
    const double a = std::abs(sum[0]) + std::abs(sum[1]) + std::abs(sum[2]);
    p.overflow = !std::isfinite(a);
  }
}

}  // namespace subdiv::patch
