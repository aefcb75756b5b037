// Fair a cage with the Willmore energy (int H^2 dA on the exact limit surface) and report the
// energies before and after, as `subdiv optimize IN --energy willmore=1 -o OUT` prints them.
//   fair_cage IN OUT [MAX_ITER]
#include <subdiv/subdiv.h>

#include <cstdio>
#include <exception>
#include <string>
#include <vector>

namespace so = subdiv::optimize;

static void energy_line(const char* label, const subdiv::LimitIntegrals& I) {
  using subdiv::Integrand;
  std::printf("%s: area %.12g  willmore %.12g  thinplate %.12g\n", label, I.integrals[Integrand::Area],
              I.integrals[Integrand::H2], I.integrals[Integrand::ThinPlate]);
}

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: %s IN OUT [MAX_ITER]\n", argv[0]);
    return 2;
  }
  try {
    const subdiv::Mesh mesh = subdiv::read_mesh(argv[1]);
    so::FairingOptions opts;  // the CLI's defaults: L-BFGS, 500 iterations, tol 1e-9
    opts.weights = so::parse_energy_spec("willmore=1");
    opts.max_iterations = argc > 3 ? std::stoi(argv[3]) : 500;
    opts.tol = 1e-9;
    const std::vector<char> fixed(mesh.n_vertices(), 0);  // every vertex free
    const so::FairingResult r = so::fair(mesh, fixed, opts);
    subdiv::write_mesh(r.mesh, argv[2]);
    energy_line("before", r.before);
    if (r.after_measured) energy_line("after", r.after);
    std::printf("%s after %d iterations\n", so::status_name(r.status), r.iterations);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fair_cage: %s\n", e.what());
    return 1;
  }
  return 0;
}
