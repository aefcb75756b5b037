// Bicubic B-spline patch: basis identities, linear precision, derivatives against
// central finite differences.
#include "subdiv/eval/internal/bspline_patch.h"

#include <gtest/gtest.h>

#include <random>

using namespace subdiv;

TEST(BSplinePatch, BasisPartitionOfUnityAndKnownValues) {
  for (double t : {0.0, 0.25, 0.5, 0.9, 1.0}) {
    double b[4], db[4], d2b[4];
    cubic_bspline_basis(t, b, db, d2b);
    EXPECT_NEAR(b[0] + b[1] + b[2] + b[3], 1.0, 1e-15);
    EXPECT_NEAR(db[0] + db[1] + db[2] + db[3], 0.0, 1e-15);
    EXPECT_NEAR(d2b[0] + d2b[1] + d2b[2] + d2b[3], 0.0, 1e-15);
  }
  double b[4], db[4], d2b[4];
  cubic_bspline_basis(0.0, b, db, d2b);  // the knot: (1, 4, 1) / 6, derivative (-1, 0, 1) / 2
  EXPECT_NEAR(b[0], 1 / 6.0, 1e-16);
  EXPECT_NEAR(b[1], 4 / 6.0, 1e-16);
  EXPECT_NEAR(b[2], 1 / 6.0, 1e-16);
  EXPECT_EQ(b[3], 0.0);
  EXPECT_NEAR(db[0], -0.5, 1e-16);
  EXPECT_NEAR(db[2], 0.5, 1e-16);
  EXPECT_NEAR(d2b[0], 1.0, 1e-16);
  EXPECT_NEAR(d2b[1], -2.0, 1e-16);
}

TEST(BSplinePatch, LinearPrecision) {
  // Control points on an affine grid reproduce the affine map (u, v) -> origin + u a + v b.
  const Vec3 o(0.3, -1, 2), a(1, 0.5, 0.25), c(-0.5, 2, 1);
  Vec3 cp[16];
  for (int j = 0; j < 4; ++j)
    for (int i = 0; i < 4; ++i) cp[4 * j + i] = o + (i - 1.0) * a + (j - 1.0) * c;
  for (double u : {0.0, 0.3, 1.0})
    for (double v : {0.0, 0.6, 1.0}) {
      const PatchValue p = eval_bspline_patch(cp, u, v);
      EXPECT_LT((p.P - (o + u * a + v * c)).norm(), 1e-14);
      EXPECT_LT((p.Du - a).norm(), 1e-14);
      EXPECT_LT((p.Dv - c).norm(), 1e-14);
      EXPECT_LT(p.Duu.norm() + p.Duv.norm() + p.Dvv.norm(), 1e-13);
    }
}

TEST(BSplinePatch, DerivativesMatchFiniteDifferences) {
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> U(-1, 1);
  Vec3 cp[16];
  for (auto& p : cp) p = Vec3(U(rng), U(rng), U(rng));
  const double h = 1e-5;
  for (double u : {0.2, 0.5, 0.8})
    for (double v : {0.1, 0.7}) {
      const PatchValue p = eval_bspline_patch(cp, u, v);
      auto P = [&](double x, double y) { return eval_bspline_patch(cp, x, y); };
      EXPECT_LT((p.Du - (P(u + h, v).P - P(u - h, v).P) / (2 * h)).norm(), 1e-9);
      EXPECT_LT((p.Dv - (P(u, v + h).P - P(u, v - h).P) / (2 * h)).norm(), 1e-9);
      EXPECT_LT((p.Duu - (P(u + h, v).Du - P(u - h, v).Du) / (2 * h)).norm(), 1e-8);
      EXPECT_LT((p.Duv - (P(u, v + h).Du - P(u, v - h).Du) / (2 * h)).norm(), 1e-8);
      EXPECT_LT((p.Dvv - (P(u, v + h).Dv - P(u, v - h).Dv) / (2 * h)).norm(), 1e-8);
      // The weights form agrees with the direct evaluation.
      const BicubicWeights W = bicubic_bspline_weights(u, v);
      Vec3 s(0, 0, 0), su(0, 0, 0), svv(0, 0, 0);
      for (int k = 0; k < 16; ++k) {
        s += W.w[k] * cp[k];
        su += W.wu[k] * cp[k];
        svv += W.wvv[k] * cp[k];
      }
      EXPECT_LT((s - p.P).norm(), 1e-15);
      EXPECT_LT((su - p.Du).norm(), 1e-14);
      EXPECT_LT((svv - p.Dvv).norm(), 1e-14);
    }
}
