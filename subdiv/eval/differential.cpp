#include "subdiv/eval/differential.h"

#include "subdiv/eval/internal/pow2.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace subdiv {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double max_abs(const Vec3& a) { return std::max({std::abs(a[0]), std::abs(a[1]), std::abs(a[2])}); }

using patch::ldexp3;

// Binary exponent of the largest component, so that ldexp(v, -exponent) has components
// of magnitude < 2 and at least one >= 1. Scaling by a power of two is exact.
int scale_exponent(double m) { return std::ilogb(m); }

// Any unit vector perpendicular to the unit vector n.
Vec3 any_perpendicular(const Vec3& n) {
  Vec3 axis = std::abs(n[0]) < 0.9 ? Vec3(1, 0, 0) : Vec3(0, 1, 0);
  Vec3 t = axis - OpenMesh::dot(axis, n) * n;
  return t / t.norm();
}

void set_curvature_undefined(Differential& d) {
  d.E = d.F = d.G = d.L = d.M = d.N = kNaN;
  d.K = d.H = d.k1 = d.k2 = kNaN;
  d.dir1 = d.dir2 = Vec3(kNaN, kNaN, kNaN);
}

}  // namespace

// Numerics: the first and second derivatives are scaled by powers of two (exact) before
// any product is formed, the shape operator is taken in an orthonormal tangent frame
// (a symmetric 2x2 matrix, whose eigenvalues k = H +- sqrt(((a-c)/2)^2 + b^2) need no
// cancelling H^2 - K), and the scale factor is applied last in the log domain: curvature
// whose true magnitude exceeds the double range saturates to +-inf with `overflow` set.
Differential differential(const LimitPoint& p) {
  Differential d;
  if (p.at_ev) {
    // The tangent plane exists (normal from the eigenvectors); curvature does not.
    d.undefined_at_ev = true;
    Vec3 n = p.normal_at_ev;
    double len = n.norm();
    d.normal = len > 0 && std::isfinite(len) ? n / len : Vec3(0, 0, 0);
    if (len > 0 && std::isfinite(len)) {
      Vec3 t = p.du - OpenMesh::dot(p.du, d.normal) * d.normal;
      double tl = t.norm();
      d.tangent_u = tl > 0 && std::isfinite(tl) ? t / tl : any_perpendicular(d.normal);
      d.tangent_v = OpenMesh::cross(d.normal, d.tangent_u);
    }
    set_curvature_undefined(d);
    return d;
  }

  // Second derivatives for curvature: the EV-safe ones (tangential part removed) when the
  // evaluator provides them; they have the same normal components, so if all are zero the
  // surface is flat to second order either way.
  const bool have_c = max_abs(p.duu_c) > 0 || max_abs(p.duv_c) > 0 || max_abs(p.dvv_c) > 0;
  const Vec3& xuu = have_c ? p.duu_c : p.duu;
  const Vec3& xuv = have_c ? p.duv_c : p.duv;
  const Vec3& xvv = have_c ? p.dvv_c : p.dvv;
  // Scale first and second derivatives separately by powers of two.
  const double m1 = std::max(max_abs(p.du), max_abs(p.dv));
  const double m2 = std::max({max_abs(xuu), max_abs(xuv), max_abs(xvv)});
  if (!(m1 > 0) || !std::isfinite(m1) || !std::isfinite(m2)) {
    d.degenerate = true;
    return d;
  }
  const int e1 = scale_exponent(m1);
  const Vec3 a = ldexp3(p.du, -e1), b = ldexp3(p.dv, -e1);
  Vec3 c = OpenMesh::cross(a, b);
  const double clen = c.norm();
  if (!(clen > 0)) {
    d.degenerate = true;
    return d;
  }
  const Vec3 n = c / clen;
  d.normal = n;
  d.tangent_u = a / a.norm();
  d.tangent_v = OpenMesh::cross(n, d.tangent_u);

  // True fundamental forms in the sub-tile's parameterization (for reporting only).
  d.E = OpenMesh::dot(p.du, p.du);
  d.F = OpenMesh::dot(p.du, p.dv);
  d.G = OpenMesh::dot(p.dv, p.dv);
  d.L = OpenMesh::dot(xuu, n);
  d.M = OpenMesh::dot(xuv, n);
  d.N = OpenMesh::dot(xvv, n);

  if (m2 == 0) {  // planar to second order
    d.dir1 = d.tangent_u;
    d.dir2 = d.tangent_v;
    return d;
  }
  const int e2 = scale_exponent(m2);
  const double l = OpenMesh::dot(ldexp3(xuu, -e2), n);
  const double m = OpenMesh::dot(ldexp3(xuv, -e2), n);
  const double nn = OpenMesh::dot(ldexp3(xvv, -e2), n);

  // Jacobian in the orthonormal frame (t_u, t_v): x_u = A11 t_u, x_v = A12 t_u + A22 t_v.
  const double A11 = a.norm();
  const double A12 = OpenMesh::dot(b, d.tangent_u);
  const double A22 = OpenMesh::dot(b, d.tangent_v);
  if (!(std::abs(A22) > 1e-13 * A11)) {  // du, dv parallel to rounding: no curvature from this chart
    d.degenerate = true;
    d.dir1 = d.tangent_u;
    d.dir2 = d.tangent_v;
    return d;
  }
  // W = A^-T II A^-1 with A = [[A11, A12], [0, A22]]; A^-1 = [[i11, i12], [0, i22]].
  const double i11 = 1 / A11, i22 = 1 / A22, i12 = -A12 / (A11 * A22);
  // II A^-1
  const double x11 = l * i11, x12 = l * i12 + m * i22;
  const double x21 = m * i11, x22 = m * i12 + nn * i22;
  // A^-T (II A^-1); negated so that H > 0 on an outward sphere.
  const double s11 = -(i11 * x11);
  const double s12 = -(i11 * x12);
  const double s22 = -(i12 * x12 + i22 * x22);
  (void)x21;  // symmetric: (A^-T II A^-1)_21 == _12

  const double mean = 0.5 * (s11 + s22);
  const double rad = std::hypot(0.5 * (s11 - s22), s12);
  const double k1s = mean + rad, k2s = mean - rad;
  const double theta = rad > 0 ? 0.5 * std::atan2(2 * s12, s11 - s22) : 0.0;
  d.dir1 = std::cos(theta) * d.tangent_u + std::sin(theta) * d.tangent_v;
  d.dir2 = OpenMesh::cross(n, d.dir1);

  // Undo the scaling: curvature = scaled curvature * 2^(e2 - 2 e1); ldexp saturates to inf.
  const int s = e2 - 2 * e1;
  d.k1 = std::ldexp(k1s, s);
  d.k2 = std::ldexp(k2s, s);
  d.H = std::ldexp(mean, s);
  d.K = std::ldexp(k1s * k2s, 2 * s);
  d.overflow = std::isinf(d.k1) || std::isinf(d.k2) || std::isinf(d.H) || std::isinf(d.K);
  return d;
}

}  // namespace subdiv
