// `subdiv tessellate IN (--tolerance T | --grid N) -o OUT.ply|.obj|.off`: a tessellation of
// the exact limit surface (subdiv/tessellate/tessellate.h). PLY output carries per-vertex fields:
// nx ny nz (always unit) K H k1 k2, principal directions d1x..d2z, face u v (where each vertex
// was evaluated) and flags (apps/cli/point_flags.h: nan curvature at EVs, degenerate normals,
// overflow, approximate points are marked). Prints triangles produced and the measured maximum deviation.
// Exit 3 (file written) when --tolerance is not met within --max-level, naming the face of the
// largest deviation, unless --allow-unconverged.
#include "apps/cli/commands.h"
#include "apps/cli/progress_bar.h"
#include "apps/cli/guards.h"
#include "apps/cli/point_flags.h"
#include "apps/cli/tessellation_output.h"
#include "mesh/mesh_io.h"
#include "subdiv/eval/limit_eval.h"
#include "subdiv/tessellate/tessellate.h"

#include <nlohmann/json.hpp>

#include <chrono>
#include <cstdio>
#include <cmath>
#include <iostream>
#include <limits>
#include <map>
#include <memory>

namespace subdiv::cli {

namespace {

struct TessArgs {
  std::string input, output;
  double tolerance = 0;
  int grid = 0;
  bool quads = false, binary = false, json = false, allow_unconverged = false, quiet = false;
  int max_level = 14, order = 4;
};

constexpr int kExitUnconverged = 3;  // as integrate: the result did not reach what was asked

// Why an adaptive tessellation is not within --tolerance ("" when it is, or for --grid).
std::string unconverged_reason(const TessellateOptions& o, const Tessellation& t, double rel, int max_level) {
  if (o.mode != TessMode::Adaptive || t.tolerance_met) return "";
  const auto& d = t.max_deviation;
  char buf[320];
  std::snprintf(
      buf, sizeof buf,
      "tolerance %g not met: --max-level %d reached; largest deviation %.3g (%.3g of the bbox diagonal) at face %d "
      "(u, v) = (%.6g, %.6g)",
      o.tolerance, max_level, d.distance, rel, d.face, d.u, d.v);
  return buf;
}

int run_tessellate(const TessArgs& a) {
  const std::string ext = lower_extension(a.output);
  if (ext != ".ply" && ext != ".obj" && ext != ".off") throw CliError(a.output + ": output must be .ply, .obj or .off");
  check_binary_applies(a.binary, a.output);
  const Mesh mesh = read_mesh(a.input);
  TessellateOptions o = tessellate_options(a.tolerance, a.grid, a.quads, a.max_level, a.order);
  ProgressBar bar = ProgressBar::for_terminal("tessellate", "", a.quiet || a.json);
  o.progress = bar.callback();
  if (o.mode == TessMode::Uniform) check_tessellate_grid(mesh, o.grid, a.output, ext == ".ply");
  const auto t0 = std::chrono::steady_clock::now();
  const LimitEvaluator eval(mesh);
  const Tessellation t = tessellate(mesh, eval, o);
  bar.finish();
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ensure_parent_dir(a.output);
  WriteOptions w;
  w.binary = a.binary;
  FlagCounts flagged;
  if (ext == ".ply") w.vertex_scalars = tessellation_fields(t, &flagged);
  write_polygons(t.polygons, a.output, w);

  const auto& d = t.max_deviation;
  const double rel = t.diagonal > 0 ? d.distance / t.diagonal : 0;
  std::map<int, int> levels;
  for (int l : t.face_level)
    if (l >= 0) ++levels[l];
  const std::string why = unconverged_reason(o, t, rel, a.max_level);
  const int status = why.empty() || a.allow_unconverged ? 0 : kExitUnconverged;
  auto tell = [&]() {
    if (status)
      std::cerr << "subdiv: tessellate: " << a.input << ": not converged: " << why << " (" << a.output
                << " written; exit " << status << "; --allow-unconverged accepts it)\n";
    return status;
  };
  if (a.json) {
    nlohmann::json j;
    j["input"] = a.input;
    j["output"] = a.output;
    j["mode"] = o.mode == TessMode::Uniform ? "uniform" : "adaptive";
    j["triangles"] = t.n_triangles();
    j["polygons"] = t.n_polygons();
    j["vertices"] = t.n_vertices();
    j["approximate_vertices"] = t.approximate_vertices;
    j["bbox_diagonal"] = t.diagonal;
    j["tolerance"] = o.mode == TessMode::Adaptive ? nlohmann::json(o.tolerance) : nlohmann::json(nullptr);
    j["tolerance_met"] = t.tolerance_met;
    j["max_deviation"] = {{"absolute", d.distance}, {"relative", rel}, {"face", d.face}, {"u", d.u}, {"v", d.v}};
    j["passes"] = t.passes;
    j["layout"] = t.layout == TessLayout::Grid ? "grid" : t.layout == TessLayout::Quadtree ? "quadtree" : "strips";
    j["root_grid"] = t.layout == TessLayout::Quadtree ? nlohmann::json(t.root_grid) : nlohmann::json(nullptr);
    j["seconds"] = secs;
    nlohmann::json lv = nlohmann::json::object();
    for (auto [l, n] : levels) lv[std::to_string(l)] = n;
    j["face_levels"] = lv;
    if (!why.empty()) j["unconverged_reason"] = why;
    std::cout << j.dump(2) << "\n";
    return tell();
  }
  std::cout << "triangles: " << t.n_triangles() << " (" << t.n_polygons() << " polygons, " << t.n_vertices()
            << " vertices)\n";
  std::cout << "max deviation: " << d.distance << " (" << rel << " of the bbox diagonal " << t.diagonal << ") at face "
            << d.face << " (u, v) = (" << d.u << ", " << d.v << "), measured at order-" << o.measure_samples
            << " barycentric samples of every triangle\n";
  if (o.mode == TessMode::Adaptive)
    std::cout << "tolerance: " << o.tolerance << " (" << t.tolerance << ") "
              << (t.tolerance_met ? "met" : "NOT met (--max-level reached)") << " after " << t.passes << " pass(es)\n";
  std::cout << "face levels:";
  for (auto [l, n] : levels) std::cout << " " << l << ":" << n;
  if (o.mode == TessMode::Uniform)
    std::cout << " (grid N)\n";
  else if (t.layout == TessLayout::Strips)
    std::cout << " (chord strips: the larger segment count of each face's two chords; grid or staggered rows)\n";
  else
    std::cout << " (finest cells: R 2^L segments per base edge, root grid R = " << t.root_grid << ")\n";
  std::cout << "approximate vertices: " << t.approximate_vertices << "\n";
  if (!flagged.summary().empty()) std::cout << "flagged vertices: " << flagged.summary() << " (PLY flags field)\n";
  std::cout << "time: " << secs << " s\n";
  std::cout << "wrote " << a.output << "\n";
  std::cout.flush();
  return tell();
}

std::function<int()> setup_tessellate(CLI::App& sub) {
  auto a = std::make_shared<TessArgs>();
  sub.add_option("input", a->input, "Input mesh (.obj, .off, .ply)")->required();
  auto* tol = sub.add_option("--tolerance,--tol", a->tolerance,
                             "Max deviation from the limit surface, relative to the bbox diagonal, in (0, 1)")
                  ->check(CLI::Range(1e-12, 0.999));
  auto* grid =
      sub.add_option("--grid", a->grid,
                     "Uniform N x N grid per face (per n-gon sub-face), 1..100000 (refused when it cannot fit)")
          ->check(CLI::Range(1, 100000));
  tol->excludes(grid);
  sub.add_option("-o,--output", a->output, "Output mesh (.ply with fields, .obj, .off)")->required();
  sub.add_flag("--quads", a->quads, "Keep regular cells as quads (transition cells are triangles)");
  sub.add_flag("--binary", a->binary, "Binary PLY");
  sub.add_flag("--json", a->json, "Print a JSON summary");
  sub.add_flag("-q,--quiet", a->quiet, "No progress bar");
  sub.add_flag(
      "--allow-unconverged", a->allow_unconverged,
      "exit 0 also when --tolerance is not met within --max-level (else exit 3; the file is written either way)");
  sub.add_option("--max-level", a->max_level,
                 "Adaptive: cells at most 2^L times finer than the root grid (1..14, default 14)")
      ->check(CLI::Range(1, 14));
  sub.add_option("--measure-order", a->order, "Barycentric sample order of the deviation check (2..16, default 4)")
      ->check(CLI::Range(2, 16));
  return [a, tol, grid]() {
    if (tol->count() + grid->count() != 1) throw CliError("give one of --tolerance T or --grid N");
    return run_tessellate(*a);
  };
}

SUBDIV_REGISTER_COMMAND(tessellate, "tessellate", "Tessellate the exact limit surface (uniform or to a tolerance)",
                        setup_tessellate);

}  // namespace
}  // namespace subdiv::cli
