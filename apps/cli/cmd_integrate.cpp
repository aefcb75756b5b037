// `subdiv integrate IN [--tol T] [--json]`: integrals over the exact limit surface (area,
// enclosed volume, int K, int H, Willmore int H^2, thin plate int k1^2 + k2^2), the Euler
// characteristic and, for closed meshes, the Gauss-Bonnet residual |int K dA - 2 pi chi|.
// See subdiv/integrate.h for the quadrature (Gauss-Legendre, Stam's rings around EVs).
#include "apps/cli/commands.h"
#include "mesh/mesh_io.h"
#include "subdiv/integrate.h"

#include <nlohmann/json.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>

namespace subdiv::cli {
namespace {

struct IntegrateArgs {
  std::string input;
  double tol = 1e-8;
  bool json = false;
};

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
    if (r.closed) j["gauss_bonnet_residual"] = r.gauss_bonnet_residual;
    j["exact_evaluation"] = r.exact;
    j["converged"] = s.converged;
    j["evaluation_points"] = s.evaluations;
    j["deepest_ring"] = s.deepest_ring;
    j["seconds"] = seconds;
    std::cout << j.dump(2) << "\n";
    return 0;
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
  if (r.closed)
    std::printf("gauss-bonnet residual |int K dA - 2 pi chi|: %.3g\n", r.gauss_bonnet_residual);
  std::printf("exact evaluation: %s\n", r.exact ? "yes" : "no (boundaries/creases approximated)");
  std::printf("converged: %s\n", s.converged ? "yes" : "no");
  std::printf("evaluation points: %ld (deepest ring %d)\n", s.evaluations, s.deepest_ring);
  std::printf("time: %.3f s\n", seconds);
  return 0;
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
                          return [a]() { return run_integrate(*a); };
                        });

}  // namespace subdiv::cli
