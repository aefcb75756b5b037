#include "subdiv/eval/internal/stam_patch.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace subdiv::patch {

StamPatch make_stam_patch(const StamEigen& E, const std::vector<Vec3>& C0) {
  StamPatch sp;
  sp.E = &E;
  const int T = E.n_terms(), K = E.size;
  sp.coef.assign(T, Vec3(0, 0, 0));
  for (int t = 0; t < T; ++t)
    for (int j = 0; j < K; ++j) sp.coef[t] += E.proj(t, j) * C0[j];
  sp.cp.resize(kCachedLevels * 3 * 16);
  std::vector<Vec3> X = C0, Y(K);
  for (int n = 1; n <= kCachedLevels; ++n) {
    for (int k = 1; k <= 3; ++k)
      for (int r = 0; r < 16; ++r) {
        Vec3 p(0, 0, 0);
        for (int j = 0; j < K; ++j) p += E.pick[k](r, j) * X[j];
        sp.cp[((n - 1) * 3 + (k - 1)) * 16 + r] = p;
      }
    for (int i = 0; i < K; ++i) {
      Vec3 p(0, 0, 0);
      for (int j = 0; j < K; ++j) p += E.A(i, j) * X[j];
      Y[i] = p;
    }
    std::swap(X, Y);
  }
  // Orientation of the eigen tangents relative to the parameterization, from the
  // characteristic map on sub-patch 2 (any point of it gives the same sign).
  const BicubicWeights B = bicubic_bspline_weights(0.5, 0.5);
  const int tc = E.tangent_terms[0], ts = E.tangent_terms[1];
  double ac = 0, as = 0, bc = 0, bs = 0;
  for (int r = 0; r < 16; ++r) {
    ac += E.pick_terms[2](r, tc) * B.wu[r];
    as += E.pick_terms[2](r, ts) * B.wu[r];
    bc += E.pick_terms[2](r, tc) * B.wv[r];
    bs += E.pick_terms[2](r, ts) * B.wv[r];
  }
  sp.orientation = (ac * bs - as * bc) >= 0 ? 1.0 : -1.0;
  return sp;
}

void align_cached(StamPatch& sp, int rot) {
  sp.aligned_rot = rot;
  sp.cp_aligned.resize(sp.cp.size());
  for (int n = 1; n <= kCachedLevels; ++n)
    for (int k = 1; k <= 3; ++k) {
      const size_t at = ((n - 1) * 3 + (k - 1)) * 16;
      align_grid((k + rot) % 4, &sp.cp[at], &sp.cp_aligned[at]);
    }
}

bool cached_point(const StamPatch& sp, double s, double t, int level, LimitPoint& p) {
  if (sp.cp_aligned.empty() || (s == 0 && t == 0)) return false;
  int e = 0;
  std::frexp(std::max(s, t), &e);
  const int n = std::max(1, 1 - e);
  if (n > kCachedLevels) return false;
  const double a = s * pow2(n - 1), b = t * pow2(n - 1);
  const int qa = a >= 0.5, qb = b >= 0.5;
  const int k = qa ? (qb ? 2 : 1) : 3;
  double x, y, xa, ya;
  to_own(k, 2 * a - qa, 2 * b - qb, x, y);
  from_own((k + sp.aligned_rot) % 4, x, y, xa, ya);
  fill_bspline_point(eval_bspline_patch(&sp.cp_aligned[((n - 1) * 3 + (k - 1)) * 16], xa, ya), level + n, p);
  return true;
}

// Stam's evaluation in the patch frame (EV at (0,0)); derivatives are returned rotated by
// a further `rot` quarter turns (the patch frame's rotation relative to the caller's).
Local eval_stam(const StamPatch& sp, double s, double t, int rot) {
  const StamEigen& E = *sp.E;
  Local L;
  if (s == 0 && t == 0) {
    L.at_ev = true;
    L.P = sp.coef[E.constant_term];
    const Vec3 t1 = sp.coef[E.tangent_terms[0]], t2 = sp.orientation * sp.coef[E.tangent_terms[1]];
    L.d[0] = t1;
    L.d[1] = t2;
    const double nan = std::numeric_limits<double>::quiet_NaN();
    for (int i = 2; i < 5; ++i) L.d[i] = Vec3(nan, nan, nan);
    rotate_to_aligned(L, rot);
    Vec3 n = OpenMesh::cross(t1, t2);
    const double len = n.norm();
    L.normal = len > 0 ? n / len : Vec3(0, 0, 0);
    return L;
  }
  int e = 0;
  std::frexp(std::max(s, t), &e);
  const int n = std::max(1, 1 - e);
  const double a = n <= 1000 ? s * pow2(n - 1) : std::ldexp(s, n - 1);
  const double b = n <= 1000 ? t * pow2(n - 1) : std::ldexp(t, n - 1);
  const int qa = a >= 0.5, qb = b >= 0.5;
  const int k = qa ? (qb ? 2 : 1) : 3;
  double x, y;
  to_own(k, 2 * a - qa, 2 * b - qb, x, y);
  if (n <= kCachedLevels) {
    L = from_patch(eval_bspline_patch(&sp.cp[((n - 1) * 3 + (k - 1)) * 16], x, y));
    L.exp = n;
  } else {
    // P = sum_t f_t(m) phi_t c_t. Derivatives in a parameterization scaled by 2^-shift
    // so that first and second derivatives stay representable (shift balances both).
    const int m = n - 1;
    const int shift = static_cast<int>(std::lround(-2.0 * m * std::log2(E.lambda) / 3.0));
    const BicubicWeights B = bicubic_bspline_weights(x, y);
    const Eigen::MatrixXd& W = E.pick_terms[k];
    L.P = sp.coef[E.constant_term];
    for (int i = 0; i < 5; ++i) L.d[i] = Vec3(0, 0, 0);
    const double ln2 = std::log(2.0);
    // The subdominant (tangent) terms are kept apart: their second-derivative part is
    // tangential (in span(c_cos, c_sin)) and much larger than the normal part deep down.
    // Per term: position factor f, first-derivative factor f 2^shift, second f 4^shift,
    // each from its own exp() so that none underflows before it is scaled.
    const int tc = E.tangent_terms[0], ts = E.tangent_terms[1];
    double tan1[2][2] = {{0, 0}, {0, 0}}, tan2[3][2] = {{0, 0}, {0, 0}, {0, 0}}, tan2s[3][2] = {{0, 0}, {0, 0}, {0, 0}};
    Vec3 Rs_scaled(0, 0, 0), Rt_scaled(0, 0, 0);  // rest of the first derivatives, times 2^shift
    for (int tt = 0; tt < E.n_terms(); ++tt) {
      if (tt == E.constant_term) continue;
      const double l = E.term_lambda[tt];
      const bool jordan = E.term_jordan[tt];
      const int power = jordan ? m - 1 : m;
      const double lnf = (jordan ? std::log(double(m)) : 0.0) + power * std::log(std::abs(l));
      const double sign = (l < 0 && (power & 1)) ? -1.0 : 1.0;
      const double g0 = sign * std::exp(lnf), g1 = sign * std::exp(lnf + shift * ln2),
                   g2 = sign * std::exp(lnf + 2 * shift * ln2);
      const double* w = W.col(tt).data();
      double v0 = 0, v1 = 0, v2 = 0, v3 = 0, v4 = 0, v5 = 0;
      for (int r = 0; r < 16; ++r) {
        v0 += w[r] * B.w[r];
        v1 += w[r] * B.wu[r];
        v2 += w[r] * B.wv[r];
        v3 += w[r] * B.wuu[r];
        v4 += w[r] * B.wuv[r];
        v5 += w[r] * B.wvv[r];
      }
      const Vec3& c = sp.coef[tt];
      L.P += (g0 * v0) * c;
      if (tt == tc || tt == ts) {
        const int k2 = tt == tc ? 0 : 1;
        tan1[0][k2] = g1 * v1;
        tan1[1][k2] = g1 * v2;
        tan2[0][k2] = g2 * v3;
        tan2[1][k2] = g2 * v4;
        tan2[2][k2] = g2 * v5;
        tan2s[0][k2] = g1 * v3;  // tan2 / 2^shift
        tan2s[1][k2] = g1 * v4;
        tan2s[2][k2] = g1 * v5;
        continue;
      }
      L.d[0] += (g1 * v1) * c;
      L.d[1] += (g1 * v2) * c;
      Rs_scaled += (g2 * v1) * c;
      Rt_scaled += (g2 * v2) * c;
      L.d[2] += (g2 * v3) * c;
      L.d[3] += (g2 * v4) * c;
      L.d[4] += (g2 * v5) * c;
    }
    // Now d[] holds the rest R. Curvature second derivatives: R2 - p R_s - q R_t where the
    // tangent part T2 = p Lambda_s + q Lambda_t (solved in the (c_cos, c_sin) coordinates),
    // i.e. d2 - p d_s - q d_t: the same surface in a chart with the same first derivatives.
    // p R_s is formed as (p 2^-shift)(R_s 2^shift): R_s alone can underflow.
    const Vec3 c1 = sp.coef[tc], c2 = sp.coef[ts];
    const double det = tan1[0][0] * tan1[1][1] - tan1[1][0] * tan1[0][1];
    L.has_c = det != 0 && std::isfinite(det);
    for (int i = 0; i < 3; ++i) {
      if (L.has_c) {
        const double b1 = tan2s[i][0], b2 = tan2s[i][1];
        const double p = (b1 * tan1[1][1] - tan1[1][0] * b2) / det, q = (tan1[0][0] * b2 - b1 * tan1[0][1]) / det;
        L.c[i] = L.d[2 + i] - p * Rs_scaled - q * Rt_scaled;
      }
      L.d[2 + i] += tan2[i][0] * c1 + tan2[i][1] * c2;
    }
    L.d[0] += tan1[0][0] * c1 + tan1[0][1] * c2;
    L.d[1] += tan1[1][0] * c1 + tan1[1][1] * c2;
    L.exp = n - shift;
  }
  rotate_to_aligned(L, (k + rot) % 4);
  L.level = n;
  return L;
}

}  // namespace subdiv::patch
