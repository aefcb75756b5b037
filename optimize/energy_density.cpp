#include "optimize/energy_density.h"

#include <ceres/jet.h>

#include <algorithm>
#include <cmath>

namespace subdiv::optimize {

namespace {

using OpenMesh::cross;
using OpenMesh::dot;

// Power-of-two scale that brings the first derivatives to about 1.
double unit_scale(const PointJet& d) {
  double m = 0;
  for (int c = 1; c <= 2; ++c)
    for (int k = 0; k < 3; ++k) m = std::max(m, std::abs(d[c][k]));
  if (!(m > 0) || !std::isfinite(m)) return 1.0;
  return std::ldexp(1.0, -std::ilogb(m));
}

// The quantities of the Willmore and thin-plate densities and their gradients.
struct Forms {
  Vec3 N, n;
  double J, E, F, G, l, m, nn, S, Q;
  // gradients, by PointJet slot (slot 0, P, unused)
  PointJet dJ, dS, dQ;
};

Forms forms(const PointJet& d) {
  const Vec3 &a = d[1], &b = d[2], &uu = d[3], &uv = d[4], &vv = d[5];
  Forms f;
  f.N = cross(a, b);
  f.J = f.N.norm();
  f.n = f.N / f.J;
  f.E = dot(a, a), f.F = dot(a, b), f.G = dot(b, b);
  f.l = dot(uu, f.N), f.m = dot(uv, f.N), f.nn = dot(vv, f.N);
  f.S = f.E * f.nn - 2 * f.F * f.m + f.G * f.l;
  f.Q = f.l * f.nn - f.m * f.m;
  const Vec3 z(0, 0, 0);
  // d(x.N)/da = b x x, d(x.N)/db = x x a
  const Vec3 la = cross(b, uu), lb = cross(uu, a), ma = cross(b, uv), mb = cross(uv, a), na = cross(b, vv),
             nb = cross(vv, a);
  f.dJ = {z, cross(b, f.n), cross(f.n, a), z, z, z};
  f.dS = {z,
          2 * f.nn * a - 2 * f.m * b + f.E * na - 2 * f.F * ma + f.G * la,
          -2 * f.m * a + 2 * f.l * b + f.E * nb - 2 * f.F * mb + f.G * lb,
          f.G * f.N,
          -2 * f.F * f.N,
          f.E * f.N};
  f.dQ = {
      z,        f.nn * la + f.l * na - 2 * f.m * ma, f.nn * lb + f.l * nb - 2 * f.m * mb, f.nn * f.N, -2 * f.m * f.N,
      f.l * f.N};
  return f;
}

void axpy(double s, const PointJet& x, PointJet& y, int from = 0) {
  for (int c = from; c < kStencilParts; ++c) y[c] += s * x[c];
}

// sqrt(J) (A11, sqrt2 A12, A22): the shape operator in the frame e1 = a/|a|, e2 = n x e1.
template <class T>
void shape_residual(const T* x, T* out) {
  using std::sqrt;
  auto cr = [](const T* p, const T* q, T* o) {
    o[0] = p[1] * q[2] - p[2] * q[1];
    o[1] = p[2] * q[0] - p[0] * q[2];
    o[2] = p[0] * q[1] - p[1] * q[0];
  };
  auto dt = [](const T* p, const T* q) { return p[0] * q[0] + p[1] * q[1] + p[2] * q[2]; };
  const T *a = x, *b = x + 3, *uu = x + 6, *uv = x + 9, *vv = x + 12;
  T N[3];
  cr(a, b, N);
  const T J = sqrt(dt(N, N));
  const T alpha = sqrt(dt(a, a));
  const T b1 = dt(b, a) / alpha, b2 = J / alpha;
  const T L = dt(uu, N) / J, M = dt(uv, N) / J, Nn = dt(vv, N) / J;
  const T p = T(1) / alpha, q = -b1 / (alpha * b2), r = T(1) / b2;
  const T sJ = sqrt(J);
  out[0] = sJ * p * p * L;
  out[1] = sJ * T(std::sqrt(2.0)) * p * (q * L + r * M);
  out[2] = sJ * (q * q * L + T(2) * q * r * M + r * r * Nn);
}

}  // namespace

Densities densities(const PointJet& d0, const DensityWeights& w, PointJet* grad) {
  Densities out;
  const Vec3 N0 = cross(d0[1], d0[2]);
  out.volume = dot(d0[0], N0) / 3;
  if (grad && w.volume != 0) {
    (*grad)[0] += (w.volume / 3) * N0;
    (*grad)[1] += (w.volume / 3) * cross(d0[2], d0[0]);
    (*grad)[2] += (w.volume / 3) * cross(d0[0], d0[1]);
  }
  const double s = unit_scale(d0);
  PointJet d = d0;
  for (int c = 1; c < kStencilParts; ++c) d[c] *= s;
  const Forms f = forms(d);
  if (!(f.J > 0) || !std::isfinite(f.J) || !std::isfinite(f.S)) {
    out.degenerate = true;
    return out;
  }
  const double inv_s2 = 1 / (s * s);
  out.area = f.J * inv_s2;
  const double J2 = f.J * f.J, J3 = J2 * f.J, J5 = J3 * J2, J6 = J5 * f.J;
  out.willmore = f.S * f.S / (4 * J5);
  out.thinplate = f.S * f.S / J5 - 2 * f.Q / J3;
  if (!grad) return out;
  // area: J(x) = J(s x) / s^2, so dJ/dx = dJ/dy (s x) / s; the others are invariant: dW/dx = s dW/dy.
  PointJet g;
  g.fill(Vec3(0, 0, 0));
  axpy(w.area / s, f.dJ, g, 1);
  if (w.willmore != 0) {
    axpy(w.willmore * s * f.S / (2 * J5), f.dS, g, 1);
    axpy(-w.willmore * s * 5 * f.S * f.S / (4 * J6), f.dJ, g, 1);
  }
  if (w.thinplate != 0) {
    axpy(w.thinplate * s * 2 * f.S / J5, f.dS, g, 1);
    axpy(w.thinplate * s * (-5 * f.S * f.S / J6 + 6 * f.Q / (J3 * f.J)), f.dJ, g, 1);
    axpy(-w.thinplate * s * 2 / J3, f.dQ, g, 1);
  }
  axpy(1.0, g, *grad, 1);
  return out;
}

int residual_count(const DensityWeights& w) { return 3 * (w.area > 0) + (w.willmore > 0) + 3 * (w.thinplate > 0); }

int residuals(const PointJet& d0, const DensityWeights& w, double* r, PointJet* jac, bool* degenerate) {
  const double s = unit_scale(d0);
  PointJet d = d0;
  for (int c = 1; c < kStencilParts; ++c) d[c] *= s;
  const Forms f = forms(d);
  const int count = residual_count(w);
  const Vec3 z(0, 0, 0);
  for (int k = 0; k < count; ++k) {
    r[k] = 0;
    if (jac) jac[k].fill(z);
  }
  *degenerate = !(f.J > 0) || !std::isfinite(f.J) || !std::isfinite(f.S);
  if (*degenerate) return count;
  int k = 0;
  if (w.area > 0) {  // sqrt(w) N / sqrt(J): |r|^2 = w J, and Gauss-Newton sees the normal's turn
    // N(x) = N(s x) / s^2, J likewise, so r(x) = r(y) / s and dr/dx = dr/dy (s x).
    const double sw = std::sqrt(w.area), sJ = std::sqrt(f.J);
    const Vec3 &a = d[1], &b = d[2];
    for (int i = 0; i < 3; ++i, ++k) {
      r[k] = sw * f.N[i] / sJ / s;
      if (!jac) continue;
      Vec3 e(0, 0, 0);
      e[i] = 1;
      const double c0 = sw / sJ, c1 = -0.5 * sw * f.N[i] / (sJ * f.J);
      jac[k][1] = c0 * cross(b, e) + c1 * f.dJ[1];
      jac[k][2] = c0 * cross(e, a) + c1 * f.dJ[2];
    }
  }
  if (w.willmore > 0) {  // S / (2 J^(5/2)), scale invariant: d/dx = s d/dy
    const double sw = std::sqrt(w.willmore), J = f.J, J25 = J * J * std::sqrt(J);
    r[k] = sw * f.S / (2 * J25);
    if (jac) {
      axpy(sw * s / (2 * J25), f.dS, jac[k], 1);
      axpy(-sw * s * 5 * f.S / (4 * J25 * J), f.dJ, jac[k], 1);
    }
    ++k;
  }
  if (w.thinplate > 0) {
    using Jet = ceres::Jet<double, 15>;
    Jet x[15], out[3];
    for (int c = 0; c < 5; ++c)
      for (int i = 0; i < 3; ++i) x[3 * c + i] = Jet(d[c + 1][i], 3 * c + i);
    shape_residual(x, out);
    const double sw = std::sqrt(w.thinplate);
    for (int j = 0; j < 3; ++j, ++k) {
      r[k] = sw * out[j].a;
      if (!std::isfinite(r[k])) *degenerate = true;
      if (jac)
        for (int c = 0; c < 5; ++c)
          for (int i = 0; i < 3; ++i) jac[k][c + 1][i] = sw * s * out[j].v[3 * c + i];
    }
  }
  return count;
}

}  // namespace subdiv::optimize
