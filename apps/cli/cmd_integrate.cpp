// `subdiv integrate IN [--tolerance T] [--json]`: integrals over the exact limit surface (area,
// enclosed volume, int K, int H, Willmore int H^2, thin plate int k1^2 + k2^2), the Euler
// characteristic and, for closed meshes, the Gauss-Bonnet residual |int K dA - 2 pi chi|.
// See subdiv/integrals/integrate.h for the quadrature (Gauss-Legendre, Stam's rings around EVs).
// Exit status: 0; 1 for bad input; kExitUnconverged (3) when some integral did not reach the
// tolerance or is not finite, unless --allow-unconverged (the report says which and why).
// With infinitely sharp creases or corners, or a boundary, the generalised identity
// int K dA + int kg ds (both sides of every crease, boundaries) + corner angles = 2 pi chi(pieces)
// is reported term by term (subdiv/integrals/gauss_bonnet.h); a result that did not converge
// names the faces (patches) and edges and why.
#include "apps/cli/commands.h"
#include "apps/cli/progress_bar.h"
#include "apps/cli/report_json.h"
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
  bool json = false, allow_unconverged = false, quiet = false;
  long max_evaluations = 1'000'000'000;
};

void print_gauss_bonnet(const LimitIntegrals& r) {
  const GaussBonnetTerms& gb = r.gauss_bonnet;
  if (!gb.applicable) {
    std::printf("gauss-bonnet: not applicable (%s)\n", gb.not_applicable.c_str());
    return;
  }
  if (!r.piecewise_smooth) {
    std::printf("gauss-bonnet residual |int K dA - 2 pi chi|: %.3g\n", r.gauss_bonnet_residual);
    return;
  }
  std::printf(
      "gauss-bonnet (piecewise smooth: %d crease edges, %d boundary edges, %d corner, %d dart, %d cone vertices):\n",
      gb.crease_edges, gb.boundary_edges, gb.corner_vertices, gb.dart_vertices, gb.cone_vertices);
  std::printf("  int K dA:                     %.15g\n", r.integrals[Integrand::K]);
  std::printf("  int kg ds, creases (2 sides): %.15g (error estimate %.2g)\n", gb.kg_creases, gb.kg_creases_error);
  std::printf("  int kg ds, boundaries:        %.15g (error estimate %.2g)\n", gb.kg_boundary, gb.kg_boundary_error);
  std::printf(
      "  corner angles (pi - angle):   %.15g (error estimate %.2g; %d piece corners from the sector eigen-analysis)\n",
      gb.corner_angles, gb.corner_error, gb.sector_wedges);
  std::printf("  sum:                          %.15g\n", r.gauss_bonnet_total);
  std::printf("  2 pi chi(pieces):             %.15g (chi %d of the surface - chi %d of the crease graph)\n",
              2 * M_PI * gb.chi_pieces, gb.chi_surface, gb.chi_crease_graph);
  std::printf("gauss-bonnet residual |sum - 2 pi chi(pieces)|: %.3g\n", r.gauss_bonnet_residual);
}

int run_integrate(const IntegrateArgs& a) {
  Mesh mesh = read_mesh(a.input);
  IntegrateOptions opts;
  opts.tol = a.tol;
  opts.max_evaluations = a.max_evaluations;
  ProgressBar bar = ProgressBar::for_terminal("integrate", "", a.quiet || a.json);
  opts.progress = bar.callback();
  const auto start = std::chrono::steady_clock::now();
  LimitIntegrals r = integrate_limit_surface(mesh, opts);
  bar.finish();
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const SurfaceIntegrals& s = r.integrals;
  auto value = [&](Integrand i) { return s.value[static_cast<int>(i)]; };
  auto error = [&](Integrand i) { return s.error[static_cast<int>(i)]; };
  const Integrand all[] = {Integrand::Area, Integrand::Volume, Integrand::K,
                           Integrand::H,    Integrand::H2,     Integrand::ThinPlate};
  const bool sharp = has_infinitely_sharp_features(mesh);
  const std::string why = unconverged_reason(r, a.tol, sharp);
  const int status = why.empty() || a.allow_unconverged ? 0 : kExitUnconverged;
  if (a.json) {
    const nlohmann::json j = integrate_json(a.input, a.tol, r, why, seconds);
    std::cout << j.dump(2) << "\n";
    if (status)
      std::cerr << "subdiv: integrate: " << a.input << ": not converged: " << why << " (exit " << status
                << "; --allow-unconverged accepts it)\n";
    return status;
  }
  std::printf("file: %s\n", a.input.c_str());
  const char* labels[] = {
      "area", "volume", "int K dA", "int H dA", "int H^2 dA (Willmore)", "int k1^2+k2^2 dA (thin plate)"};
  for (Integrand i : all) {
    if (i == Integrand::Volume && !r.closed) {
      std::printf("volume: - (open surface)\n");
      continue;
    }
    std::printf("%s: %.15g (error estimate %.2g)\n", labels[static_cast<int>(i)], value(i), error(i));
  }
  std::printf("euler characteristic: %d\n", r.euler_characteristic);
  print_gauss_bonnet(r);
  std::printf("exact evaluation: %s\n", r.exact ? "yes" : "no (boundaries/creases approximated)");
  std::printf("converged: %s\n", why.empty() ? "yes" : ("no: " + why).c_str());
  std::printf("evaluation points: %ld (deepest ring %d)\n", s.evaluations, s.deepest_ring);
  std::printf("time: %.3f s\n", seconds);
  std::fflush(stdout);
  if (status)
    std::cerr << "subdiv: integrate: " << a.input << ": not converged (exit " << status
              << "; --allow-unconverged accepts it)\n";
  return status;
}

}  // namespace

SUBDIV_REGISTER_COMMAND(integrate, "integrate",
                        "Integrals over the exact limit surface (area, volume, curvature energies, Gauss-Bonnet)",
                        [](CLI::App& sub) {
                          auto a = std::make_shared<IntegrateArgs>();
                          sub.add_option("input", a->input, "control mesh (.obj, .off, .ply)")->required();
                          sub.add_option(
                                 "--tolerance,--tol", a->tol,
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
                          sub.add_option("--max-evaluations", a->max_evaluations,
                                         "limit-surface evaluations at most (default 1e9, a few minutes); past "
                                         "it the integrals stop refining and are reported not converged")
                              ->check(CLI::Range(1000L, 1'000'000'000'000L));
                          sub.add_flag("--json", a->json, "machine-readable output");
                          sub.add_flag("-q,--quiet", a->quiet, "No progress bar");
                          sub.add_flag("--allow-unconverged", a->allow_unconverged,
                                       "exit 0 even when an integral did not converge (else exit 3)");
                          return [a]() { return run_integrate(*a); };
                        });

}  // namespace subdiv::cli
