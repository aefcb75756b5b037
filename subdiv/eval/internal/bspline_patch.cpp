#include "subdiv/eval/internal/bspline_patch.h"

namespace subdiv {

void cubic_bspline_basis(double t, double b[4], double db[4], double d2b[4]) {
  const double s = 1.0 - t, t2 = t * t, t3 = t2 * t;
  b[0] = s * s * s / 6.0;
  b[1] = (3.0 * t3 - 6.0 * t2 + 4.0) / 6.0;
  b[2] = (-3.0 * t3 + 3.0 * t2 + 3.0 * t + 1.0) / 6.0;
  b[3] = t3 / 6.0;
  db[0] = -0.5 * s * s;
  db[1] = 1.5 * t2 - 2.0 * t;
  db[2] = -1.5 * t2 + t + 0.5;
  db[3] = 0.5 * t2;
  d2b[0] = s;
  d2b[1] = 3.0 * t - 2.0;
  d2b[2] = -3.0 * t + 1.0;
  d2b[3] = t;
}

BicubicWeights bicubic_bspline_weights(double u, double v) {
  double bu[4], dbu[4], d2bu[4], bv[4], dbv[4], d2bv[4];
  cubic_bspline_basis(u, bu, dbu, d2bu);
  cubic_bspline_basis(v, bv, dbv, d2bv);
  BicubicWeights W;
  for (int j = 0; j < 4; ++j)
    for (int i = 0; i < 4; ++i) {
      const int k = 4 * j + i;
      W.w[k] = bu[i] * bv[j];
      W.wu[k] = dbu[i] * bv[j];
      W.wv[k] = bu[i] * dbv[j];
      W.wuu[k] = d2bu[i] * bv[j];
      W.wuv[k] = dbu[i] * dbv[j];
      W.wvv[k] = bu[i] * d2bv[j];
    }
  return W;
}

// Hot in evaluation: also compiled for AVX2 + FMA, picked at load time where the CPU has it.
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
__attribute__((target_clones("arch=x86-64-v3", "default")))
#endif
PatchValue
eval_bspline_patch(const Vec3* cp, double u, double v) {
  double bu[4], dbu[4], d2bu[4], bv[4], dbv[4], d2bv[4];
  cubic_bspline_basis(u, bu, dbu, d2bu);
  cubic_bspline_basis(v, bv, dbv, d2bv);
  // Contract along u first (rows r0: value, r1: d/du, r2: d2/du2), then along v; plain
  // arrays so that the compiler vectorizes.
  const double* c = cp[0].data();  // Vec3 is three contiguous doubles
  double out[6][3] = {};
  for (int j = 0; j < 4; ++j) {
    double r0[3] = {0, 0, 0}, r1[3] = {0, 0, 0}, r2[3] = {0, 0, 0};
    for (int i = 0; i < 4; ++i)
      for (int k = 0; k < 3; ++k) {
        const double p = c[3 * (4 * j + i) + k];
        r0[k] += bu[i] * p;
        r1[k] += dbu[i] * p;
        r2[k] += d2bu[i] * p;
      }
    for (int k = 0; k < 3; ++k) {
      out[0][k] += bv[j] * r0[k];
      out[1][k] += bv[j] * r1[k];
      out[2][k] += dbv[j] * r0[k];
      out[3][k] += bv[j] * r2[k];
      out[4][k] += dbv[j] * r1[k];
      out[5][k] += d2bv[j] * r0[k];
    }
  }
  auto vec = [&](int r) { return Vec3(out[r][0], out[r][1], out[r][2]); };
  return PatchValue{vec(0), vec(1), vec(2), vec(3), vec(4), vec(5)};
}

}  // namespace subdiv
