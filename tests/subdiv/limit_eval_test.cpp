// Exact limit evaluation: regular faces against a direct bicubic B-spline evaluation
// (power-basis form, independent of bspline_patch), Stam's method against refinement with
// the subdivision matrix plus limit masks, behaviour at and near extraordinary vertices.
#include "subdiv/eval/internal/bspline_patch.h"
#include "subdiv/eval/limit_eval.h"
#include "subdiv/eval/internal/stam_eigen.h"

#include <gtest/gtest.h>
#include "test_mesh.h"
#include "eval_test_meshes.h"

#include "mesh/primitives.h"

#include <tbb/parallel_for.h>

#include <cmath>
#include <cstring>
#include <random>

using namespace subdiv;

namespace {

using subdiv::test::make_mesh;

// Torus grid nu x nv, face (i, j) = (i,j), (i+1,j), (i+1,j+1), (i,j+1); bumpy so that no
// derivative vanishes by symmetry.
struct Torus {
  int nu = 9, nv = 7;
  std::vector<Vec3> pts;
  Mesh mesh;
  int vid(int i, int j) const { return ((i % nu + nu) % nu) * nv + ((j % nv + nv) % nv); }
  Torus() {
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> jit(-0.05, 0.05);
    std::vector<std::vector<int>> faces;
    for (int i = 0; i < nu; ++i)
      for (int j = 0; j < nv; ++j) {
        const double a = 2 * M_PI * i / nu, b = 2 * M_PI * j / nv, r = 1 + 0.4 * std::cos(b);
        pts.push_back(Vec3(r * std::cos(a) + jit(rng), r * std::sin(a) + jit(rng), 0.4 * std::sin(b) + jit(rng)));
      }
    for (int i = 0; i < nu; ++i)
      for (int j = 0; j < nv; ++j) faces.push_back({vid(i, j), vid(i + 1, j), vid(i + 1, j + 1), vid(i, j + 1)});
    mesh = make_mesh(pts, faces);
  }
};

// Uniform cubic B-spline in power form: b(t) = [1 t t^2 t^3] M / 6.
void power_basis(double t, int deriv, double out[4]) {
  static const double M[4][4] = {{1, 4, 1, 0}, {-3, 0, 3, 0}, {3, -6, 3, 0}, {-1, 3, -3, 1}};
  double mono[4] = {1, t, t * t, t * t * t};
  if (deriv == 1) {
    mono[0] = 0;
    mono[1] = 1;
    mono[2] = 2 * t;
    mono[3] = 3 * t * t;
  }
  if (deriv == 2) {
    mono[0] = 0;
    mono[1] = 0;
    mono[2] = 2;
    mono[3] = 6 * t;
  }
  for (int c = 0; c < 4; ++c) {
    out[c] = 0;
    for (int r = 0; r < 4; ++r) out[c] += mono[r] * M[r][c] / 6.0;
  }
}

Vec3 direct_bspline(const Torus& T, int fi, int fj, double u, double v, int du, int dv) {
  double bu[4], bv[4];
  power_basis(u, du, bu);
  power_basis(v, dv, bv);
  Vec3 s(0, 0, 0);
  for (int b = 0; b < 4; ++b)
    for (int a = 0; a < 4; ++a) s += bu[a] * bv[b] * T.pts[T.vid(fi - 1 + a, fj - 1 + b)];
  return s;
}

double rel(const Vec3& a, const Vec3& b) { return (a - b).norm() / std::max(1.0, b.norm()); }

}  // namespace

TEST(LimitEval, RegularTorusEqualsDirectBSpline) {
  Torus T;
  LimitEvaluator eval(T.mesh);
  EXPECT_EQ(eval.stats().regular_faces, T.nu * T.nv);
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> U(0, 1);
  double eP = 0, e1 = 0, e2 = 0;
  for (int f = 0; f < eval.n_faces(); ++f) {
    const int fi = f / T.nv, fj = f % T.nv;
    for (int s = 0; s < 20; ++s) {
      const double u = s == 0 ? 0.0 : s == 1 ? 1.0 : U(rng), v = s == 0 ? 1.0 : s == 1 ? 0.0 : U(rng);
      const LimitPoint p = eval.evaluate(f, u, v);
      EXPECT_TRUE(p.exact);
      EXPECT_FALSE(p.at_ev);
      eP = std::max(eP, rel(p.P, direct_bspline(T, fi, fj, u, v, 0, 0)));
      e1 = std::max(
          {e1, rel(p.Du, direct_bspline(T, fi, fj, u, v, 1, 0)), rel(p.Dv, direct_bspline(T, fi, fj, u, v, 0, 1))});
      e2 = std::max({e2, rel(p.Duu, direct_bspline(T, fi, fj, u, v, 2, 0)),
                     rel(p.Duv, direct_bspline(T, fi, fj, u, v, 1, 1)),
                     rel(p.Dvv, direct_bspline(T, fi, fj, u, v, 0, 2))});
      // Local derivatives and depth are consistent with the base ones.
      EXPECT_EQ(p.depth, 0);
    }
  }
  EXPECT_LT(eP, 1e-14);
  EXPECT_LT(e1, 1e-12);
  EXPECT_LT(e2, 1e-12);
}

TEST(LimitEval, BatchEqualsSingle) {
  Torus T;
  LimitEvaluator eval(T.mesh);
  std::vector<double> uv = {0.1, 0.2, 0.9, 0.3, 0.5, 0.5};
  std::vector<LimitPoint> out(3);
  eval.evaluate(5, uv.data(), 3, out.data());
  for (int i = 0; i < 3; ++i) {
    const LimitPoint p = eval.evaluate(5, uv[2 * i], uv[2 * i + 1]);
    EXPECT_EQ((p.P - out[i].P).norm(), 0.0);
    EXPECT_EQ((p.Duv - out[i].Duv).norm(), 0.0);
  }
}

TEST(LimitEval, RejectsBadInput) {
  Torus T;
  LimitEvaluator eval(T.mesh);
  EXPECT_THROW(eval.evaluate(-1, 0.5, 0.5), EvalError);
  EXPECT_THROW(eval.evaluate(eval.n_faces(), 0.5, 0.5), EvalError);
  EXPECT_THROW(eval.evaluate(0, 1.5, 0.5), EvalError);
  EXPECT_THROW(eval.evaluate(0, 0.5, std::nan("")), EvalError);
  EXPECT_FALSE(eval.face_domain_contains(0, -1e-9, 0.5));
  EXPECT_TRUE(eval.face_domain_contains(0, 1.0, 0.0));
}

namespace {

// Limit position and u-tangent of a regular grid vertex from its 3x3 neighbourhood
// (bicubic B-spline masks: (1,4,1)/6 x (1,4,1)/6, derivative (-1,0,1)/2 x (1,4,1)/6).
struct RegularLimit {
  Vec3 P, Du;
};
RegularLimit regular_limit(const Vec3 g[3][3]) {  // g[j][i], i along u
  const double b[3] = {1 / 6.0, 4 / 6.0, 1 / 6.0}, d[3] = {-0.5, 0, 0.5};
  RegularLimit r{Vec3(0, 0, 0), Vec3(0, 0, 0)};
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < 3; ++i) {
      r.P += b[i] * b[j] * g[j][i];
      r.Du += d[i] * b[j] * g[j][i];
    }
  return r;
}

}  // namespace

// Stam at dyadic points (2^-K, 0) and (2^-K, 2^-K) equals the limit of the vertex e_0 resp.
// f_0 after K steps of refinement with the subdivision matrix (repeated products, not the
// eigen expansion), through the regular limit masks. K = 1..12 covers both the cached
// levels and the eigen-expansion levels.
TEST(LimitEval, StamAtDyadicPointsEqualsRefinedLimit) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> U(-1, 1);
  std::vector<int> valences;
  for (int N = 3; N <= 64; ++N) valences.push_back(N);
  valences.push_back(360);
  double eP = 0, eD = 0;
  for (int N : valences) {
    if (N == 4) continue;
    const StamEigen& E = stam_eigen(N);
    std::vector<Vec3> X(E.size);
    for (auto& x : X) x = Vec3(U(rng), U(rng), U(rng));
    const std::vector<Vec3> X0 = X;
    const int o = 2 * N + 1;
    auto e = [&](int i) { return X[1 + 2 * (((i % N) + N) % N)]; };
    auto f = [&](int i) { return X[2 + 2 * (((i % N) + N) % N)]; };
    for (int K = 1; K <= 12; ++K) {
      std::vector<Vec3> Y(E.size, Vec3(0, 0, 0));
      for (int r = 0; r < E.size; ++r)
        for (int c = 0; c < E.size; ++c) Y[r] += E.A(r, c) * X[c];
      X = Y;
      const double h = std::ldexp(1.0, -K);
      // e_0 = P[1][2]: rows j = 0..2 are grid rows 0..2, columns 1..3.
      const Vec3 ge[3][3] = {{e(N - 1), f(N - 1), X[o + 0]}, {X[0], e(0), X[o + 1]}, {e(1), f(0), X[o + 2]}};
      const Vec3 gf[3][3] = {{X[0], e(0), X[o + 1]}, {e(1), f(0), X[o + 2]}, {X[o + 5], X[o + 4], X[o + 3]}};
      const RegularLimit le = regular_limit(ge), lf = regular_limit(gf);
      const LimitPoint pe = evaluate_ev_patch(N, X0.data(), h, 0), pf = evaluate_ev_patch(N, X0.data(), h, h);
      const double scale = std::ldexp(1.0, K);  // level-K grid spacing is 2^-K
      eP = std::max({eP, (pe.P - le.P).norm(), (pf.P - lf.P).norm()});
      eD = std::max({eD, (pe.Du - scale * le.Du).norm() / (scale * le.Du).norm(),
                     (pf.Du - scale * lf.Du).norm() / (scale * lf.Du).norm()});
      EXPECT_TRUE(pe.exact);
    }
  }
  EXPECT_LT(eP, 1e-12);
  EXPECT_LT(eD, 1e-9);
  std::printf("Stam vs matrix refinement + limit masks: max |dP| %.3g, max rel |dDu| %.3g\n", eP, eD);
}

// At the EV and arbitrarily close to it: the limit point, a unit normal, flags, no NaN.
TEST(LimitEval, AtAndNearExtraordinaryVertex) {
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> U(-1, 1);
  for (int N : {3, 5, 8, 16, 64, 360}) {
    SCOPED_TRACE(N);
    const StamEigen& E = stam_eigen(N);
    std::vector<Vec3> X(E.size);
    // A bumpy graph z = h(x, y) around the EV so the normal is close to +z.
    for (int i = 0; i < E.size; ++i) {
      const double r = i == 0 ? 0 : (i <= 2 * N ? (i % 2 ? 1.0 : 1.4) : 2.0);
      const double a = i == 0 ? 0 : (i <= 2 * N ? M_PI * (i - 1) / N : M_PI * (i - 2 * N) / 14.0);
      X[i] = Vec3(r * std::cos(a), r * std::sin(a), 0.1 * U(rng));
    }
    const LimitPoint p0 = evaluate_ev_patch(N, X.data(), 0, 0);
    EXPECT_TRUE(p0.at_ev);
    EXPECT_NEAR(p0.normal_at_ev.norm(), 1.0, 1e-14);
    EXPECT_GT(p0.normal_at_ev[2], 0.9);
    // Limit point = eigen-1 coefficient = the Halstead-Kass-DeRose limit mask.
    Vec3 mask(0, 0, 0);
    for (int i = 0; i < N; ++i) mask += 4.0 * X[1 + 2 * i] + X[2 + 2 * i];
    mask = (N * N * X[0] + mask) / (N * (N + 5.0));
    EXPECT_LT((p0.P - mask).norm(), 1e-14);
    for (double t : {1e-3, 1e-20, 1e-100, 1e-300}) {
      for (auto [u, v] : {std::pair{t, 0.0}, {t, t}, {0.0, t}, {t, 0.5 * t}}) {
        const LimitPoint p = evaluate_ev_patch(N, X.data(), u, v);
        EXPECT_FALSE(p.at_ev);
        const Vec3 loc[5] = {p.du, p.dv, p.duu, p.duv, p.dvv};
        for (const Vec3& d : loc)
          for (int c = 0; c < 3; ++c) EXPECT_TRUE(std::isfinite(d[c])) << u << " " << v;
        const Vec3 D[5] = {p.Du, p.Dv, p.Duu, p.Duv, p.Dvv};
        for (const Vec3& d : D)
          for (int c = 0; c < 3; ++c) EXPECT_FALSE(std::isnan(d[c])) << u << " " << v;
        // |P - P(EV)| ~ lambda^n and the normal's angle to the EV normal ~ (mu/lambda)^n at
        // depth n = log2(1/t).
        const double n_depth = -std::log2(t);
        EXPECT_LE((p.P - p0.P).norm(), 10 * std::pow(E.lambda, n_depth));
        const Vec3 n = OpenMesh::cross(p.du, p.dv).normalized();
        const double angle = std::acos(std::min(1.0, OpenMesh::dot(n, p0.normal_at_ev)));
        EXPECT_LT(angle, 10 * std::pow(E.mu / E.lambda, n_depth) + 1e-7) << u << " " << v;
        // Magnitudes at depth n: |D1| ~ (2 lambda)^n, |D2| ~ (4 mu)^n or (4 lambda)^n (the
        // tangential part): zero or inf only where the true value leaves the double range.
        const double log10_D1 = n_depth * std::log10(2 * E.lambda);
        if (std::abs(log10_D1) < 250) {
          const double m = std::max(p.Du.max_abs(), p.Dv.max_abs());
          EXPECT_GT(m, 0.0);
          EXPECT_TRUE(std::isfinite(m));
        }
        if (t == 1e-300 && N >= 16) {
          EXPECT_TRUE(p.overflow) << "second derivatives ~1e387 and beyond";
        }
        if (t == 1e-3) {
          EXPECT_FALSE(p.overflow);
          // D = d * 2^depth.
          EXPECT_LT((p.Du - std::ldexp(1.0, p.depth) * p.du).max_abs(), 1e-15 * p.Du.max_abs());
        }
      }
    }
  }
}

namespace {

// Gaussian curvature from local derivatives (do Carmo 3.3): K = (LN - M^2) / (EG - F^2).
// The chart is scaled by s = 2^-e (first derivatives times 2^e, second 4^e; K unchanged)
// so that |du| ~ 1 before products are formed.
double gaussian_curvature(Vec3 du, Vec3 dv, Vec3 duu, Vec3 duv, Vec3 dvv) {
  const int e = -std::ilogb(std::max(std::abs(du[0]), std::max(std::abs(du[1]), std::abs(du[2]))));
  du = Vec3(std::ldexp(du[0], e), std::ldexp(du[1], e), std::ldexp(du[2], e));
  dv = Vec3(std::ldexp(dv[0], e), std::ldexp(dv[1], e), std::ldexp(dv[2], e));
  for (Vec3* d : {&duu, &duv, &dvv})
    *d = Vec3(std::ldexp((*d)[0], 2 * e), std::ldexp((*d)[1], 2 * e), std::ldexp((*d)[2], 2 * e));
  const Vec3 n = OpenMesh::cross(du, dv).normalized();
  const double E = OpenMesh::dot(du, du), F = OpenMesh::dot(du, dv), G = OpenMesh::dot(dv, dv);
  const double L = OpenMesh::dot(duu, n), M = OpenMesh::dot(duv, n), N = OpenMesh::dot(dvv, n);
  return (L * N - M * M) / (E * G - F * F);
}

}  // namespace

// Deep near an EV the curvature second derivatives (duu_c..) keep the curvature accurate:
// they give the same K as the true second derivatives where both are accurate (shallow),
// and far down K decays per level by the analytic factor (mu / lambda^2)^2.
TEST(LimitEval, CurvatureNearEVFollowsTheEigenvalueRate) {
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> U(-1, 1);
  for (int N : {3, 5}) {
    SCOPED_TRACE(N);
    const StamEigen& E = stam_eigen(N);
    std::vector<Vec3> X(E.size);
    for (int i = 0; i < E.size; ++i) {
      const double r = i == 0 ? 0 : (i <= 2 * N ? (i % 2 ? 1.0 : 1.4) : 2.0);
      const double a = i == 0 ? 0 : (i <= 2 * N ? M_PI * (i - 1) / N : M_PI * (i - 2 * N) / 14.0);
      X[i] = Vec3(r * std::cos(a), r * std::sin(a), 0.3 * U(rng));
    }
    auto K_at = [&](int k, bool curvature_form) {
      const double t = std::ldexp(1.0, -k);
      const LimitPoint p = evaluate_ev_patch(N, X.data(), t, 0.7 * t);
      return curvature_form ? gaussian_curvature(p.du, p.dv, p.duu_c, p.duv_c, p.dvv_c)
                            : gaussian_curvature(p.du, p.dv, p.duu, p.duv, p.dvv);
    };
    for (int k : {2, 8, 12}) EXPECT_NEAR(K_at(k, true), K_at(k, false), 1e-8 * std::abs(K_at(k, false)));
    const double expected = std::pow(E.mu / (E.lambda * E.lambda), 2);
    for (int k : {300, 600, 900}) {
      const double r = K_at(k + 1, true) / K_at(k, true);
      EXPECT_TRUE(std::isfinite(r));
      EXPECT_NEAR(std::abs(r), expected, 0.02 * expected) << "level " << k;
    }
  }
}

// Every evaluation path (regular faces, B-spline tiles of locally refined faces, Stam's
// cached sub-patches and its eigen expansion, each in its rotated frame) returns the
// derivatives of its own positions: central differences of P give Du, Dv, and of Du, Dv
// give Duu, Duv, Dvv (random points at least 1e-3 from the sub-face borders).
TEST(LimitEval, DerivativesMatchCentralDifferences) {
  std::vector<std::pair<Mesh, const char*>> meshes;
  meshes.emplace_back(subdiv::test::quad_sphere(4, 0.02), "quad sphere 96");
  meshes.emplace_back(subdiv::test::prism(5), "prism 5");
  meshes.emplace_back(subdiv::test::quad_sphere(1, 0.05), "cube (four EVs a face)");
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> U(1e-3, 0.5 - 1e-3);
  double worst1 = 0, worst2 = 0;
  for (auto& [m, what] : meshes) {
    SCOPED_TRACE(what);
    const LimitEvaluator eval(m);
    for (int f = 0; f < eval.n_faces(); ++f) {
      const int n = eval.face_size(f);
      for (int i = 0; i < 40; ++i) {
        double u = 2 * U(rng), v = 2 * U(rng);  // quads: [0.002, 0.998]
        if (n != 4) {                           // a random sub-face square of side 0.5
          const int udim = n < 10 ? 2 + (n > 4) : 1 + static_cast<int>(std::sqrt(n - 1.0));
          const int k = static_cast<int>(rng() % n);
          u = k % udim + U(rng);
          v = k / udim + U(rng);
        }
        const double h = 1e-5;
        const LimitPoint p = eval.evaluate(f, u, v);
        const LimitPoint pu0 = eval.evaluate(f, u - h, v), pu1 = eval.evaluate(f, u + h, v);
        const LimitPoint pv0 = eval.evaluate(f, u, v - h), pv1 = eval.evaluate(f, u, v + h);
        auto rel = [](const Vec3& fd, const Vec3& d) { return (fd - d).norm() / std::max(1.0, d.norm()); };
        const double e1 = std::max(rel((pu1.P - pu0.P) / (2 * h), p.Du), rel((pv1.P - pv0.P) / (2 * h), p.Dv));
        const double e2 = std::max({rel((pu1.Du - pu0.Du) / (2 * h), p.Duu), rel((pv1.Du - pv0.Du) / (2 * h), p.Duv),
                                    rel((pv1.Dv - pv0.Dv) / (2 * h), p.Dvv)});
        worst1 = std::max(worst1, e1);
        worst2 = std::max(worst2, e2);
        EXPECT_LT(e1, 1e-6) << "face " << f << " (" << u << ", " << v << ")";
        EXPECT_LT(e2, 1e-4) << "face " << f << " (" << u << ", " << v << ")";
      }
    }
  }
  std::printf("central differences vs derivatives: first %.2g, second %.2g (relative)\n", worst1, worst2);
}

// Patches are built on a face's first evaluation: many threads evaluating the same faces
// at once (each face raced by several tasks) give bit-identical results to one thread.
TEST(LimitEval, ConcurrentFirstEvaluationMatchesSerial) {
  // Regular and Stam faces; locally refined n-gon caps with Stam leaves.
  for (const Mesh& m : {make_quad_sphere(16), subdiv::test::prism(7)}) {
    const LimitEvaluator serial(m), racing(m);
    const int F = serial.n_faces(), R = 8;
    const double uv[6] = {0.1, 0.1, 0.3, 0.2, 0.45, 0.05};  // in every face's domain
    std::vector<LimitPoint> a(3 * F), b(3 * F);
    for (int f = 0; f < F; ++f) serial.evaluate(f, uv, 3, &a[3 * f]);
    tbb::parallel_for(0, R * F, [&](int i) {
      const int f = i % F;
      LimitPoint out[3];
      racing.evaluate(f, uv, 3, out);
      if (i < F) std::copy(out, out + 3, &b[3 * f]);
    });
    for (int i = 0; i < 3 * F; ++i) {
      ASSERT_EQ(std::memcmp(a[i].P.data(), b[i].P.data(), sizeof(Vec3)), 0) << i;
      ASSERT_EQ(std::memcmp(a[i].Duv.data(), b[i].Duv.data(), sizeof(Vec3)), 0) << i;
    }
    EXPECT_GT(racing.stats().stam_tiles, 0);
  }
}
