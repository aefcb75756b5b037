// `subdiv integrate IN [--tol T] [--json]`: integrals over the exact limit surface (area,
// enclosed volume, int K, int H, Willmore int H^2, thin plate int k1^2 + k2^2), the Euler
// characteristic and, for closed meshes, the Gauss-Bonnet residual |int K dA - 2 pi chi|.
// See subdiv/integrals/integrate.h for the quadrature (Gauss-Legendre, Stam's rings around EVs).
// Exit status: 0; 1 for bad input; kExitUnconverged (3) when some integral did not reach the
// tolerance or is not finite, unless --allow-unconverged (the report says which and why).
// With infinitely sharp creases or corners the curvature concentrated on the crease curves is
// not in int K dA, so the smooth Gauss-Bonnet residual is reported as not applicable.
#include "apps/cli/commands.h"
#include "mesh/mesh_io.h"
#include "subdiv/integrals/integrate.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>

namespace subdiv::cli {
namespace {

constexpr int kExitUnconverged = 3;

struct IntegrateArgs {
  std::string input;
  double tol = 1e-8;
  bool json = false, allow_unconverged = false;
};

// Infinitely sharp creases or corners: the limit is only piecewise smooth.
bool has_sharp_features(const Mesh& m) {
  for (double s : m.edge_sharpness)
    if (s >= kInfiniteSharpness) return true;
  for (double s : m.vertex_sharpness)
    if (s >= kInfiniteSharpness) return true;
  return false;
}

// Why the result cannot be trusted as it stands ("" when it can).
std::string unconverged_reason(const SurfaceIntegrals& s, double tol, bool sharp) {
  std::string why;
  auto add = [&](const std::string& w) { why += (why.empty() ? "" : "; ") + w; };
  for (int i = 0; i < kIntegrandCount; ++i) {
    const double v = s.value[i], e = s.error[i];
    if (!std::isfinite(v)) {
      add(std::string(integrand_name(Integrand(i))) + " is not finite");
    } else if (!(e <= 10 * tol * std::max(1.0, std::abs(v)))) {  // also catches a nan estimate
      char buf[160];
      std::snprintf(buf, sizeof buf, "%s has error estimate %.2g for the value %.6g, above --tol", integrand_name(Integrand(i)), e, v);
      add(buf);
    }
  }
  if (!s.converged)
    add("some patch did not meet its share of --tol within the quadrature's order and split limits (EV rings to depth " +
        std::to_string(s.deepest_ring) + ")");
  if (!why.empty() && sharp)
    why += " (curvature is unbounded at infinitely sharp corners and crease ends: H^2 and k1^2+k2^2 may diverge there)";
  return why;
}

int run_integrate(const IntegrateArgs& a) {
  Mesh mesh = read_mesh(a.input);
  IntegrateOptions opts;
  opts.tol = a.tol;
  const auto start = std::chrono::steady_clock::now();
  LimitIntegrals r = integrate_limit_surface(mesh, opts);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const SurfaceIntegrals& s = r.integrals;
  auto value = [&](Integrand i) { return s.value[static_cast<int>(i)]; };
  auto error = [&](Integrand i) { return s.error[static_cast<int>(i)]; };
  const Integrand all[] = {Integrand::Area, Integrand::Volume, Integrand::K,
                           Integrand::H,    Integrand::H2,     Integrand::ThinPlate};
  const bool sharp = has_sharp_features(mesh);
  const std::string why = unconverged_reason(s, a.tol, sharp);
  const int status = why.empty() || a.allow_unconverged ? 0 : kExitUnconverged;
  if (a.json) {
    nlohmann::json j;
    j["file"] = a.input;
    j["tolerance"] = a.tol;
    for (Integrand i : all) {
      if (i == Integrand::Volume && !r.closed) continue;
      j["integrals"][integrand_name(i)] = {{"value", value(i)}, {"error_estimate", error(i)}};
    }
    j["euler_characteristic"] = r.euler_characteristic;
    j["closed"] = r.closed;
    if (r.closed && !sharp) j["gauss_bonnet_residual"] = r.gauss_bonnet_residual;
    if (r.closed && sharp) j["gauss_bonnet_residual"] = nullptr;  // not applicable: curvature on crease curves
    if (!why.empty()) j["unconverged_reason"] = why;
    j["exact_evaluation"] = r.exact;
    j["converged"] = why.empty();              // every integral finite and within --tol
    j["quadrature_converged"] = s.converged;  // the integrator's own verdict on its patches
    j["evaluation_points"] = s.evaluations;
    j["deepest_ring"] = s.deepest_ring;
    j["seconds"] = seconds;
    std::cout << j.dump(2) << "\n";
    if (status) std::cerr << "subdiv: integrate: " << a.input << ": not converged: " << why << " (exit " << status
                          << "; --allow-unconverged accepts it)\n";
    return status;
  }
  std::printf("file: %s\n", a.input.c_str());
  const char* labels[] = {"area", "volume", "int K dA", "int H dA", "int H^2 dA (Willmore)",
                          "int k1^2+k2^2 dA (thin plate)"};
  for (Integrand i : all) {
    if (i == Integrand::Volume && !r.closed) {
      std::printf("volume: - (open surface)\n");
      continue;
    }
    std::printf("%s: %.15g (error estimate %.2g)\n", labels[static_cast<int>(i)], value(i), error(i));
  }
  std::printf("euler characteristic: %d\n", r.euler_characteristic);
  if (r.closed && !sharp)
    std::printf("gauss-bonnet residual |int K dA - 2 pi chi|: %.3g\n", r.gauss_bonnet_residual);
  if (r.closed && sharp)
    std::printf("gauss-bonnet residual: not applicable (infinitely sharp creases or corners: their curvature lies on "
                "the crease curves, outside int K dA)\n");
  std::printf("exact evaluation: %s\n", r.exact ? "yes" : "no (boundaries/creases approximated)");
  std::printf("converged: %s\n", why.empty() ? "yes" : ("no: " + why).c_str());
  std::printf("evaluation points: %ld (deepest ring %d)\n", s.evaluations, s.deepest_ring);
  std::printf("time: %.3f s\n", seconds);
  std::fflush(stdout);
  if (status) std::cerr << "subdiv: integrate: " << a.input << ": not converged (exit " << status
                        << "; --allow-unconverged accepts it)\n";
  return status;
}

}  // namespace

SUBDIV_REGISTER_COMMAND(integrate, "integrate",
                        "Integrals over the exact limit surface (area, volume, curvature energies, Gauss-Bonnet)",
                        [](CLI::App& sub) {
                          auto a = std::make_shared<IntegrateArgs>();
                          sub.add_option("input", a->input, "control mesh (.obj, .off)")->required();
                          sub.add_option("--tol", a->tol,
                                         "target error of each integral, relative to max(1, int |f| dA); any number > 0")
                              ->check(CLI::Validator(
                                  [](std::string& s) -> std::string {
                                    char* end = nullptr;
                                    double x = std::strtod(s.c_str(), &end);
                                    if (end == s.c_str() || *end != 0 || !(x > 0) || !std::isfinite(x))
                                      return "must be a positive number, got '" + s + "'";
                                    return "";
                                  },
                                  "POSITIVE"));
                          sub.add_flag("--json", a->json, "machine-readable output");
                          sub.add_flag("--allow-unconverged", a->allow_unconverged,
                                       "exit 0 even when an integral did not converge (else exit 3)");
                          return [a]() { return run_integrate(*a); };
                        });

}  // namespace subdiv::cli
