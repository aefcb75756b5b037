// Fairing (optimize/fairing.h): solver convergence, quadrature accuracy and speed.
//
//   optimize_bench --charts DIR   DIR/optimize_history.csv: energy against iterations and wall
//       time for lm, dogleg, lbfgs and ncg on the Willmore sphere (96-face cube cage, volume
//       kept), the Willmore torus (24 x 12 cage, R/r = 3) and the catenoid (24 x 8 tube, ends
//       fixed), with the analytic optimum; DIR/optimize_quadrature.csv: quadrature energy
//       error against samples and evaluation time (orders 2..8) on the faired sphere and
//       Spot; DIR/optimize_optima.csv: the optima against the analytic values.
//       bench/plot_optimize.py draws the charts.
//   optimize_bench --timing       medians: sphere to a relative change of 1e-8 per solver, one
//       L-BFGS iteration and one energy+gradient evaluation on a 10,086-face cage, smoothing
//       Spot with the `smooth` preset.
#include "mesh/mesh_io.h"
#include "mesh/primitives.h"
#include "optimize/fairing.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

using namespace subdiv;
using namespace subdiv::optimize;

namespace {

double now() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

struct Problem {
  std::string name;
  Mesh mesh;
  std::vector<char> fixed;
  FairingOptions options;
  double analytic = 0;  // optimal energy (for the catenoid: filled in from the boundary)
};

double catenoid_area(const Mesh& m, int around, double h) {
  const LimitEvaluator eval(m);
  double rb = 0;
  for (int i = 0; i < around; ++i)
    for (int k = 0; k < 8; ++k) {
      const Vec3 p = eval.evaluate(i, k / 8.0, 0).P;
      rb += std::hypot(p[0], p[1]) / (8 * around);
    }
  double lo = h / 1.1997, hi = rb;
  for (int it = 0; it < 200; ++it) {
    const double mid = 0.5 * (lo + hi);
    (mid * std::cosh(h / mid) > rb ? hi : lo) = mid;
  }
  const double a = 0.5 * (lo + hi);
  return M_PI * a * (2 * h + a * std::sinh(2 * h / a));
}

std::vector<Problem> problems() {
  std::vector<Problem> out;
  {
    Problem p{"sphere", make_box_grid(4), {}, {}, 4 * M_PI};
    p.fixed.assign(p.mesh.n_vertices(), 0);
    p.options.weights.willmore = 1;
    p.options.keep = Keep::Volume;
    out.push_back(p);
  }
  {
    Problem p{"torus", make_torus(24, 12, 3, 1), {}, {}, 2 * M_PI * M_PI};
    p.fixed.assign(p.mesh.n_vertices(), 0);
    p.options.weights.willmore = 1;
    out.push_back(p);
  }
  {
    Problem p{"catenoid", make_tube(24, 8, 1, 0.5), {}, {}, 0};
    p.fixed.assign(p.mesh.n_vertices(), 0);
    for (int i = 0; i < 24; ++i) p.fixed[i] = p.fixed[8 * 24 + i] = 1;
    p.options.weights.area = 1;
    p.analytic = catenoid_area(p.mesh, 24, 0.5);
    out.push_back(p);
  }
  for (Problem& p : out) {
    p.options.tol = 1e-10;
    p.options.max_iterations = 3000;
  }
  return out;
}

const Solver kSolvers[] = {Solver::LevenbergMarquardt, Solver::Dogleg, Solver::LBFGS, Solver::NonlinearCG};

double energy_of(const Problem& p, const LimitIntegrals& I) {
  return p.options.weights.area > 0 ? I.integrals[Integrand::Area] : I.integrals[Integrand::H2];
}

int charts(const std::string& dir) {
  std::filesystem::create_directories(dir);
  std::ofstream hist(dir + "/optimize_history.csv"), opt(dir + "/optimize_optima.csv");
  hist << "problem,solver,iteration,seconds,energy,analytic\n";
  opt << "problem,solver,status,iterations,seconds,energy,analytic,relative_error\n";
  for (const Problem& p : problems()) {
    for (Solver s : kSolvers) {
      FairingOptions o = p.options;
      o.solver = s;
      if (s == Solver::LevenbergMarquardt || s == Solver::Dogleg) o.max_iterations = 1500;
      const double t0 = now();
      const FairingResult R = fair(p.mesh, p.fixed, o);
      const double secs = now() - t0;
      // History energies are the fixed quadrature's terms (area in model units).
      for (const IterationInfo& it : R.history) {
        const double e = p.options.weights.area > 0 ? it.terms.area : it.terms.willmore;
        hist << p.name << "," << solver_name(s) << "," << it.iteration << "," << it.elapsed << "," << e << ","
             << p.analytic << "\n";
      }
      const double e = energy_of(p, R.after);
      opt << p.name << "," << solver_name(s) << "," << status_name(R.status) << "," << R.iterations << "," << secs
          << "," << e << "," << p.analytic << "," << (e - p.analytic) / p.analytic << "\n";
      std::printf("%-9s %-7s %-15s %5d it %7.2f s  E %.10f  analytic %.10f  (%+.2e)\n", p.name.c_str(), solver_name(s),
                  status_name(R.status), R.iterations, secs, e, p.analytic, (e - p.analytic) / p.analytic);
      std::fflush(stdout);
    }
  }
  // Quadrature order against accuracy and time, at a faired sphere and at Spot's cage.
  std::ofstream q(dir + "/optimize_quadrature.csv");
  q << "mesh,order,samples,build_seconds,eval_seconds,willmore,reference,relative_error\n";
  Problem sphere = problems()[0];
  sphere.options.solver = Solver::LBFGS;
  const Mesh faired = fair(sphere.mesh, sphere.fixed, sphere.options).mesh;
  std::vector<std::pair<std::string, Mesh>> meshes = {{"sphere", faired}};
  const std::string spot = std::string(SUBDIV_SHARED_DIR) + "/models/meshes/spot_control_mesh.obj";
  if (std::filesystem::exists(spot)) meshes.push_back({"spot", read_mesh(spot)});
  for (const auto& [name, m] : meshes) {
    IntegrateOptions io;
    io.tol = 1e-12;
    const double ref = integrate_limit_surface(m, io).integrals[Integrand::H2];
    std::vector<Vec3> X;
    for (auto v : m.poly.vertices()) X.push_back(m.poly.point(v));
    for (int order = 2; order <= 8; ++order) {
      QuadratureOptions qo;
      qo.order = order;
      const double t0 = now();
      const FairingQuadrature Q = build_fairing_quadrature(m, qo);
      const double build = now() - t0;
      const FairingEnergy E(Q, X, EnergyWeights{0, 1, 0, 0});
      std::vector<Vec3> g;
      std::vector<double> times;
      EnergyTerms t;
      for (int rep = 0; rep < 5; ++rep) {
        const double t1 = now();
        t = E.evaluate(X, &g);
        times.push_back(now() - t1);
      }
      q << name << "," << order << "," << Q.n_samples() << "," << build << "," << median(times) << "," << t.willmore
        << "," << ref << "," << std::abs(t.willmore - ref) / ref << "\n";
      std::printf("%-6s order %d: %7d samples, energy+gradient %.4f s, relative error %.2e\n", name.c_str(), order,
                  Q.n_samples(), median(times), std::abs(t.willmore - ref) / ref);
    }
  }
  return 0;
}

int timing() {
  std::printf("Willmore sphere, 96-face cube cage, volume kept, to a relative change of 1e-8 (median of 3):\n");
  for (Solver s : kSolvers) {
    Problem p = problems()[0];
    p.options.solver = s;
    p.options.tol = 1e-8;
    std::vector<double> t;
    FairingResult R;
    for (int rep = 0; rep < 3; ++rep) {
      const double t0 = now();
      R = fair(p.mesh, p.fixed, p.options);
      t.push_back(now() - t0);
    }
    std::printf("  %-7s %7.3f s  %4d iterations  W = %.8f (4 pi %+.2e)  %s\n", solver_name(s), median(t), R.iterations,
                R.after.integrals[Integrand::H2], R.after.integrals[Integrand::H2] / (4 * M_PI) - 1,
                status_name(R.status));
  }
  for (const bool jitter : {false, true}) {
    // 10,086 faces: the quad sphere (smooth), and the flat box grid radially jittered by 1%.
    const Mesh m = jitter ? make_box_grid(41) : make_quad_sphere(41);
    Mesh jittered = m;
    unsigned state = 1;
    for (auto v : jittered.poly.vertices()) {
      state = state * 1664525u + 1013904223u;
      if (jitter) jittered.poly.point(v) *= 1 + 0.02 * ((state >> 8) / 16777216.0 - 0.5);
    }
    FairingOptions o;
    o.weights.thinplate = 1;
    o.weights.fidelity = 1;
    o.solver = Solver::LBFGS;
    o.max_iterations = 20;
    o.tol = 1e-30;
    const double t0 = now();
    const FairingResult R = fair(jittered, std::vector<char>(m.n_vertices(), 0), o);
    const double total = now() - t0;
    std::vector<double> step;
    for (size_t i = 1; i < R.history.size(); ++i) step.push_back(R.history[i].elapsed - R.history[i - 1].elapsed);
    QuadratureOptions qo;
    const FairingQuadrature Q = build_fairing_quadrature(jittered, qo);
    std::vector<Vec3> X, g;
    for (auto v : jittered.poly.vertices()) X.push_back(jittered.poly.point(v));
    const FairingEnergy E(Q, X, o.weights);
    std::vector<double> ev;
    for (int rep = 0; rep < 7; ++rep) {
      const double t1 = now();
      E.evaluate(X, &g);
      ev.push_back(now() - t1);
    }
    std::printf(
        "10,086-face %s (thin plate + fidelity, L-BFGS): %d samples; stencils %.2f s; one iteration %.1f ms "
        "(median of %zu); one energy+gradient %.1f ms; %d iterations in %.2f s in all\n",
        jitter ? "jittered box grid" : "quad sphere", R.samples, R.stencil_seconds, 1e3 * median(step), step.size(),
        1e3 * median(ev), R.iterations, total);
  }
  const std::string spot = std::string(SUBDIV_SHARED_DIR) + "/models/meshes/spot_control_mesh.obj";
  if (std::filesystem::exists(spot)) {
    const Mesh m = read_mesh(spot);
    FairingOptions o;
    o.weights.thinplate = 1;
    o.weights.fidelity = 10.0 * m.n_vertices();  // the `smooth` preset at strength 1
    o.max_iterations = 200;
    o.tol = 1e-9;
    const double t0 = now();
    const FairingResult R = fair(m, std::vector<char>(m.n_vertices(), 0), o);
    std::printf(
        "Spot smooth preset: %s after %d iterations, %.2f s (stencils %.2f s, %d samples); thin plate %.4g -> %.4g\n",
        status_name(R.status), R.iterations, now() - t0, R.stencil_seconds, R.samples,
        R.before.integrals[Integrand::ThinPlate], R.after.integrals[Integrand::ThinPlate]);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc == 3 && std::strcmp(argv[1], "--charts") == 0) return charts(argv[2]);
  if (argc == 2 && std::strcmp(argv[1], "--timing") == 0) return timing();
  std::fprintf(stderr, "usage: optimize_bench --charts DIR | --timing\n");
  return 1;
}
