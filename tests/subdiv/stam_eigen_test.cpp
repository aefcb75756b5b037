// Eigenstructure of the Catmull-Clark subdivision matrix around an EV (Stam 1998).
#include "subdiv/eval/internal/stam_eigen.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace subdiv;

namespace {

double rel_err(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return (a - b).cwiseAbs().maxCoeff() / b.cwiseAbs().maxCoeff();
}

void check_valence(int N) {
  SCOPED_TRACE("valence " + std::to_string(N));
  const StamEigen& E = stam_eigen(N);
  ASSERT_EQ(E.size, 2 * N + 8);
  // Rows of a subdivision matrix are affine combinations; the upper right block is zero.
  for (int r = 0; r < E.size; ++r) EXPECT_NEAR(E.A.row(r).sum(), 1.0, 1e-13);
  EXPECT_EQ(E.A.topRightCorner(2 * N + 1, 7).cwiseAbs().maxCoeff(), 0.0);
  // The expansion reproduces A and its powers (A^m by repeated multiplication).
  EXPECT_LT(rel_err(E.power(1), E.A), 1e-12);
  const int m_max = N <= 64 ? 6 : 2;  // keep the valence-360 products cheap
  Eigen::MatrixXd Am = E.A;
  for (int m = 2; m <= m_max; ++m) Am = Am * E.A;
  EXPECT_LT(rel_err(E.power(m_max), Am), 1e-12);
  EXPECT_LT(rel_err(E.power(0), Eigen::MatrixXd::Identity(E.size, E.size)), 1e-12);
  // Non-Jordan term vectors are eigenvectors: A v = lambda v.
  for (int t = 0; t < E.n_terms(); ++t) {
    if (E.term_jordan[t]) continue;
    const Eigen::VectorXd v = E.V.col(t);
    EXPECT_LT((E.A * v - E.term_lambda[t] * v).cwiseAbs().maxCoeff(), 1e-12 * v.cwiseAbs().maxCoeff());
  }
  // Closed forms: subdominant eigenvalue, eigenvalue 1 with the all-ones vector.
  EXPECT_NEAR(E.lambda, catmark_subdominant_eigenvalue(N), 1e-14);
  EXPECT_LT((E.V.col(E.constant_term).array() - 1.0).abs().maxCoeff(), 1e-13);
  for (int t = 0; t < E.n_terms(); ++t)
    if (t != E.constant_term) {
      EXPECT_LT(std::abs(E.term_lambda[t]), 1.0 - 1e-3);
      EXPECT_LE(std::abs(E.term_lambda[t]), E.lambda * (1 + 1e-12));
    }
  EXPECT_GT(E.mu, 0.0);
  EXPECT_LT(E.mu, E.lambda);
}

}  // namespace

TEST(StamEigen, SubdominantClosedFormKnownValues) {
  // Regular valence: lambda = 1/2; valence 3: (5 - 1/2 + 1/2 sqrt(17)) / 16.
  EXPECT_NEAR(catmark_subdominant_eigenvalue(4), 0.5, 1e-15);
  EXPECT_NEAR(catmark_subdominant_eigenvalue(3), (4.5 + 0.5 * std::sqrt(17.0)) / 16, 1e-15);
}

TEST(StamEigen, ValenceFourMatchesBSplineSpectrum) {
  // For N = 4 the spectrum is that of bicubic B-spline subdivision: 1, 1/2, 1/4, 1/8...
  const StamEigen& E = stam_eigen(4);
  for (double l : E.term_lambda) {
    const double k = -std::log2(std::abs(l));
    EXPECT_NEAR(k, std::round(k), 1e-9) << l;
  }
  EXPECT_NEAR(E.mu, 0.25, 1e-14);
}

TEST(StamEigen, Valences3To64And360) {
  for (int N = 3; N <= 64; ++N) check_valence(N);
  check_valence(360);
}
