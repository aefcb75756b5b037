// fairing_energy: the weighted fairing energy of a control mesh, integrated on the exact limit
// surface with a fixed quadrature (fairing_quadrature.h), and its analytic gradient through
// the limit stencils.
//
//   E(X) = w_area A(X) / d^2 + w_willmore int H^2 dA + w_thinplate int k1^2 + k2^2 dA
//          + w_fidelity sum_i |X_i - X0_i|^2 / d^2
// with d the bounding-box diagonal of the input cage X0, so every term is dimensionless and
// the weights mean the same at any model scale. The enclosed volume (1/3) int P.n dA is
// evaluated alongside (for --keep volume).
#pragma once

#include "mesh/mesh.h"
#include "optimize/fairing_quadrature.h"

#include <cmath>
#include <vector>

namespace subdiv::optimize {

struct EnergyWeights {
  double area = 0, willmore = 0, thinplate = 0, fidelity = 0;
  bool uses_curvature() const { return willmore > 0 || thinplate > 0; }
  //! Only scale-invariant terms (Willmore, thin plate) have weight.
  bool scale_invariant() const { return area == 0 && fidelity == 0; }
};

//! Term values (unweighted: area in model units squared, fidelity sum |dX|^2 / d^2).
struct EnergyTerms {
  double area = 0, volume = 0, willmore = 0, thinplate = 0, fidelity = 0;
  double total = 0;    // the weighted objective E
  int degenerate = 0;  // samples with a zero area element
  int first_degenerate_face = -1;
  // Smallest area element over the samples relative to its value on the reference (a patch
  // folding towards zero area shows here), and the face where it is.
  double min_area_ratio = INFINITY;
  int min_area_face = -1;
};

class FairingEnergy {
 public:
  //! `reference`: the input control points X0 (fidelity and d).
  FairingEnergy(const FairingQuadrature& quadrature, const std::vector<Vec3>& reference, const EnergyWeights& w);

  //! What `grad_kept` of evaluate() is the gradient of.
  enum class Kept { None, Volume, Area };
  //! E and its terms at X (all control points); with `grad` (resized to n_vertices), the
  //! gradient of E over every vertex; with `grad_kept`, the gradient of the raw volume or
  //! area (for constraints).
  EnergyTerms evaluate(const std::vector<Vec3>& X, std::vector<Vec3>* grad, Kept kept = Kept::None,
                       std::vector<Vec3>* grad_kept = nullptr) const;

  const FairingQuadrature& quadrature() const { return Q_; }
  const EnergyWeights& weights() const { return w_; }
  const std::vector<Vec3>& reference() const { return X0_; }
  double diagonal() const { return diag_; }

 private:
  const FairingQuadrature& Q_;
  std::vector<Vec3> X0_;
  EnergyWeights w_;
  double diag_ = 1;
  std::vector<double> J0_;  // area element per sample on the reference
};

double bbox_diagonal(const std::vector<Vec3>& X);

}  // namespace subdiv::optimize
