// `subdiv prt IN -o TRANSFER.bin [--basis sh:5|haar:200|lights:20] [--transport ...]
// [--prt-samples S] [--level K | --tolerance T] [--env FILE]`: the precomputed-radiance-transfer
// precompute alone (render/prt/transfer.h), written to a versioned cache that `render
// --shading prt --transfer FILE` (and the viewer) read. With --env, the lighting's projection
// is reported too (the energy the basis keeps). Needs no GL.
#include "apps/cli/commands.h"
#include "apps/cli/prt_options.h"
#include "apps/cli/up_option.h"
#include "mesh/mesh_io.h"
#include "render/core/env_map.h"
#include "render/prt/relight.h"
#include "render/prt/transfer_file.h"

#include <csignal>
#include <cstdio>
#include <memory>

namespace subdiv::cli {
namespace {

std::atomic<bool> g_prt_stop{false};
std::atomic<int> g_prt_signal{0};
extern "C" void on_prt_signal(int sig) {
  g_prt_signal.store(sig);
  g_prt_stop.store(true);
}

// SIGINT / SIGTERM stop the precompute (PrtRunOptions::stop) while it runs; outside it the
// default dispositions (and the atomic writer's cleanup, mesh/atomic_file.h) apply.
struct StopOnSignal {
  struct sigaction old_int {}, old_term {};
  StopOnSignal() {
    struct sigaction sa {};
    sa.sa_handler = on_prt_signal;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, &old_int);
    sigaction(SIGTERM, &sa, &old_term);
  }
  ~StopOnSignal() {
    sigaction(SIGINT, &old_int, nullptr);
    sigaction(SIGTERM, &old_term, nullptr);
  }
  StopOnSignal(const StopOnSignal&) = delete;
  StopOnSignal& operator=(const StopOnSignal&) = delete;
};

struct PrtCommandArgs {
  std::string input, output, env, up = "auto";
  int level = 2;
  double tolerance = 0.0;
  PrtArgs prt;
};

int run_prt(const PrtCommandArgs& a) {
  if (lower_extension(a.output) != ".bin" && lower_extension(a.output) != ".prt")
    throw CliError(a.output + ": the transfer file's extension must be .bin or .prt");
  if (a.level < 0 || a.level > 7) throw CliError("--level: expected 0..7, got " + std::to_string(a.level));
  if (a.tolerance < 0.0 || (a.tolerance > 0.0 && !(a.tolerance < 1.0)))
    throw CliError("--tolerance: expected 0 < T < 1 (relative to the bounding-box diagonal)");
  const render::PrtSettings s = prt_settings_from(a.prt);
  render::EnvMap env;
  if (!a.env.empty()) {
    if (s.basis == render::PrtBasis::Lights) throw CliError("--env: the lights basis is lit by its lights, not a map");
    try {
      env = render::load_env_map(a.env);
    } catch (const std::runtime_error& e) {
      throw CliError(e.what());
    }
  }
  Mesh mesh = read_mesh(a.input);
  orient_for_display(mesh, a.up, a.prt.quiet);  // the transfer lives in the frame `render` draws in
  const render::SurfaceMesh surface = prt_surface(mesh, a.level, a.tolerance);
  if (!a.prt.quiet) std::printf("directions: %s\n", prt_directions_text(s).c_str());
  std::fflush(stdout);
  PrtArgs args = a.prt;
  args.stop = &g_prt_stop;
  render::PrtTransfer t;
  {
    const StopOnSignal stop;
    t = obtain_transfer(surface, s, args, "prt");  // checks the memory first
  }
  if (t.stats.cancelled || g_prt_stop.load()) {
    std::fprintf(stderr, "subdiv: prt: interrupted, nothing written\n");
    return 128 + (g_prt_signal.load() ? g_prt_signal.load() : SIGINT);
  }
  ensure_parent_dir(a.output);
  render::write_transfer(t, a.output);
  std::printf("wrote %s\n", a.output.c_str());
  print_transfer_summary(t);
  if (!a.env.empty()) {
    render::PrtRelighter relight(t);
    relight.set_environment(env);
    std::vector<glm::vec3> E;
    relight.relight(E);
    double mean = 0.0;
    for (const glm::vec3& e : E) mean += (e.x + e.y + e.z) / 3.0 / E.size();
    std::printf("lighting: %s, mean irradiance %.4g", a.env.c_str(), mean);
    if (s.basis == render::PrtBasis::Haar)
      std::printf(", %d terms keep the lighting to a relative L2 error of %.3g", s.haar_terms,
                  relight.lighting_truncation_error());
    std::printf("\n");
  }
  return 0;
}

}  // namespace

SUBDIV_REGISTER_COMMAND(prt, "prt", "Precompute radiance transfer (SH, Haar wavelets, lights) for relighting",
                        [](CLI::App& sub) {
                          auto a = std::make_shared<PrtCommandArgs>();
                          sub.add_option("input", a->input, "Input mesh (.obj, .off, .ply)")->required();
                          sub.add_option("-o,--output", a->output, "Transfer file (.bin or .prt)")->required();
                          add_up_option(sub, a->up);
                          auto* level = sub.add_option("-l,--level", a->level,
                                                       "Limit tessellation at max(8, 2^K) samples a face edge, 0..7 "
                                                       "(default 2)")
                                            ->check(CLI::Range(0, 7));
                          sub.add_option("--tolerance,--tol", a->tolerance,
                                         "Adaptive limit tessellation to this deviation (relative to the bbox "
                                         "diagonal) instead of --level")
                              ->excludes(level);
                          sub.add_option("--env", a->env, "Environment map (.hdr): also report its projection");
                          sub.add_flag("-q,--quiet", a->prt.quiet, "No progress bar");
                          add_prt_options(sub, a->prt, false);
                          return [a]() { return run_prt(*a); };
                        });

}  // namespace subdiv::cli
