// Stability of the limit-surface differential geometry towards an extraordinary vertex:
// along u = v = t, t = 1e-1 ... 1e-300 and 0, for valences 3, 5, 6, 8, 16, 64. Nothing is
// NaN; only the EV point's curvature (flagged) and values flagged as overflow are infinite,
// and those are checked against the growth rate the eigenvalues predict; the normal
// converges to the EV normal at the rate (mu/lambda)^n; and log|curvature| against
// log(distance from the EV) has slope log(mu/lambda^2)/log(lambda) (the evaluator's own
// eigenvalues, subdiv/eval/internal/stam_eigen.h). Also: planar control meshes with EVs have K = H = 0.
#include "mesh/mesh_io.h"
#include "mesh/primitives.h"
#include "subdiv/eval/differential.h"
#include "subdiv/eval/limit_eval.h"
#include "subdiv/eval/internal/stam_eigen.h"
#include "test_paths.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cfloat>
#include <cstdio>
#include <cmath>
#include <cstdint>
#include <vector>

using namespace subdiv;

namespace {

double angle(const Vec3& a, const Vec3& b) { return std::atan2(OpenMesh::cross(a, b).norm(), OpenMesh::dot(a, b)); }

bool any_nan(const Vec3& a) { return std::isnan(a[0]) || std::isnan(a[1]) || std::isnan(a[2]); }
bool all_finite(const Vec3& a) { return std::isfinite(a[0]) && std::isfinite(a[1]) && std::isfinite(a[2]); }

struct Sample {
  double t;
  int level;  // n = floor(-log2 t): the ring the point lies in
  LimitPoint p;
  Differential d;
};

}  // namespace

class EvStability : public ::testing::TestWithParam<int> {};

TEST_P(EvStability, SweepTowardsTheEv) {
  const int n = GetParam();
  const StamEigen& eig = stam_eigen(n);
  const double lambda = eig.lambda, mu = eig.mu;
  const double predicted_slope = std::log(mu / (lambda * lambda)) / std::log(lambda);
  Mesh mesh = make_star_disk(n, 4, StarDiskShape::Generic);
  LimitEvaluator eval(mesh);
  ASSERT_EQ(eval.face_method(0), FaceMethod::Stam);

  const LimitPoint ev = eval.evaluate(0, 0, 0);
  const Differential dev = differential(ev);
  EXPECT_TRUE(ev.at_ev);
  EXPECT_TRUE(dev.undefined_at_ev);
  EXPECT_TRUE(std::isnan(dev.K) && std::isnan(dev.H) && std::isnan(dev.k1) && std::isnan(dev.k2));
  EXPECT_FALSE(any_nan(ev.P) || any_nan(dev.normal));
  EXPECT_NEAR(dev.normal.norm(), 1, 1e-14);

  std::vector<Sample> samples;
  for (int e = 1; e <= 300; ++e) {
    const double t = std::pow(10.0, -e);
    Sample s{t, static_cast<int>(std::floor(-std::log2(t))), eval.evaluate(0, t, t), {}};
    s.d = differential(s.p);
    samples.push_back(s);
  }
  int overflowing = 0;
  for (const Sample& s : samples) {
    char trace[64];
    std::snprintf(trace, sizeof trace, "t = %.0e (ring %d)", s.t, s.level);
    SCOPED_TRACE(trace);
    const LimitPoint& p = s.p;
    const Differential& d = s.d;
    EXPECT_FALSE(p.at_ev);
    EXPECT_FALSE(d.undefined_at_ev || d.degenerate);
    // Nothing NaN.
    for (const Vec3* v : {&p.P, &p.Du, &p.Dv, &p.Duu, &p.Duv, &p.Dvv, &p.du, &p.dv, &p.duu, &p.duv, &p.dvv, &d.normal,
                          &d.tangent_u, &d.tangent_v, &d.dir1, &d.dir2})
      EXPECT_FALSE(any_nan(*v));
    for (double x : {d.K, d.H, d.k1, d.k2, d.E, d.F, d.G, d.L, d.M, d.N}) EXPECT_FALSE(std::isnan(x));
    // Sub-tile derivatives and position always finite; base-face ones only when flagged.
    for (const Vec3* v : {&p.P, &p.du, &p.dv, &p.duu, &p.duv, &p.dvv, &d.normal}) EXPECT_TRUE(all_finite(*v));
    bool base_finite =
        all_finite(p.Du) && all_finite(p.Dv) && all_finite(p.Duu) && all_finite(p.Duv) && all_finite(p.Dvv);
    EXPECT_EQ(!base_finite, p.overflow);
    if (!base_finite) {  // truly beyond the double range: |d| 2^depth or |dd| 4^depth > DBL_MAX
      double l1 = std::log2(std::max(p.du.norm(), p.dv.norm())) + p.depth;
      double l2 = std::log2(std::max({p.duu.norm(), p.duv.norm(), p.dvv.norm()})) + 2 * p.depth;
      EXPECT_GT(std::max(l1, l2), std::log2(DBL_MAX) - 1e-9);
    }
    bool curvature_finite = std::isfinite(d.K) && std::isfinite(d.H) && std::isfinite(d.k1) && std::isfinite(d.k2);
    EXPECT_EQ(!curvature_finite, d.overflow);
    if (n <= 6) {
      EXPECT_TRUE(curvature_finite) << "valence " << n << " curvature stays representable";
    }
    if (!curvature_finite) ++overflowing;
  }

  // Overflowed curvature: the eigenvalues predict k ~ (mu/lambda^2)^n, K ~ (mu/lambda^2)^2n
  // at ring n. Extrapolated from the same point of the tile m rings further out (t 2^m,
  // where everything is finite), the true value must exceed DBL_MAX.
  const double growth = std::log(mu / (lambda * lambda));  // per ring, for k
  for (const Sample& s : samples) {
    if (!s.d.overflow) continue;
    const int m = static_cast<int>(std::lround(std::log2(1e-200 / s.t)));
    const Differential r = differential(eval.evaluate(0, std::ldexp(s.t, m), std::ldexp(s.t, m)));
    ASSERT_FALSE(r.overflow) << s.t;
    auto predicted = [&](double ref_value, double power) { return std::log(std::abs(ref_value)) + power * growth * m; };
    const double limit = std::log(DBL_MAX) - 1e-3;
    if (std::isinf(s.d.K)) {
      EXPECT_GT(predicted(r.K, 2), limit) << s.t;
    }
    if (std::isinf(s.d.k1)) {
      EXPECT_GT(predicted(r.k1, 1), limit) << s.t;
    }
    if (std::isinf(s.d.k2)) {
      EXPECT_GT(predicted(r.k2, 1), limit) << s.t;
    }
    if (std::isinf(s.d.H)) {
      EXPECT_GT(predicted(r.H, 1), limit) << s.t;
    }
  }

  // The normal converges to the EV normal, at the rate (mu/lambda)^n (or faster).
  std::vector<double> err;
  for (const Sample& s : samples) err.push_back(angle(s.d.normal, dev.normal));
  const double rate = std::log(mu / lambda);
  for (size_t i = 10; i < samples.size(); ++i) {
    double bound = 4 * err[9] * std::exp(rate * (samples[i].level - samples[9].level)) + 1e-14;
    EXPECT_LE(err[i], bound) << "t = " << samples[i].t;
  }
  EXPECT_LT(err.back(), n <= 16 ? 1e-12 : 0.1);

  // Distance from the EV: |P - P_ev| cancels to rounding below ~1e-16, so it is measured by
  // the size of the evaluated tile, |du| 2^(depth - level) (du is O(1) in a parameter scaled
  // by 2^depth; the tile spans 2^-level of the face). Where |P - P_ev| is still accurate the
  // two agree up to a bounded factor.
  auto log_distance = [](const LimitPoint& p) {
    return std::log(std::max(p.du.norm(), p.dv.norm())) + (p.depth - p.level) * std::log(2.0);
  };
  for (const Sample& s : samples) {
    if (s.t < 1e-7 || s.t > 1e-2) continue;
    double ratio = std::exp(log_distance(s.p)) / (s.p.P - ev.P).norm();
    EXPECT_GT(ratio, 0.05) << s.t;
    EXPECT_LT(ratio, 20.0) << s.t;
  }
  // Slope of log max|k| against log distance, least squares over the rings where the
  // expansion is asymptotic and the curvature finite (t = 1e-15 ... 1e-150).
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  int count = 0;
  for (const Sample& s : samples) {
    if (s.t > 1e-15 || s.t < 1e-150 || s.d.overflow) continue;
    double x = log_distance(s.p);
    double y = std::log(std::max(std::abs(s.d.k1), std::abs(s.d.k2)));
    sx += x, sy += y, sxx += x * x, sxy += x * y, ++count;
  }
  ASSERT_GT(count, 100);
  const double slope = (count * sxy - sx * sy) / (count * sxx - sx * sx);
  EXPECT_NEAR(slope, predicted_slope, 0.05) << "valence " << n << " lambda " << lambda << " mu " << mu;
  RecordProperty("slope", std::to_string(slope));
  std::printf(
      "valence %2d: lambda %.6f mu %.6f slope measured %+.4f predicted %+.4f, overflowing samples %d, "
      "normal error at 1e-300 %.2e\n",
      n, lambda, mu, slope, predicted_slope, overflowing, err.back());
}

INSTANTIATE_TEST_SUITE_P(Valences, EvStability, ::testing::Values(3, 5, 6, 8, 16, 64));

// Planar control meshes with EVs: the limit surface is the plane, so K = H = 0 wherever it
// is evaluated (at the EVs themselves curvature is undefined and flagged).
TEST(PlanarEvs, TiltedJitteredDisksHaveZeroCurvature) {
  // A generic plane (no coordinate is zero) and in-plane jitter: K, H vanish up to rounding
  // on every face, boundary faces included (at irregular boundary vertices curvature is
  // undefined and flagged; the normal is still the plane's).
  const Vec3 ex = Vec3(0.6, 0.64, 0.48), ey = OpenMesh::cross(Vec3(0.3, -0.5, 0.81).normalized(), ex).normalized();
  const Vec3 normal = OpenMesh::cross(ex, ey);
  for (int n : {3, 5, 8}) {
    Mesh mesh = make_star_disk(n, 4, StarDiskShape::PlanarJittered, ex, ey);
    LimitEvaluator eval(mesh);
    int points = 0;
    double worst = 0;
    for (int f = 0; f < eval.n_faces(); ++f) {
      if (!eval.face_is_exact(f)) continue;
      for (double u : {1e-3, 0.1, 0.5, 0.77, 1.0})
        for (double v : {0.0, 0.2, 0.5, 1.0}) {
          Differential d = differential(eval.evaluate(f, u, v));
          if (d.undefined_at_ev) {  // an irregular boundary vertex of the disk
            EXPECT_NEAR((d.normal - normal).norm(), 0, 1e-12);
            continue;
          }
          EXPECT_NEAR(d.K, 0, 1e-12) << n << " " << f << " " << u << " " << v;
          EXPECT_NEAR(d.H, 0, 1e-12) << n << " " << f << " " << u << " " << v;
          EXPECT_NEAR((d.normal - normal).norm(), 0, 1e-12);
          worst = std::max({worst, std::abs(d.K), std::abs(d.H)});
          ++points;
        }
    }
    Differential at_ev = differential(eval.evaluate(0, 0, 0));
    EXPECT_TRUE(at_ev.undefined_at_ev && std::isnan(at_ev.K) && std::isnan(at_ev.H));
    EXPECT_NEAR((at_ev.normal - normal).norm(), 0, 1e-12);
    EXPECT_GE(points, 20 * 4 * n);  // at least the 4 faces around the EV in each sector... of ring 1-2
    std::printf("tilted planar disk, valence %d: %d points on exact faces, max |K|, |H| = %.2e\n", n, points, worst);
  }
}

TEST(PlanarEvs, ValencesPlanarModelHasZeroCurvature) {
  Mesh mesh = read_mesh(test::model("valences_planar.obj"));
  LimitEvaluator eval(mesh);
  int points = 0, ev_points = 0;
  for (int f = 0; f < eval.n_faces(); ++f) {
    if (eval.face_method(f) == FaceMethod::Hole) continue;
    for (double u : {0.0, 1e-300, 1e-30, 1e-3, 0.25, 0.5, 0.9, 1.0})
      for (double v : {0.0, 1e-300, 1e-30, 1e-3, 0.25, 0.5, 0.9, 1.0}) {
        if (!eval.face_domain_contains(f, u, v)) continue;
        LimitPoint p = eval.evaluate(f, u, v);
        Differential d = differential(p);
        if (d.undefined_at_ev) {
          ++ev_points;
          EXPECT_TRUE(std::isnan(d.K) && std::isnan(d.H));
          EXPECT_NEAR(std::abs(d.normal[2]), 1, 1e-14);
          continue;
        }
        ++points;
        EXPECT_NEAR(d.K, 0, 1e-12) << f << " " << u << " " << v;
        EXPECT_NEAR(d.H, 0, 1e-12) << f << " " << u << " " << v;
        EXPECT_NEAR(d.normal[2], 1, 1e-14) << f << " " << u << " " << v;  // +z: CCW from +z
        EXPECT_NEAR(p.P[2], 0, 1e-14);
      }
  }
  EXPECT_GT(points, 1000);
  EXPECT_GE(ev_points, 3);
}
