// `subdiv curvature IN --field mean|gauss|k1|k2|maxabs|willmore|conformal [--tolerance T | --grid N]
//  [--range MIN,MAX | --percentile P] [--map coolwarm|viridis|magma] [--log] -o OUT.ply`:
// a limit tessellation coloured by a curvature field (PLY vertex colours, any mesh viewer),
// its legend OUT-legend.png, and a summary of the field (where its extremes are).
#include "apps/cli/commands.h"
#include "apps/cli/progress_bar.h"
#include "apps/cli/tessellation_output.h"
#include "apps/cli/guards.h"
#include "apps/cli/point_flags.h"
#include "mesh/mesh_io.h"
#include "render/core/color_bar.h"
#include "render/core/surface_mesh.h"
#include "subdiv/tessellate/curvature_field.h"
#include "subdiv/eval/limit_eval.h"
#include "subdiv/tessellate/tessellate.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <iostream>
#include <memory>

namespace subdiv::cli {

namespace {

struct CurvArgs {
  std::string input, output, field, shading, range, map;
  double tolerance = 1e-3, percentile = 1;
  int grid = 0;
  bool log = false, json = false, binary = false, quiet = false;
};

std::string legend_path(const std::string& out) {
  std::filesystem::path p(out);
  return (p.parent_path() / (p.stem().string() + "-legend.png")).string();
}

nlohmann::json where(const Tessellation& t, int i) {
  if (i < 0) return nullptr;
  const auto& p = t.polygons.points[i];
  return {{"vertex", i}, {"face", t.face[i]}, {"u", t.u[i]}, {"v", t.v[i]}, {"xyz", {p[0], p[1], p[2]}}};
}

int run_curvature(CurvArgs a) {
  if (lower_extension(a.output) != ".ply") throw CliError(a.output + ": output must be .ply (vertex colours)");
  if (!a.shading.empty()) {
    if (a.shading.rfind("curvature:", 0) != 0)
      throw CliError("--shading " + a.shading +
                     ": curvature colours only curvature:FIELD (FIELD: " + curvature_field_names() + ")");
    a.field = a.shading.substr(10);
  }
  if (a.field.empty())
    throw CliError("--field FIELD (or --shading curvature:FIELD) is required; FIELD: " + curvature_field_names());
  CurvatureField kind;
  try {
    kind = parse_curvature_field(a.field);
  } catch (const std::invalid_argument& e) {
    throw CliError(std::string("--field: ") + e.what());
  }
  const bool is_signed = curvature_field_signed(kind);
  render::ColorMap map = is_signed ? render::ColorMap::CoolWarm : render::ColorMap::Viridis;
  if (!a.map.empty()) {
    try {
      map = render::parse_color_map(a.map);
    } catch (const std::invalid_argument& e) {
      throw CliError(std::string("--map: ") + e.what());
    }
  }
  double lo = 0, hi = 0;
  const bool explicit_range = !a.range.empty();
  if (explicit_range) {
    try {
      std::tie(lo, hi) = render::parse_color_range(a.range);
    } catch (const std::invalid_argument& e) {
      throw CliError(std::string("--range: ") + e.what());
    }
    if (a.log && !is_signed && !(lo > 0)) throw CliError("--range: --log on a magnitude needs MIN > 0");
  }
  if (!(a.percentile >= 0 && a.percentile < 50)) throw CliError("--percentile must be in [0, 50)");

  const Mesh mesh = read_mesh(a.input);
  TessellateOptions o = tessellate_options(a.tolerance, a.grid, false, 14, 4);
  ProgressBar bar = ProgressBar::for_terminal("curvature", "", a.quiet || a.json);
  o.progress = bar.callback();
  if (o.mode == TessMode::Uniform) check_tessellate_grid(mesh, o.grid, a.output, true);
  const LimitEvaluator eval(mesh);
  const Tessellation t = tessellate(mesh, eval, o);
  bar.finish();
  const std::vector<double> values = curvature_values(t, kind);
  const FieldStats st = field_stats(values);
  render::ColorScale scale;
  try {
    render::ScaleOptions so;
    so.symmetric = is_signed;
    so.log = a.log;
    so.percentile = a.percentile;
    if (explicit_range) so.range = std::make_pair(lo, hi);
    scale = render::make_color_scale(values, so, render::vertex_areas(t.polygons));  // by area, as render
  } catch (const std::invalid_argument& e) {
    throw CliError(e.what());
  }
  const render::ColorBar legend = render::color_bar_legend(map, scale, curvature_field_title(kind));

  WriteOptions w;
  w.binary = a.binary;
  w.vertex_scalars = tessellation_fields(t);
  w.vertex_scalars.push_back({"value", values, false});
  w.vertex_colors.resize(values.size());
  for (size_t i = 0; i < values.size(); ++i)
    w.vertex_colors[i] = render::color_map_color8(map, render::scale_to_unit(scale, values[i]));
  ensure_parent_dir(a.output);
  const std::string lpath = legend_path(a.output);
  render::write_color_bar_png(legend, lpath);
  write_polygons(t.polygons, a.output, w);

  nlohmann::json j;
  j["input"] = a.input;
  j["output"] = a.output;
  j["legend"] = {
      {"path", lpath},
      {"bar", {{"x0", legend.bar_x0}, {"x1", legend.bar_x1}, {"top", legend.bar_top}, {"bottom", legend.bar_bottom}}},
      {"ticks", nlohmann::json::array()}};
  for (auto& [v, s] : legend.ticks) j["legend"]["ticks"].push_back({{"value", v}, {"label", s}});
  j["field"] = curvature_field_name(kind);
  j["map"] = render::color_map_name(map);
  j["range"] = {{"lo", scale.lo}, {"hi", scale.hi}, {"log", scale.log}, {"symmetric_log_linear", scale.lin}};
  j["triangles"] = t.n_triangles();
  j["vertices"] = t.n_vertices();
  j["max_deviation"] = t.max_deviation.distance;
  j["approximate_vertices"] = t.approximate_vertices;
  j["count"] = st.count;
  j["undefined"] = st.undefined;
  j["overflowed"] = st.overflowed;
  j["min"] = st.min;
  j["max"] = st.max;
  j["mean"] = st.mean;
  j["argmin"] = where(t, st.argmin);
  j["argmax"] = where(t, st.argmax);
  nlohmann::json pj = nlohmann::json::object();
  for (auto& [p, v] : st.percentiles) pj[render::color_bar_label(p)] = v;
  j["percentiles"] = pj;
  if (a.json) {
    std::cout << j.dump(2) << "\n";
    return 0;
  }
  std::ostream& out = std::cout;
  out << curvature_field_label(kind) << " on " << t.n_triangles() << " triangles (" << t.n_vertices()
      << " vertices, max deviation " << t.max_deviation.distance << ")\n";
  out << "values: " << st.count << " (undefined at EVs: " << st.undefined << ", overflowed: " << st.overflowed << ")\n";
  out << "min " << st.min << " at " << j["argmin"].dump() << "\nmax " << st.max << " at " << j["argmax"].dump() << "\n";
  out << "mean " << st.mean << "\npercentiles:";
  for (auto& [p, v] : st.percentiles) out << " p" << p << "=" << v;
  out << "\ncolour range [" << scale.lo << ", " << scale.hi << "]" << (scale.log ? " log" : "") << ", map "
      << render::color_map_name(map) << "\nwrote " << a.output << " and its legend " << lpath << "\n";
  return 0;
}

SUBDIV_REGISTER_COMMAND(
    curvature, "curvature", "Colour the limit surface by a curvature field (PLY + legend PNG)", [](CLI::App& sub) {
      auto a = std::make_shared<CurvArgs>();
      sub.add_option("input", a->input, "Input mesh (.obj, .off, .ply)")->required();
      auto* field = sub.add_option("--field", a->field,
                                   curvature_field_names() + " (docs/ARCHITECTURE.md, curvature vocabulary)");
      // render's and sheet's spelling of the same choice, so that one command line carries over
      sub.add_option("--shading", a->shading, "curvature:FIELD, the same as --field FIELD (render's spelling)")
          ->excludes(field);
      auto* tol = sub.add_option("--tolerance,--tol", a->tolerance,
                                 "Tessellation tolerance, relative, in (0, 1) (default 1e-3)")
                      ->check(CLI::Range(1e-12, 0.999));
      auto* grid = sub.add_option("--grid", a->grid, "Uniform N x N grid per face instead, 1..100000")
                       ->check(CLI::Range(1, 100000));
      tol->excludes(grid);
      auto* range = sub.add_option("--range", a->range, "Colour range MIN,MAX (MIN:MAX accepted too)");
      auto* pct =
          sub.add_option("--percentile", a->percentile,
                         "Colour range from the [P, 100-P] percentiles by surface area, 0 <= P < 50 (default 1)");
      range->excludes(pct);
      sub.add_option("--map", a->map, "coolwarm (default for signed fields), viridis (default for magnitudes), magma");
      sub.add_flag("--log", a->log, "Logarithmic scale (symmetric log for signed fields)");
      sub.add_option("-o,--output", a->output, "Output .ply")->required();
      sub.add_flag("--binary", a->binary, "Binary PLY");
      sub.add_flag("--json", a->json, "Print the summary as JSON");
      sub.add_flag("-q,--quiet", a->quiet, "No progress bar");
      return [a]() { return run_curvature(*a); };
    });

}  // namespace
}  // namespace subdiv::cli
