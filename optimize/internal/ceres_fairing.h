// Internal: one unconstrained (or penalised) fairing solve with Ceres, used by fairing.cpp.
#pragma once

#include "optimize/fairing.h"

#include <cmath>
#include <string>
#include <vector>

namespace subdiv::optimize::internal {

//! Augmented-Lagrangian penalty lambda c + rho/2 c^2 on c = (M(X) - target) / target, M the
//! kept quantity on the fixed quadrature (none when kept == None).
struct Penalty {
  FairingEnergy::Kept kept = FairingEnergy::Kept::None;
  double target = 1, lambda = 0, rho = 0;
};

struct InnerResult {
  int iterations = 0;
  FairingStatus status = FairingStatus::Failed;
  double remaining = NAN;  // at the iteration limit: estimated relative distance of E above its limit
  std::string message, report;
};

//! Minimise from X (updated in place to the best accepted iterate); `iteration0` and `t0`
//! continue the numbering and clock of earlier rounds; history gets one entry a step.
InnerResult solve_inner(const FairingEnergy& energy, const std::vector<char>& fixed, const Penalty& penalty,
                        const FairingOptions& opts, std::vector<Vec3>& X, int iteration0, int outer, double t0,
                        std::vector<IterationInfo>& history);

//! Seconds on the steady clock (the solve's time base).
double now_seconds();

}  // namespace subdiv::optimize::internal
