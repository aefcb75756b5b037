// stam_eigen: eigenstructure of the Catmull-Clark subdivision matrix around an interior
// extraordinary vertex of valence N, for exact evaluation by J. Stam, "Exact Evaluation
// of Catmull-Clark Subdivision Surfaces at Arbitrary Parameter Values", SIGGRAPH 1998.
//
// The 2N+8 control points of a quad with the EV at its corner 0 are ordered as in
// face_neighborhood.h (gather_corner_patch): EV, (edge neighbour, diagonal) x N, 7 outer.
// The subdivision matrix A (2N+8 square) maps them to the same points one level down;
// A = [[S, 0], [S11, S12]] with S (2N+1 square) block-circulant. S is diagonalized in the
// real Fourier basis (one 3x3 block for frequency 0, 2x2 blocks otherwise: Stam's
// section 4), S12 (7x7, independent of N) directly, and the coupling S11 in closed form,
// so that A^m = sum_t f_t(m) v_t proj_t^T with f_t(m) = lambda_t^m, or m lambda_t^(m-1)
// for the Jordan terms where an eigenvalue of S equals one of S12.
#pragma once

#include <Eigen/Dense>

#include <memory>
#include <vector>

namespace subdiv {

struct StamEigen {
  int valence = 0;
  int size = 0;       // 2N + 8
  Eigen::MatrixXd A;  // the subdivision matrix (size x size)
  // Sub-patch picking: rows k = 1, 2, 3: the 16 control points (4x4 grid order, in the
  // sub-patch's own frame: corner k of the parent quad at its (0,0)) of the level-1 quad at
  // corner k, as weights on the level-0 points (16 x size).
  Eigen::MatrixXd pick[4];

  // The expansion of A^m.
  std::vector<double> term_lambda;  // eigenvalue of each term
  std::vector<char> term_jordan;    // f(m) = m lambda^(m-1) instead of lambda^m
  Eigen::MatrixXd V;                // size x T: term vectors (columns)
  Eigen::MatrixXd proj;             // T x size: coefficient of term t = proj.row(t) . points
  Eigen::MatrixXd pick_terms[4];    // 16 x T: pick[k] * V
  int constant_term = -1;           // the lambda = 1 term (V column all ones)
  int tangent_terms[2] = {-1, -1};  // cos / sin terms of the subdominant eigenvalue
  double lambda = 0;                // subdominant eigenvalue (frequency 1)
  double mu = 0;                    // largest eigenvalue below lambda in magnitude

  int n_terms() const { return static_cast<int>(term_lambda.size()); }
  // f_t(m) for one term.
  double term_factor(int t, int m) const;
  // A^m from the expansion (for tests).
  Eigen::MatrixXd power(int m) const;
};

// Closed form of the subdominant eigenvalue (Stam's eq. for frequency 1).
double catmark_subdominant_eigenvalue(int valence);

// Built on first use and cached per valence (thread-safe). Valence 3..(large).
const StamEigen& stam_eigen(int valence);
std::shared_ptr<const StamEigen> compute_stam_eigen(int valence);

}  // namespace subdiv
