#include "apps/cli/integral_verdict.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <vector>

namespace subdiv::cli {

std::string worst_faces(const LimitIntegrals& r, int i) {
  const SurfaceIntegrals& s = r.integrals;
  std::vector<int> order(s.patch_error.size());
  std::iota(order.begin(), order.end(), 0);
  auto err = [&](int p) { return std::isfinite(s.patch_error[p][i]) ? s.patch_error[p][i] : HUGE_VAL; };
  const size_t k = std::min<size_t>(3, order.size());
  std::partial_sort(order.begin(), order.begin() + k, order.end(), [&](int a, int b) { return err(a) > err(b); });
  std::string out = "largest at face";
  for (size_t j = 0; j < k; ++j) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%s %d (%.2g)", j ? "," : "", r.patch_face[order[j]], s.patch_error[order[j]][i]);
    out += buf;
  }
  return out;
}

std::string integrals_above_tolerance(const LimitIntegrals& r, double tol) {
  const SurfaceIntegrals& s = r.integrals;
  std::string why;
  auto add = [&](const std::string& w) { why += (why.empty() ? "" : "; ") + w; };
  for (int i = 0; i < kIntegrandCount; ++i) {
    if (i == static_cast<int>(Integrand::Volume) && !r.closed) continue;  // not reported on an open surface
    const double v = s.value[i], e = s.error[i];
    if (!std::isfinite(v)) {
      add(std::string(integrand_name(Integrand(i))) + " is not finite (" + worst_faces(r, i) + ")");
    } else if (!(e <= 10 * tol * std::max(1.0, std::abs(v)))) {  // also catches a nan estimate
      char buf[160];
      std::snprintf(buf, sizeof buf, "%s has error estimate %.2g for the value %.6g, above the tolerance %.2g (",
                    integrand_name(Integrand(i)), e, v, tol);
      add(buf + worst_faces(r, i) + ")");
    }
  }
  return why;
}

}  // namespace subdiv::cli
