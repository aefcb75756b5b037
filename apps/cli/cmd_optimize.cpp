// `subdiv optimize IN [--energy area=1,willmore=0.1,thinplate=0,fidelity=0.01] [--fix ...]
// [--keep volume|area] [--displacement D] [--solver lm|dogleg|lbfgs|ncg] [--max-iter N]
// [--tolerance T] [--gtol G] -o OUT [--report R.json] [--json] [--gradient G.ply] [--frames DIR]`
// and the preset `subdiv smooth IN -o OUT [--strength S]`: fairing on the exact limit surface
// (optimize/fairing.h). Without --energy, `optimize` is the `smooth` preset. A bare shape energy
// (Willmore, thin plate, area) with nothing kept, fixed or held by fidelity has round minimisers
// or a collapse whatever the input: refused unless --force (then one warning).
//
// Exit status: 0 converged; 3 not converged within --max-iter (or the kept quantity off),
// unless --allow-unconverged; 4 stopped on a folded patch or a non-finite energy; 130 / 143
// interrupted by SIGINT / SIGTERM. In every one of these cases OUT holds the best iterate
// (written atomically); 1 is bad input or options (no file written).
#include "apps/cli/commands.h"
#include "apps/cli/integral_verdict.h"
#include "apps/cli/progress_bar.h"
#include "apps/cli/stop_watchdog.h"
#include "mesh/atomic_file.h"
#include "mesh/mesh_io.h"
#include "optimize/fairing.h"

#include <nlohmann/json.hpp>

#include <atomic>
#include <chrono>
#include <cmath>
#include <map>
#include <mutex>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>
#include <unistd.h>

namespace subdiv::cli {
namespace {

using namespace subdiv::optimize;

struct OptimizeArgs {
  std::string input, output, energy, fix, fix_file, free, keep = "none", solver = "lbfgs";
  std::string report, gradient, frames;
  int max_iter = 500, frames_every = 1, order = 4;
  double tol = 1e-9, gtol = 1e-10, strength = 1, displacement = 0;
  bool quiet = false, allow_unconverged = false, force = false, json = false, smooth_command = false;
  const CLI::Option* strength_option = nullptr;  // given on the command line?
  const CLI::Option* tol_option = nullptr;
};

// The smooth preset: thin plate held by fidelity at displacement 1% of the diagonal times S, to a
// relative energy change of 1e-7 (Spot at --strength 10: converged in 329 iterations; 1e-9 ran
// past the 500 limit for no visible change).
constexpr double kSmoothDisplacementPerStrength = 0.01, kSmoothTolerance = 1e-7;

std::atomic<bool> g_stop{false};
std::atomic<int> g_signal{0};
extern "C" void on_stop_signal(int sig) {
  g_signal.store(sig);
  g_stop.store(true);
}

// Indices from a file: numbers and ranges separated by commas, spaces or newlines; '#' comments.
std::string read_index_file(const std::string& path, const Mesh& mesh) {
  std::ifstream in(path);
  if (!in) throw CliError("--fix-file " + path + ": cannot read");
  std::string line, all;
  for (int n = 1; std::getline(in, line); ++n) {
    line = line.substr(0, line.find('#'));
    std::string tokens;
    for (char c : line) tokens += (c == ' ' || c == '\t' || c == '\r') ? ',' : c;
    std::stringstream ss(tokens);
    std::string tok;
    while (std::getline(ss, tok, ',')) {
      if (tok.empty()) continue;
      try {
        parse_vertex_selection(mesh, tok);
      } catch (const std::invalid_argument& e) {
        throw CliError("--fix-file " + path + ":" + std::to_string(n) + ": " + e.what());
      }
      all += (all.empty() ? "" : ",") + tok;
    }
  }
  if (all.empty()) throw CliError("--fix-file " + path + ": no vertex index in the file");
  return all;
}

std::vector<char> fixed_vertices(const OptimizeArgs& a, const Mesh& mesh) {
  auto parse = [&](const std::string& opt, const std::string& spec) {
    try {
      return parse_vertex_selection(mesh, spec);
    } catch (const std::invalid_argument& e) {
      throw CliError(opt + " " + spec + ": " + e.what());
    }
  };
  std::vector<char> fixed(mesh.n_vertices(), 0);
  if (!a.free.empty()) {
    const std::vector<char> free = parse("--free", a.free);
    for (size_t v = 0; v < fixed.size(); ++v) fixed[v] = !free[v];
  }
  if (!a.fix.empty()) {
    const std::vector<char> f = parse("--fix", a.fix);
    for (size_t v = 0; v < fixed.size(); ++v) fixed[v] = fixed[v] || f[v];
  }
  if (!a.fix_file.empty()) {
    const std::vector<char> f = parse_vertex_selection(mesh, read_index_file(a.fix_file, mesh));
    for (size_t v = 0; v < fixed.size(); ++v) fixed[v] = fixed[v] || f[v];
  }
  return fixed;
}

nlohmann::json integrals_json(const LimitIntegrals& I) {
  const SurfaceIntegrals& s = I.integrals;
  nlohmann::json j;
  j["area"] = s[Integrand::Area];
  if (I.closed) j["volume"] = s[Integrand::Volume];
  j["willmore"] = s[Integrand::H2];
  j["thinplate"] = s[Integrand::ThinPlate];
  j["K"] = s[Integrand::K];
  j["converged"] = s.converged;
  j["error_estimate"] = {{"area", s.error[0]}, {"willmore", s.error[4]}, {"thinplate", s.error[5]}};
  return j;
}

nlohmann::json terms_json(const EnergyTerms& t) {
  return {{"total", t.total},       {"area", t.area},           {"volume", t.volume},
          {"willmore", t.willmore}, {"thinplate", t.thinplate}, {"fidelity", t.fidelity}};
}

nlohmann::json report_json(const OptimizeArgs& a, const FairingOptions& o, const FairingResult& R, double seconds) {
  nlohmann::json j;
  j["input"] = a.input;
  j["output"] = a.output;
  j["energy"] = {{"area", o.weights.area},
                 {"willmore", o.weights.willmore},
                 {"thinplate", o.weights.thinplate},
                 {"fidelity", R.fidelity_weight}};
  if (o.fidelity_displacement > 0) j["displacement"] = o.fidelity_displacement;
  j["solver"] = solver_name(o.solver);
  j["keep"] = keep_name(o.keep);
  j["constraint_method"] = R.constraint_method;
  j["status"] = status_name(R.status);
  j["message"] = R.message;
  j["iterations"] = R.iterations;
  j["max_iterations"] = o.max_iterations;
  if (std::isfinite(R.estimated_remaining)) j["estimated_remaining"] = R.estimated_remaining;
  j["tolerance"] = o.tol;
  j["gtol"] = o.gtol;
  j["outer_rounds"] = R.outer_rounds;
  j["energies_before"] = integrals_json(R.before);
  if (R.after_measured) j["energies_after"] = integrals_json(R.after);
  j["objective_before"] = R.quadrature_before.total;
  j["objective_after"] = R.quadrature_after.total;
  if (o.keep != Keep::None && R.after_measured)
    j["kept"] = {{"before", R.kept_before},
                 {"after", R.kept_after},
                 {"relative_change", (R.kept_after - R.kept_before) / R.kept_before}};
  j["quadrature"] = {{"samples", R.samples},
                     {"order", o.quadrature.order},
                     {"rings", R.rings},
                     {"stencil_colours", R.stencil_colours},
                     {"stencil_probes", R.stencil_probes},
                     {"terms_before", terms_json(R.quadrature_before)},
                     {"terms_after", terms_json(R.quadrature_after)}};
  j["times"] = {{"stencils", R.stencil_seconds},
                {"solve", R.solve_seconds},
                {"integrate", R.integrate_seconds},
                {"total", seconds}};
  j["solver_summary"] = R.solver_report;
  nlohmann::json h = nlohmann::json::array();
  for (const IterationInfo& it : R.history)
    h.push_back({{"iteration", it.iteration},
                 {"outer", it.outer},
                 {"total", it.terms.total},
                 {"area", it.terms.area},
                 {"willmore", it.terms.willmore},
                 {"thinplate", it.terms.thinplate},
                 {"fidelity", it.terms.fidelity},
                 {"gradient_norm", it.gradient_norm},
                 {"step_norm", it.step_norm},
                 {"relative_change", it.relative_change},
                 {"elapsed", it.elapsed}});
  j["history"] = h;
  return j;
}

void write_report(const std::string& path, const nlohmann::json& j) {
  AtomicFile f(path);
  f.stream() << j.dump(2) << "\n";
  f.commit();
}

void write_gradient(const std::string& path, const Mesh& mesh, const std::vector<Vec3>& g) {
  WriteOptions wo;
  const char* names[] = {"gx", "gy", "gz"};
  for (int i = 0; i < 3; ++i) {
    PlyScalar s{names[i], {}, false};
    for (const Vec3& x : g) s.values.push_back(x[i]);
    wo.vertex_scalars.push_back(s);
  }
  PlyScalar mag{"magnitude", {}, false};
  for (const Vec3& x : g) mag.values.push_back(x.norm());
  wo.vertex_scalars.push_back(mag);
  write_mesh(mesh, path, wo);
}

FairingOptions fairing_options(const OptimizeArgs& a) {
  FairingOptions o;
  try {
    o.weights = parse_energy_spec(a.energy);
  } catch (const std::invalid_argument& e) {
    throw CliError("--energy " + a.energy + ": " + e.what());
  }
  const std::map<std::string, Solver> solvers = {{"lm", Solver::LevenbergMarquardt},
                                                 {"dogleg", Solver::Dogleg},
                                                 {"lbfgs", Solver::LBFGS},
                                                 {"ncg", Solver::NonlinearCG}};
  o.solver = solvers.at(a.solver);
  o.keep = a.keep == "volume" ? Keep::Volume : a.keep == "area" ? Keep::Area : Keep::None;
  o.max_iterations = a.max_iter;
  o.tol = a.tol;
  o.gtol = a.gtol;
  o.fidelity_displacement = a.displacement;
  o.quadrature.order = a.order;
  o.stop = &g_stop;
  return o;
}

// The preset (`smooth`, `optimize` without --energy) and the refusals of specifications that
// contradict themselves; each names the options.
void resolve_energy(OptimizeArgs& a, const Mesh& mesh) {
  const bool strength_given = a.strength_option && a.strength_option->count() > 0;
  if (a.energy.empty()) {  // thin plate held by fidelity, the boundary fixed where there is one
    if (a.displacement > 0)
      throw CliError("--displacement: the smooth preset sets it from --strength; give --energy to set it yourself");
    a.energy = "thinplate=1";
    a.displacement = kSmoothDisplacementPerStrength * a.strength;
    if (!(a.tol_option && a.tol_option->count() > 0)) a.tol = kSmoothTolerance;
    if (!is_closed(mesh)) a.fix = a.fix.empty() ? "boundary" : a.fix + ",boundary";
    return;
  }
  if (strength_given)
    throw CliError("--strength sets the smooth preset (no --energy); with --energy " + a.energy +
                   " hold the shape with --displacement D instead");
}

void refuse_contradictions(const OptimizeArgs& a, const FairingOptions& o, const Mesh& mesh,
                           const std::vector<char>& fixed) {
  const EnergyWeights& w = o.weights;
  if (o.keep == Keep::Area && w.area > 0)
    throw CliError("--energy " + a.energy + " --keep area: the area cannot be minimised and held at once (drop one)");
  if (o.fidelity_displacement > 0 && w.fidelity > 0)
    throw CliError("--energy " + a.energy +
                   " --displacement: two fidelity weights (give fidelity=W or --displacement D)");
  const bool any_fixed = std::any_of(fixed.begin(), fixed.end(), [](char c) { return c != 0; });
  const bool held = any_fixed || o.keep != Keep::None || w.fidelity > 0 || o.fidelity_displacement > 0;
  if (held || !(w.willmore > 0 || w.thinplate > 0 || w.area > 0)) return;
  const std::string what =
      "--energy " + a.energy + " with nothing kept (--keep), fixed (--fix) or held by fidelity on " +
      (is_closed(mesh) ? "a closed" : "a free (nothing fixed) open") + " surface: " +
      (w.area > 0 ? "area collapses it" : "its minimisers are round (a sphere, a Clifford torus) whatever the input");
  if (!a.force) throw CliError(what + "; add --keep, --fix or --displacement, or --force to go on");
  std::cerr << "subdiv: warning: " << what << " (--force)\n";
}

// The output paths' directories must exist (nothing is created but the --frames folder itself).
void check_output_paths(const OptimizeArgs& a) {
  if (lower_extension(a.output) != ".obj" && lower_extension(a.output) != ".off" && lower_extension(a.output) != ".ply")
    throw CliError("-o " + a.output + ": unsupported output format (use .obj to keep the tags, .off or .ply)");
  if (!a.gradient.empty() && lower_extension(a.gradient) != ".ply")
    throw CliError("--gradient " + a.gradient + ": must be a .ply file (vectors gx gy gz and magnitude per vertex)");
  ensure_parent_dir(a.output);
  if (!a.report.empty()) ensure_parent_dir(a.report);
  if (!a.gradient.empty()) ensure_parent_dir(a.gradient);
  if (!a.frames.empty()) {  // "dir/" names dir
    std::filesystem::path f(a.frames);
    if (!f.has_filename()) f = f.parent_path();
    ensure_parent_dir(f.string());
  }
}

void print_summary(const OptimizeArgs& a, const FairingOptions& o, const FairingResult& R, double seconds, int frames) {
  auto energy_line = [&](const char* label, const LimitIntegrals& I) {
    const std::string above = integrals_above_tolerance(I, o.integrate_tol);
    std::printf("%s: area %.12g  willmore %.12g  thinplate %.12g%s\n", label, I.integrals[Integrand::Area],
                I.integrals[Integrand::H2], I.integrals[Integrand::ThinPlate],
                above.empty() ? "" : ("  (integrals not converged: " + above + ")").c_str());
  };
  energy_line("before", R.before);
  if (R.after_measured)
    energy_line("after", R.after);
  else
    std::printf("after: not measured (interrupted); objective on the solver's quadrature %.12g\n",
                R.quadrature_after.total);
  if (o.fidelity_displacement > 0)
    std::printf("fidelity: weight %.6g (balances the other terms at an RMS displacement of %.3g x the diagonal)\n",
                R.fidelity_weight, o.fidelity_displacement);
  if (o.keep != Keep::None && R.after_measured)
    std::printf("kept %s: %.15g -> %.15g (relative %.2e, %s)\n", keep_name(o.keep), R.kept_before, R.kept_after,
                (R.kept_after - R.kept_before) / R.kept_before, R.constraint_method.c_str());
  std::printf("%s after %d iterations (%s, %d samples): %s; %.2f s\n", status_name(R.status), R.iterations,
              solver_name(o.solver), R.samples, R.message.c_str(), seconds);
  std::printf("wrote %s%s%s%s\n", a.output.c_str(), a.report.empty() ? "" : (", " + a.report).c_str(),
              a.gradient.empty() ? "" : (", " + a.gradient).c_str(),
              a.frames.empty() ? "" : (", " + std::to_string(frames) + " frames in " + a.frames).c_str());
}

// Our handler after the atomic writers' (installed once): a signal stops the solve at the
// next iteration and the best iterate is written.
void install_stop_handlers() {
  install_interrupt_cleanup();
  struct sigaction sa {};
  sa.sa_handler = on_stop_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

// The watchdog's end of a run that did not stop on its own after a signal: the last accepted
// iterate written (nothing before the first), then the process ends.
[[noreturn]] void give_up(const OptimizeArgs& a, const Mesh& mesh, const std::vector<Vec3>& best) {
  const char* command = a.smooth_command ? "smooth" : "optimize";
  if (best.empty()) {
    std::fprintf(stderr,
                 "subdiv: %s: interrupted before the first iterate (stencils, quadrature or integrals): "
                 "nothing written\n",
                 command);
  } else {
    Mesh m = mesh;
    for (auto v : m.poly.vertices()) m.poly.set_point(v, best[v.idx()]);
    write_mesh(m, a.output);
    std::fprintf(stderr,
                 "subdiv: %s: interrupted (outside the solver's iterations): wrote the last accepted iterate to %s\n",
                 command, a.output.c_str());
  }
  std::fflush(stderr);
  std::_Exit(g_signal.load() == SIGTERM ? 143 : 130);
}

int exit_status(const OptimizeArgs& a, const FairingResult& R) {
  switch (R.status) {
    case FairingStatus::Converged:
      return 0;
    case FairingStatus::Interrupted:
      return g_signal.load() == SIGTERM ? 143 : 130;
    case FairingStatus::MaxIterations:
      return a.allow_unconverged ? 0 : 3;
    default:
      return 4;
  }
}

int run_optimize(OptimizeArgs a) {
  check_output_paths(a);
  const Mesh mesh = read_mesh(a.input);
  resolve_energy(a, mesh);
  FairingOptions o = fairing_options(a);
  const std::vector<char> fixed = fixed_vertices(a, mesh);
  refuse_contradictions(a, o, mesh, fixed);
  if (!a.frames.empty()) {
    std::error_code ec;
    std::filesystem::create_directory(a.frames, ec);
    if (ec) throw CliError("--frames " + a.frames + ": cannot create: " + ec.message());
  }
  int frame = 0;
  // The shared bar (a terminal only, not with -q): iterations of --max-iter (its ETA is an upper
  // bound: the solver usually stops earlier), with the energy and gradient norm.
  ProgressBar bar = ProgressBar::for_terminal("optimize", "iterations", a.quiet || a.json);
  o.on_iteration = [&](const IterationInfo& it) {
    char text[128];
    std::snprintf(text, sizeof text, "E %.8g, |g| %.2e", it.terms.total, it.gradient_norm);
    bar.update(size_t(std::max(it.iteration, 0)), size_t(std::max(a.max_iter, 1)), text);
  };
  // SUBDIV_PHASE_FILE=PATH: the phase that runs is written there (tests send signals in each).
  if (const char* phase_file = std::getenv("SUBDIV_PHASE_FILE"))
    o.on_phase = [path = std::string(phase_file)](const char* name) { std::ofstream(path) << name << "\n"; };
  // The last accepted iterate, for a signal in a phase that does not poll the stop flag.
  std::mutex best_mutex;
  std::vector<Vec3> best;
  o.on_iterate = [&](int iteration, const std::vector<Vec3>& X) {
    {
      std::lock_guard<std::mutex> lock(best_mutex);
      best = X;
    }
    if (a.frames.empty() || iteration % a.frames_every) return;
    Mesh m = mesh;
    for (auto v : m.poly.vertices()) m.poly.set_point(v, X[v.idx()]);
    char name[32];
    std::snprintf(name, sizeof name, "frame_%05d.obj", frame++);
    write_mesh(m, (std::filesystem::path(a.frames) / name).string());
  };
  install_stop_handlers();
  const auto start = std::chrono::steady_clock::now();
  FairingResult R;
  {
    // The solve stops within one energy evaluation; the stencil build and the integrals before
    // and after it do not poll the flag: 0.3 s after the signal the last accepted iterate (none
    // before the solve's first) is written from here and the process ends.
    StopWatchdog watchdog(g_stop, std::chrono::milliseconds(300), [&] {
      std::lock_guard<std::mutex> lock(best_mutex);
      bar.finish();
      give_up(a, mesh, best);
    });
    try {
      R = fair(mesh, fixed, o);
    } catch (const std::invalid_argument& e) {
      throw CliError(std::string(e.what()));
    }
  }
  bar.finish();
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  write_mesh(R.mesh, a.output);
  if (!a.report.empty() || a.json) {
    const nlohmann::json j = report_json(a, o, R, seconds);
    if (!a.report.empty()) write_report(a.report, j);
    if (a.json) std::cout << j.dump(2) << "\n";
  }
  if (!a.gradient.empty()) write_gradient(a.gradient, R.mesh, R.gradient);
  if (!a.json) print_summary(a, o, R, seconds, frame);
  return exit_status(a, R);
}

void add_common(CLI::App& sub, OptimizeArgs& a) {
  sub.add_option("input", a.input, "control mesh (.obj with tags, .off, .ply)")->required();
  sub.add_option("-o,--output", a.output, "faired control mesh (.obj keeps the tags); its folder must exist")
      ->required();
  sub.add_option("--fix", a.fix, "fixed vertices: 'boundary', indices and ranges '0,5,7-12', 'all'");
  sub.add_option("--fix-file", a.fix_file, "file of fixed vertex indices (commas, spaces or lines; '#' comments)");
  sub.add_option("--free", a.free, "free vertices (the same syntax); every other vertex is fixed");
  sub.add_option("--solver", a.solver, "lbfgs (default), ncg, lm (Levenberg-Marquardt), dogleg")
      ->check(CLI::IsMember({"lm", "dogleg", "lbfgs", "ncg"}));
  sub.add_option("--max-iter", a.max_iter,
                 "iteration limit over every round (constraint, quadrature rebuild), 0..1000000 (default 500)")
      ->check(CLI::Range(0, 1000000));
  a.tol_option = sub.add_option("--tolerance,--tol", a.tol,
                                "relative energy change below which the solver stops once the gradient stalls, (0, 1) "
                                "(default 1e-9; the smooth preset 1e-7)")
                     ->check(CLI::Range(1e-300, 1.0));
  sub.add_option("--gtol", a.gtol,
                 "gradient criterion: stop when max |dE/dX| times the bounding-box diagonal is at most G, "
                 "[0, 1] (default 1e-10)")
      ->check(CLI::Range(0.0, 1.0));
  sub.add_option("--order", a.order, "Gauss-Legendre order of the fixed quadrature, 2..16 (default 4)")
      ->check(CLI::Range(2, 16));
  sub.add_option("--report", a.report, "JSON report: energies before/after (integrate), iterations, times");
  sub.add_flag("--json", a.json, "print the report (as --report writes it) on stdout instead of the summary");
  sub.add_option("--gradient", a.gradient, "PLY of the control mesh with the energy gradient (gx gy gz magnitude)");
  sub.add_option("--frames", a.frames, "folder for the iterates (frame_00000.obj ...), created in an existing one");
  sub.add_option("--frames-every", a.frames_every, "keep every k-th iterate, 1..1000000 (default 1)")
      ->check(CLI::Range(1, 1000000));
  sub.add_flag("--allow-unconverged", a.allow_unconverged, "exit 0 also when --max-iter is reached");
  sub.add_flag("-q,--quiet", a.quiet, "no progress bar");
  a.strength_option =
      sub.add_option("--strength", a.strength,
                     "smooth preset: how far the surface may move, (0, 100] (default 1: fidelity balances the thin "
                     "plate at an RMS displacement of S % of the diagonal; 0.1 barely, 10 very smooth)")
          ->check(CLI::Range(1e-6, 100.0));
}

}  // namespace

SUBDIV_REGISTER_COMMAND(
    optimize, "optimize",
    "Fair the limit surface: minimise area/Willmore/thin-plate/fidelity energies over control points",
    [](CLI::App& sub) {
      auto a = std::make_shared<OptimizeArgs>();
      add_common(sub, *a);
      sub.add_option("--energy", a->energy,
                     "weights, e.g. area=1,willmore=0.1,thinplate=0,fidelity=0.01 (default: the smooth preset)");
      sub.add_option("--keep", a->keep, "hold the enclosed volume or the area (closed meshes for volume)")
          ->check(CLI::IsMember({"none", "volume", "area"}));
      sub.add_option("--displacement", a->displacement,
                     "fidelity weight set so that an RMS displacement of D times the bounding-box diagonal costs as "
                     "much as the other terms at the input, (0, 10] (docs/OPTIMIZE.md)")
          ->check(CLI::Range(1e-9, 10.0));
      sub.add_flag("--force", a->force, "go on with a bare shape energy on a closed or free surface (one warning)");
      return [a]() { return run_optimize(*a); };
    });

SUBDIV_REGISTER_COMMAND(smooth, "smooth",
                        "Smoothing preset: thin plate held by fidelity on the limit surface, boundary fixed",
                        [](CLI::App& sub) {
                          auto a = std::make_shared<OptimizeArgs>();
                          a->smooth_command = true;
                          add_common(sub, *a);
                          return [a]() { return run_optimize(*a); };
                        });

}  // namespace subdiv::cli
