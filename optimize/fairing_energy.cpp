#include "optimize/fairing_energy.h"

#include "optimize/energy_density.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>

namespace subdiv::optimize {

namespace {
// Fixed chunks, summed in order: results do not depend on the thread schedule.
constexpr int kChunks = 8;
}  // namespace

double bbox_diagonal(const std::vector<Vec3>& X) {
  if (X.empty()) return 0;
  Vec3 lo = X[0], hi = X[0];
  for (const Vec3& p : X) lo.minimize(p), hi.maximize(p);
  return (hi - lo).norm();
}

FairingEnergy::FairingEnergy(const FairingQuadrature& q, const std::vector<Vec3>& reference, const EnergyWeights& w)
    : Q_(q), X0_(reference), w_(w) {
  diag_ = bbox_diagonal(X0_);
  if (!(diag_ > 0)) diag_ = 1;
  const LimitStencilTable& T = Q_.stencils;
  J0_.resize(T.n_samples());
  for (int s = 0; s < T.n_samples(); ++s) {
    const StencilValues d = T.apply(s, X0_.data());
    J0_[s] = OpenMesh::cross(d[1], d[2]).norm();
  }
}

EnergyTerms FairingEnergy::evaluate(const std::vector<Vec3>& X, std::vector<Vec3>* grad, Kept kept,
                                    std::vector<Vec3>* grad_kept) const {
  const LimitStencilTable& T = Q_.stencils;
  const int S = T.n_samples(), V = T.n_control_vertices();
  const double inv_d2 = 1 / (diag_ * diag_);
  const double area_coef = w_.area * inv_d2;
  if (kept == Kept::None) grad_kept = nullptr;
  struct Chunk {
    EnergyTerms terms;
    std::vector<Vec3> grad, grad_kept;
  };
  std::vector<Chunk> chunks(kChunks);
  tbb::parallel_for(0, kChunks, [&](int c) {
    Chunk& ch = chunks[c];
    if (grad) ch.grad.assign(V, Vec3(0, 0, 0));
    if (grad_kept) ch.grad_kept.assign(V, Vec3(0, 0, 0));
    const int s0 = static_cast<int>(static_cast<long>(S) * c / kChunks);
    const int s1 = static_cast<int>(static_cast<long>(S) * (c + 1) / kChunks);
    for (int s = s0; s < s1; ++s) {
      const PointJet d = T.apply(s, X.data());
      const double wa = Q_.w_area[s], wc = Q_.w_curv[s];
      DensityWeights dw;
      dw.area = area_coef * wa;
      dw.willmore = w_.willmore * wc;
      dw.thinplate = w_.thinplate * wc;
      PointJet g;
      g.fill(Vec3(0, 0, 0));
      const Densities e = densities(d, dw, grad ? &g : nullptr);
      if (e.degenerate) {
        if (ch.terms.degenerate++ == 0) ch.terms.first_degenerate_face = T.sample(s).face;
      }
      if (J0_[s] > 0) {
        const double ratio = e.degenerate ? 0.0 : e.area / J0_[s];
        if (ratio < ch.terms.min_area_ratio) {
          ch.terms.min_area_ratio = ratio;
          ch.terms.min_area_face = T.sample(s).face;
        }
      }
      ch.terms.area += wa * e.area;
      ch.terms.volume += wa * e.volume;
      ch.terms.willmore += wc * e.willmore;
      ch.terms.thinplate += wc * e.thinplate;
      const int* idx = T.support(T.sample(s).face);
      const long b = T.begin(s), end = T.end(s);
      if (grad)
        for (long k = b; k < end; ++k) {
          const StencilWeights& w = T.weight(k);
          Vec3& out = ch.grad[idx[k - b]];
          for (int p = 0; p < kStencilParts; ++p) out += w[p] * g[p];
        }
      if (grad_kept) {
        DensityWeights kw;
        (kept == Kept::Volume ? kw.volume : kw.area) = wa;
        PointJet gk;
        gk.fill(Vec3(0, 0, 0));
        densities(d, kw, &gk);
        for (long k = b; k < end; ++k) {
          const StencilWeights& w = T.weight(k);
          Vec3& out = ch.grad_kept[idx[k - b]];
          for (int p = 0; p < kStencilParts; ++p) out += w[p] * gk[p];
        }
      }
    }
  });
  EnergyTerms t;
  if (grad) grad->assign(V, Vec3(0, 0, 0));
  if (grad_kept) grad_kept->assign(V, Vec3(0, 0, 0));
  for (const Chunk& ch : chunks) {
    t.area += ch.terms.area;
    t.volume += ch.terms.volume;
    t.willmore += ch.terms.willmore;
    t.thinplate += ch.terms.thinplate;
    if (ch.terms.min_area_ratio < t.min_area_ratio) {
      t.min_area_ratio = ch.terms.min_area_ratio;
      t.min_area_face = ch.terms.min_area_face;
    }
    if (ch.terms.degenerate && t.first_degenerate_face < 0) t.first_degenerate_face = ch.terms.first_degenerate_face;
    t.degenerate += ch.terms.degenerate;
    if (grad)
      for (int v = 0; v < V; ++v) (*grad)[v] += ch.grad[v];
    if (grad_kept)
      for (int v = 0; v < V; ++v) (*grad_kept)[v] += ch.grad_kept[v];
  }
  for (int v = 0; v < V; ++v) t.fidelity += (X[v] - X0_[v]).sqrnorm();
  t.fidelity *= inv_d2;
  if (grad && w_.fidelity > 0)
    for (int v = 0; v < V; ++v) (*grad)[v] += (2 * w_.fidelity * inv_d2) * (X[v] - X0_[v]);
  t.total =
      w_.area * inv_d2 * t.area + w_.willmore * t.willmore + w_.thinplate * t.thinplate + w_.fidelity * t.fidelity;
  return t;
}

}  // namespace subdiv::optimize
