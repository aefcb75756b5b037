// bspline_patch: the uniform bicubic B-spline patch, the limit surface of Catmull-Clark
// on a regular quad (every corner interior with valence 4, all neighbours quads).
//
// Control points are a 4x4 grid P[j][i] (row j along v, column i along u), flattened as
// index 4 * j + i; the patch's corners (0,0), (1,0), (1,1), (0,1) are the grid points
// 5, 6, 10, 9.
#pragma once

#include "mesh/mesh.h"

#include <array>

namespace subdiv {

// Uniform cubic B-spline basis on [0, 1] and its first two derivatives.
void cubic_bspline_basis(double t, double b[4], double db[4], double d2b[4]);

// The 16 tensor-product weights and their partial derivatives at (u, v).
struct BicubicWeights {
  std::array<double, 16> w, wu, wv, wuu, wuv, wvv;
};
BicubicWeights bicubic_bspline_weights(double u, double v);

struct PatchValue {
  Vec3 P, Du, Dv, Duu, Duv, Dvv;
};

// Evaluate the patch with control points cp (16, grid order) at (u, v).
PatchValue eval_bspline_patch(const Vec3* cp, double u, double v);

}  // namespace subdiv
