#include "subdiv/eval/internal/stam_eigen.h"

#include "subdiv/eval/internal/face_neighborhood.h"

#include <Eigen/Sparse>

#include <cmath>
#include <map>
#include <mutex>
#include <stdexcept>
#include <string>

namespace subdiv {

double catmark_subdominant_eigenvalue(int N) {
  const double c = std::cos(2 * M_PI / N), h = std::cos(M_PI / N);
  return (5.0 + c + h * std::sqrt(2.0 * (9.0 + c))) / 16.0;
}

double StamEigen::term_factor(int t, int m) const {
  const double l = term_lambda[t];
  if (term_jordan[t]) return m == 0 ? 0.0 : m * std::pow(l, m - 1);
  return std::pow(l, m);
}

Eigen::MatrixXd StamEigen::power(int m) const {
  Eigen::VectorXd f(n_terms());
  for (int t = 0; t < n_terms(); ++t) f(t) = term_factor(t, m);
  return V * f.asDiagonal() * proj;
}

namespace {

// Local topology of the 2N+8 points, vertex index = position in the Stam order.
PolygonTopology stam_topology(int N) {
  PolygonTopology t;
  auto e = [N](int i) { return 1 + 2 * (((i % N) + N) % N); };
  auto f = [N](int i) { return 2 + 2 * (((i % N) + N) % N); };
  const int o = 2 * N + 1;
  for (int i = 0; i < N; ++i) t.add_face({0, e(i), f(i), e(i + 1)});
  t.add_face({f(N - 1), o + 0, o + 1, e(0)});  // Q[0][2]
  t.add_face({e(0), o + 1, o + 2, f(0)});      // Q[1][2]
  t.add_face({f(0), o + 2, o + 3, o + 4});     // Q[2][2]
  t.add_face({e(1), f(0), o + 4, o + 5});      // Q[2][1]
  t.add_face({f(1), e(1), o + 5, o + 6});      // Q[2][0]
  t.n_vertices = 2 * N + 8;
  t.build_twins();
  return t;
}

Eigen::MatrixXd rows_of(const WeightRows& w, const std::vector<int>& ids, int cols) {
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(static_cast<int>(ids.size()), cols);
  for (size_t r = 0; r < ids.size(); ++r) {
    if (w[ids[r]].empty()) throw std::logic_error("stam_eigen: incomplete local neighbourhood");
    for (auto [c, x] : w[ids[r]]) M(static_cast<int>(r), c) = x;
  }
  return M;
}

// Eigen-decompose a small real block; eigenvalues must be real and distinct enough.
void small_eigen(const Eigen::MatrixXd& B, Eigen::VectorXd& vals, Eigen::MatrixXd& vecs, Eigen::MatrixXd& inv) {
  Eigen::EigenSolver<Eigen::MatrixXd> es(B);
  if (es.info() != Eigen::Success) throw std::runtime_error("stam_eigen: eigen solver failed");
  const double scale = std::max(1.0, B.cwiseAbs().maxCoeff());
  if (es.eigenvalues().imag().cwiseAbs().maxCoeff() > 1e-12 * scale)
    throw std::runtime_error("stam_eigen: complex eigenvalue");
  vals = es.eigenvalues().real();
  vecs = es.eigenvectors().real();
  inv = vecs.fullPivLu().inverse();
}

}  // namespace

std::shared_ptr<const StamEigen> compute_stam_eigen(int N) {
  if (N < 3) throw std::invalid_argument("stam_eigen: valence " + std::to_string(N) + " < 3");
  auto E = std::make_shared<StamEigen>();
  E->valence = N;
  const int K = 2 * N + 8, M = 2 * N + 1;
  E->size = K;

  // Subdivision matrix and picking, from one local refinement step.
  PolygonTopology top = stam_topology(N);
  WeightRows w;
  PolygonTopology child = refine_local_topology(top, w);
  std::vector<int> ids;
  if (!gather_corner_patch(child, 0, ids)) throw std::logic_error("stam_eigen: child patch");
  E->A = rows_of(w, ids, K);
  for (int k = 1; k < 4; ++k) {
    std::vector<int> patch;
    if (!gather_corner_patch(child, 4 * k, patch)) throw std::logic_error("stam_eigen: sub-patch");
    int grid[16];
    grid_from_corner_patch(patch.data(), grid);
    E->pick[k] = rows_of(w, std::vector<int>(grid, grid + 16), K);
  }
  const Eigen::MatrixXd S = E->A.topLeftCorner(M, M);
  const Eigen::SparseMatrix<double> S_sparse = S.sparseView();  // O(N) non-zeros per block product
  const Eigen::MatrixXd S11 = E->A.bottomLeftCorner(7, M);
  const Eigen::MatrixXd S12 = E->A.bottomRightCorner(7, 7);

  // Real Fourier basis: edge neighbours at angles 2 pi i / N, diagonals half a step on.
  // Blocks of columns that S leaves invariant.
  std::vector<std::vector<Eigen::VectorXd>> blocks;
  {
    Eigen::VectorXd c = Eigen::VectorXd::Zero(M), e0 = c, f0 = c;
    c(0) = 1;
    for (int i = 0; i < N; ++i) e0(1 + 2 * i) = f0(2 + 2 * i) = 1.0 / std::sqrt(double(N));
    blocks.push_back({c, e0, f0});
  }
  for (int om = 1; 2 * om < N; ++om) {
    Eigen::VectorXd ce = Eigen::VectorXd::Zero(M), cf = ce, se = ce, sf = ce;
    const double s = std::sqrt(2.0 / N);
    for (int i = 0; i < N; ++i) {
      const double te = 2 * M_PI * om * i / N, tf = 2 * M_PI * om * (i + 0.5) / N;
      ce(1 + 2 * i) = s * std::cos(te);
      cf(2 + 2 * i) = s * std::cos(tf);
      se(1 + 2 * i) = s * std::sin(te);
      sf(2 + 2 * i) = s * std::sin(tf);
    }
    blocks.push_back({ce, cf});
    blocks.push_back({se, sf});
  }
  if (N % 2 == 0) {
    Eigen::VectorXd ae = Eigen::VectorXd::Zero(M), af = ae;
    for (int i = 0; i < N; ++i) ae(1 + 2 * i) = af(2 + 2 * i) = (i % 2 ? -1.0 : 1.0) / std::sqrt(double(N));
    blocks.push_back({ae, af});
  }
  // S = U diag(lam) Uinv.
  Eigen::MatrixXd U(M, M), Uinv(M, M);
  Eigen::VectorXd lam(M);
  int col = 0, cos1 = -1, sin1 = -1;
  for (size_t b = 0; b < blocks.size(); ++b) {
    const int n = static_cast<int>(blocks[b].size());
    Eigen::MatrixXd Qb(M, n);
    for (int j = 0; j < n; ++j) Qb.col(j) = blocks[b][j];
    const Eigen::MatrixXd SQ = S_sparse * Qb;
    const Eigen::MatrixXd Bb = Qb.transpose() * SQ;
    Eigen::VectorXd vals;
    Eigen::MatrixXd vecs, inv;
    small_eigen(Bb, vals, vecs, inv);
    const Eigen::MatrixXd Ub = Qb * vecs, Ubinv = inv * Qb.transpose();
    for (int j = 0; j < n; ++j) {
      U.col(col) = Ub.col(j);
      Uinv.row(col) = Ubinv.row(j);
      lam(col) = vals(j);
      if (b == 1 || b == 2) {  // frequency 1 (cos, sin): the larger root is subdominant
        int other = -1;
        vals.maxCoeff(&other);
        if (j == other) (b == 1 ? cos1 : sin1) = col;
      }
      ++col;
    }
  }
  // S12 = W diag(mu) Winv.
  Eigen::VectorXd mu;
  Eigen::MatrixXd W, Winv;
  small_eigen(S12, mu, W, Winv);
  const Eigen::MatrixXd C = Winv * S11 * U;  // 7 x M

  // Terms (see header): S terms, S12 terms, Jordan terms for coinciding eigenvalues.
  const double coincide = 1e-9;
  std::vector<Eigen::VectorXd> vcols;
  std::vector<Eigen::RowVectorXd> prows;
  auto push = [&](double l, bool jordan, const Eigen::VectorXd& v, const Eigen::RowVectorXd& p) {
    E->term_lambda.push_back(l);
    E->term_jordan.push_back(jordan);
    vcols.push_back(v);
    prows.push_back(p);
  };
  for (int i = 0; i < M; ++i) {
    Eigen::VectorXd v = Eigen::VectorXd::Zero(K);
    v.head(M) = U.col(i);
    for (int j = 0; j < 7; ++j)
      if (std::abs(lam(i) - mu(j)) > coincide) v.tail(7) += W.col(j) * (C(j, i) / (lam(i) - mu(j)));
    Eigen::RowVectorXd p = Eigen::RowVectorXd::Zero(K);
    p.head(M) = Uinv.row(i);
    double l = lam(i);
    if (std::abs(l - 1.0) < 1e-12) {
      l = 1.0;
      E->constant_term = static_cast<int>(E->term_lambda.size());
    }
    if (i == cos1) E->tangent_terms[0] = static_cast<int>(E->term_lambda.size());
    if (i == sin1) E->tangent_terms[1] = static_cast<int>(E->term_lambda.size());
    push(l, false, v, p);
  }
  for (int j = 0; j < 7; ++j) {
    Eigen::VectorXd v = Eigen::VectorXd::Zero(K);
    v.tail(7) = W.col(j);
    Eigen::RowVectorXd p = Eigen::RowVectorXd::Zero(K), pj = Eigen::RowVectorXd::Zero(K);
    p.tail(7) = Winv.row(j);
    bool jordan = false;
    for (int i = 0; i < M; ++i) {
      if (std::abs(lam(i) - mu(j)) > coincide) {
        p.head(M) -= Uinv.row(i) * (C(j, i) / (lam(i) - mu(j)));
      } else {
        pj.head(M) += Uinv.row(i) * C(j, i);
        jordan = true;
      }
    }
    push(mu(j), false, v, p);
    if (jordan) push(mu(j), true, v, pj);
  }
  const int T = static_cast<int>(vcols.size());
  E->V.resize(K, T);
  E->proj.resize(T, K);
  for (int t = 0; t < T; ++t) {
    E->V.col(t) = vcols[t];
    E->proj.row(t) = prows[t];
  }
  if (E->constant_term < 0 || E->tangent_terms[0] < 0 || E->tangent_terms[1] < 0)
    throw std::logic_error("stam_eigen: eigenvalue 1 or subdominant pair not found");
  {  // scale the eigenvalue-1 term so its vector is the all-ones vector (partition of unity)
    const int c = E->constant_term;
    const double s = E->V(0, c);
    E->V.col(c) /= s;
    E->proj.row(c) *= s;
  }
  for (int k = 1; k < 4; ++k) E->pick_terms[k] = E->pick[k] * E->V;
  E->lambda = E->term_lambda[E->tangent_terms[0]];
  E->mu = 0;
  for (int t = 0; t < T; ++t) {
    const double a = std::abs(E->term_lambda[t]);
    if (a < E->lambda * (1 - 1e-12) && a > E->mu) E->mu = a;
  }
  return E;
}

const StamEigen& stam_eigen(int valence) {
  static std::mutex mutex;
  static std::map<int, std::shared_ptr<const StamEigen>> cache;
  std::lock_guard<std::mutex> lock(mutex);
  auto& slot = cache[valence];
  if (!slot) slot = compute_stam_eigen(valence);
  return *slot;
}

}  // namespace subdiv
