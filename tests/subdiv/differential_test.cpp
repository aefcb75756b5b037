// differential(): normals, fundamental forms and curvatures against closed-form values on
// analytic surfaces (sphere, cylinder, saddle, torus), invariance under reparameterization
// (the sub-tile scaling the evaluator applies near an EV), and the EV / overflow flags.
#include "subdiv/eval/differential.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>

using subdiv::Differential;
using subdiv::LimitPoint;
using subdiv::Vec3;

namespace {

struct Derivs {
  Vec3 p, u, v, uu, uv, vv;
};

// A LimitPoint whose sub-tile derivatives are those of `f` at (u, v), in a tile of depth
// `depth` (the sub-tile parameter is 2^depth times finer: d = D / 2^depth, dd = DD / 4^depth).
LimitPoint make_point(const Derivs& f, int depth = 0) {
  LimitPoint lp;
  lp.P = f.p;
  lp.Du = f.u, lp.Dv = f.v, lp.Duu = f.uu, lp.Duv = f.uv, lp.Dvv = f.vv;
  lp.depth = depth;
  lp.du = f.u * std::ldexp(1.0, -depth);
  lp.dv = f.v * std::ldexp(1.0, -depth);
  lp.duu = f.uu * std::ldexp(1.0, -2 * depth);
  lp.duv = f.uv * std::ldexp(1.0, -2 * depth);
  lp.dvv = f.vv * std::ldexp(1.0, -2 * depth);
  return lp;
}

// Sphere of radius r, (theta, phi): outward normal for theta in (0, pi).
Derivs sphere(double r, double t, double f) {
  double st = std::sin(t), ct = std::cos(t), sf = std::sin(f), cf = std::cos(f);
  Derivs d;
  d.p = r * Vec3(st * cf, st * sf, ct);
  d.u = r * Vec3(ct * cf, ct * sf, -st);
  d.v = r * Vec3(-st * sf, st * cf, 0);
  d.uu = r * Vec3(-st * cf, -st * sf, -ct);
  d.uv = r * Vec3(-ct * sf, ct * cf, 0);
  d.vv = r * Vec3(-st * cf, -st * sf, 0);
  return d;
}

// Cylinder of radius r around z, (theta, z): outward normal.
Derivs cylinder(double r, double t, double z) {
  Derivs d;
  d.p = Vec3(r * std::cos(t), r * std::sin(t), z);
  d.u = Vec3(-r * std::sin(t), r * std::cos(t), 0);
  d.v = Vec3(0, 0, 1);
  d.uu = Vec3(-r * std::cos(t), -r * std::sin(t), 0);
  d.uv = Vec3(0, 0, 0);
  d.vv = Vec3(0, 0, 0);
  return d;
}

// Saddle z = x^2 - y^2 as a graph over (x, y): normal has positive z.
Derivs saddle(double x, double y) {
  Derivs d;
  d.p = Vec3(x, y, x * x - y * y);
  d.u = Vec3(1, 0, 2 * x);
  d.v = Vec3(0, 1, -2 * y);
  d.uu = Vec3(0, 0, 2);
  d.uv = Vec3(0, 0, 0);
  d.vv = Vec3(0, 0, -2);
  return d;
}

// Torus, ring radius R, tube radius r, (u around z, v around the tube): outward normal.
Derivs torus(double R, double r, double u, double v) {
  double cu = std::cos(u), su = std::sin(u), cv = std::cos(v), sv = std::sin(v);
  double w = R + r * cv;
  Derivs d;
  d.p = Vec3(w * cu, w * su, r * sv);
  d.u = Vec3(-w * su, w * cu, 0);
  d.v = Vec3(-r * sv * cu, -r * sv * su, r * cv);
  d.uu = Vec3(-w * cu, -w * su, 0);
  d.uv = Vec3(r * sv * su, -r * sv * cu, 0);
  d.vv = Vec3(-r * cv * cu, -r * cv * su, -r * sv);
  return d;
}

// An affine reparameterization x(a u + b v, c u + e v) with a skewed, non-unit Jacobian.
Derivs reparam(const Derivs& f, double a, double b, double c, double e) {
  Derivs g;
  g.p = f.p;
  g.u = a * f.u + c * f.v;
  g.v = b * f.u + e * f.v;
  g.uu = a * a * f.uu + 2 * a * c * f.uv + c * c * f.vv;
  g.uv = a * b * f.uu + (a * e + b * c) * f.uv + c * e * f.vv;
  g.vv = b * b * f.uu + 2 * b * e * f.uv + e * e * f.vv;
  return g;
}

double parallel_error(const Vec3& a, const Vec3& b) {  // 0 when a = +-b (unit vectors)
  return std::min((a - b).norm(), (a + b).norm());
}

}  // namespace

TEST(Differential, SphereOutwardHasPositiveMeanCurvature) {
  for (double r : {0.5, 1.0, 3.0}) {
    for (double t : {0.3, 1.2, 2.5}) {
      for (double f : {0.0, 1.0, 4.0}) {
        Derivs s = sphere(r, t, f);
        Differential d = subdiv::differential(make_point(s));
        EXPECT_NEAR((d.normal - s.p / r).norm(), 0, 1e-14);
        EXPECT_NEAR(d.H, 1 / r, 1e-13 / r);
        EXPECT_NEAR(d.K, 1 / (r * r), 1e-13 / (r * r));
        EXPECT_NEAR(d.k1, 1 / r, 1e-7 / r);  // umbilic: k1 - k2 ~ sqrt(eps)
        EXPECT_NEAR(d.k2, 1 / r, 1e-7 / r);
        EXPECT_GE(d.k1, d.k2);
        EXPECT_NEAR(d.E, r * r, 1e-13 * r * r);
        EXPECT_NEAR(d.F, 0, 1e-13 * r * r);
        EXPECT_NEAR(d.G, r * r * std::sin(t) * std::sin(t), 1e-13 * r * r);
        EXPECT_NEAR(d.L, -r, 1e-13 * r);  // duu . n
        EXPECT_NEAR(d.N, -r * std::sin(t) * std::sin(t), 1e-13 * r);
        EXPECT_FALSE(d.overflow);
        EXPECT_FALSE(d.undefined_at_ev);
      }
    }
  }
}

TEST(Differential, ReversedOrientationFlipsNormalAndMeanCurvature) {
  Derivs s = sphere(2.0, 1.0, 0.5);
  Derivs flipped = reparam(s, 0, 1, 1, 0);  // swap u and v: clockwise
  Differential d = subdiv::differential(make_point(flipped));
  EXPECT_NEAR((d.normal + s.p / 2.0).norm(), 0, 1e-14);
  EXPECT_NEAR(d.H, -0.5, 1e-14);
  EXPECT_NEAR(d.K, 0.25, 1e-14);
}

TEST(Differential, CylinderPrincipalDirections) {
  const double r = 0.7;
  for (double t : {0.0, 0.9, 3.0}) {
    Derivs c = cylinder(r, t, 0.3);
    Differential d = subdiv::differential(make_point(c));
    EXPECT_NEAR(d.k1, 1 / r, 1e-14);
    EXPECT_NEAR(d.k2, 0, 1e-14);
    EXPECT_NEAR(d.H, 0.5 / r, 1e-14);
    EXPECT_NEAR(d.K, 0, 1e-14);
    EXPECT_NEAR(parallel_error(d.dir1, c.u / r), 0, 1e-14);
    EXPECT_NEAR(parallel_error(d.dir2, Vec3(0, 0, 1)), 0, 1e-14);
    EXPECT_NEAR(OpenMesh::dot(d.dir1, d.normal), 0, 1e-15);
    EXPECT_NEAR((OpenMesh::cross(d.dir1, d.dir2) - d.normal).norm(), 0, 1e-14);
  }
}

TEST(Differential, SaddleMatchesGraphFormulas) {
  for (double x : {0.0, 0.4, -1.3}) {
    for (double y : {0.0, 0.25, 2.0}) {
      Differential d = subdiv::differential(make_point(saddle(x, y)));
      // Graph z = f(x, y): f_x = 2x, f_y = -2y, f_xx = 2, f_yy = -2, f_xy = 0.
      double fx = 2 * x, fy = -2 * y, fxx = 2, fyy = -2;
      double w2 = 1 + fx * fx + fy * fy, w = std::sqrt(w2);
      double K = fxx * fyy / (w2 * w2);
      double H = -((1 + fx * fx) * fyy + (1 + fy * fy) * fxx) / (2 * w2 * w);
      EXPECT_NEAR(d.K, K, 1e-13);
      EXPECT_NEAR(d.H, H, 1e-13);
      EXPECT_NEAR(d.k1 + d.k2, 2 * H, 1e-13);
      EXPECT_NEAR(d.k1 * d.k2, K, 1e-13);
      EXPECT_NEAR((d.normal - Vec3(-fx, -fy, 1) / w).norm(), 0, 1e-14);
      if (x == 0 && y == 0) {  // k = +-2; with H > 0 outward, k1 = 2 bends down along y
        EXPECT_NEAR(d.k1, 2, 1e-14);
        EXPECT_NEAR(d.k2, -2, 1e-14);
        EXPECT_NEAR(parallel_error(d.dir1, Vec3(0, 1, 0)), 0, 1e-14);
        EXPECT_NEAR(parallel_error(d.dir2, Vec3(1, 0, 0)), 0, 1e-14);
      }
    }
  }
}

TEST(Differential, TorusClosedForm) {
  const double R = 2.0, r = 0.5;
  for (double u : {0.0, 1.1}) {
    for (double v : {0.0, 0.8, M_PI / 2, 2.0, M_PI}) {
      Derivs t = torus(R, r, u, v);
      Differential d = subdiv::differential(make_point(t));
      double w = R + r * std::cos(v);
      double k_tube = 1 / r, k_ring = std::cos(v) / w;
      EXPECT_NEAR(d.K, k_tube * k_ring, 1e-13);
      EXPECT_NEAR(d.H, 0.5 * (k_tube + k_ring), 1e-13);
      EXPECT_NEAR(d.k1, k_tube, 1e-13);
      EXPECT_NEAR(d.k2, k_ring, 1e-13);
      EXPECT_NEAR(parallel_error(d.dir1, t.v / r), 0, 1e-12);
      EXPECT_NEAR(parallel_error(d.dir2, t.u / w), 0, 1e-12);
      Vec3 outward(std::cos(u) * std::cos(v), std::sin(u) * std::cos(v), std::sin(v));
      EXPECT_NEAR((d.normal - outward).norm(), 0, 1e-14);
    }
  }
}

TEST(Differential, InvariantUnderSkewedReparameterizationAndDepth) {
  Derivs t = torus(1.5, 0.4, 0.7, 2.2);
  Differential ref = subdiv::differential(make_point(t));
  Derivs g = reparam(t, 0.3, -1.7, 2.1, 0.9);
  for (int depth : {0, 10, 200, 500}) {
    Differential d = subdiv::differential(make_point(g, depth));
    EXPECT_NEAR(d.K, ref.K, 1e-12 * std::abs(ref.K)) << depth;
    EXPECT_NEAR(d.H, ref.H, 1e-12 * std::abs(ref.H)) << depth;
    EXPECT_NEAR(d.k1, ref.k1, 1e-12 * std::abs(ref.k1)) << depth;
    EXPECT_NEAR(d.k2, ref.k2, 1e-12 * std::abs(ref.k1)) << depth;
    EXPECT_NEAR(parallel_error(d.dir1, ref.dir1), 0, 1e-12) << depth;
    EXPECT_NEAR((d.normal - ref.normal).norm(), 0, 1e-14) << depth;
    EXPECT_FALSE(d.overflow);
  }
}

TEST(Differential, TinySphereSaturatesGaussianCurvatureWithFlag) {
  // r = 1e-200: H = 1e200 representable, K = 1e400 is not.
  const double r = 1e-200;
  Differential d = subdiv::differential(make_point(sphere(r, 1.0, 0.3)));
  EXPECT_NEAR(d.H * r, 1.0, 1e-13);
  EXPECT_NEAR(d.k1 * r, 1.0, 1e-7);
  EXPECT_TRUE(std::isinf(d.K) && d.K > 0);
  EXPECT_TRUE(d.overflow);
  EXPECT_FALSE(std::isnan(d.H) || std::isnan(d.k2));
  // r = 1e-100: everything representable, nothing flagged.
  Differential e = subdiv::differential(make_point(sphere(1e-100, 1.0, 0.3)));
  EXPECT_NEAR(e.K * 1e-200, 1.0, 1e-12);
  EXPECT_FALSE(e.overflow);
}

TEST(Differential, HugeCurvatureFromSubTileScalingSaturatesWithSign) {
  // Second derivatives much larger than the first squared: saddle with du, dv ~ 2^-600.
  Derivs s = saddle(0, 0);
  LimitPoint lp = make_point(s);
  lp.du = s.u * std::ldexp(1.0, -600);
  lp.dv = s.v * std::ldexp(1.0, -600);
  Differential d = subdiv::differential(lp);  // true k = +-2 * 2^1200
  EXPECT_TRUE(d.overflow);
  EXPECT_EQ(d.k1, std::numeric_limits<double>::infinity());
  EXPECT_EQ(d.k2, -std::numeric_limits<double>::infinity());
  EXPECT_EQ(d.K, -std::numeric_limits<double>::infinity());
  EXPECT_EQ(d.H, 0.0);
  EXPECT_NEAR((d.normal - Vec3(0, 0, 1)).norm(), 0, 1e-15);
}

TEST(Differential, AtExtraordinaryVertexCurvatureIsUndefined) {
  LimitPoint lp = make_point(sphere(1.0, 0.5, 0.5));
  lp.at_ev = true;
  lp.normal_at_ev = Vec3(0, 0, 2);
  Differential d = subdiv::differential(lp);
  EXPECT_TRUE(d.undefined_at_ev);
  EXPECT_TRUE(std::isnan(d.K) && std::isnan(d.H) && std::isnan(d.k1) && std::isnan(d.k2));
  EXPECT_NEAR((d.normal - Vec3(0, 0, 1)).norm(), 0, 1e-15);
  EXPECT_NEAR(OpenMesh::dot(d.tangent_u, d.normal), 0, 1e-15);
  EXPECT_NEAR(d.tangent_u.norm(), 1, 1e-15);
  EXPECT_NEAR((OpenMesh::cross(d.tangent_u, d.tangent_v) - d.normal).norm(), 0, 1e-15);
}

TEST(Differential, DegenerateTangentsAreFlaggedNotNaN) {
  LimitPoint lp;  // all zero
  Differential d = subdiv::differential(lp);
  EXPECT_TRUE(d.degenerate);
  EXPECT_FALSE(std::isnan(d.K) || std::isnan(d.H) || std::isnan(d.normal[0]));
  lp.du = Vec3(1, 0, 0);
  lp.dv = Vec3(2, 0, 0);  // parallel
  d = subdiv::differential(lp);
  EXPECT_TRUE(d.degenerate);
  EXPECT_FALSE(std::isnan(d.K));
}

TEST(Differential, PlaneHasZeroCurvature) {
  LimitPoint lp;
  lp.du = Vec3(1e-30, 2e-30, 0);
  lp.dv = Vec3(-3e-30, 0.5e-30, 0);
  Differential d = subdiv::differential(lp);
  EXPECT_EQ(d.K, 0.0);
  EXPECT_EQ(d.H, 0.0);
  EXPECT_NEAR((d.normal - Vec3(0, 0, 1)).norm(), 0, 1e-15);
}

TEST(Differential, UsesCurvatureSafeSecondDerivativesWhenGiven) {
  // duu_c.. = duu.. plus tangential multiples of du, dv: same curvature; and they take
  // precedence over duu.. (here made inconsistent on purpose).
  Derivs t = torus(2.0, 0.5, 0.4, 1.1);
  Differential ref = subdiv::differential(make_point(t));
  LimitPoint lp = make_point(t);
  lp.duu_c = lp.duu + 3.0 * lp.du - 2.0 * lp.dv;
  lp.duv_c = lp.duv - 0.5 * lp.du;
  lp.dvv_c = lp.dvv + 7.0 * lp.dv;
  lp.duu = lp.duv = lp.dvv = Vec3(0, 0, 0);
  Differential d = subdiv::differential(lp);
  EXPECT_NEAR(d.K, ref.K, 1e-13);
  EXPECT_NEAR(d.H, ref.H, 1e-13);
  EXPECT_NEAR(d.k1, ref.k1, 1e-13);
  EXPECT_NEAR(d.k2, ref.k2, 1e-13);
  EXPECT_NEAR(parallel_error(d.dir1, ref.dir1), 0, 1e-12);
}
