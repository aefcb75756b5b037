// integral_verdict: whether subdiv::integrate's result meets the tolerance that was asked for,
// said in one line that names the integrals and the faces concerned. Shared by `integrate` and
// by `optimize`/`smooth` (their before/after integrals), so that "not converged" means the same
// in both: an integral whose error estimate exceeds the tolerance (or is not finite), never a
// patch that hit a refinement limit with its error within the tolerance.
#pragma once

#include "subdiv/integrals/integrate.h"

#include <string>

namespace subdiv::cli {

//! The faces whose patches carry most of integrand i's error: "largest at face 12 (3e-07), 40 (1e-07)".
std::string worst_faces(const LimitIntegrals& r, int i);

//! The integrals not finite or with an error estimate above 10 tol max(1, |value|) (integrate's
//! tolerance is relative to max(1, int |f| dA)), each with its faces; "" when every one is within.
std::string integrals_above_tolerance(const LimitIntegrals& r, double tol);

}  // namespace subdiv::cli
