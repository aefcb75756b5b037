// `subdiv sheet IN -o OUT.png`: a contact sheet of one model, rendered headlessly: the
// control cage, subdivision levels 1-3 with their wireframes, the limit surface coloured
// by a curvature field (--field, default mean; with its colour bar) and a lit presentation render. With --after
// FAIRED.obj (the same cage after `subdiv optimize` or `subdiv smooth`) a third row shows the
// before/after pair in that field on one colour range, and the faired surface lit.
#include "subdiv/tessellate/curvature_field.h"
#include "apps/cli/commands.h"
#include "apps/cli/progress_bar.h"
#include "apps/cli/render_options.h"
#include "apps/cli/up_option.h"
#include "mesh/mesh_io.h"
#include "render/gl/renderer.h"
#include "render/core/scene_geometry.h"

#include <iostream>
#include <cstdio>
#include <memory>
#include <optional>

namespace subdiv::cli {
namespace {

struct SheetArgs {
  std::string input, output, env, camera, after, field = "mean", range, up = "auto";
  int tile = 320;
  double percentile = 1;
  bool log = false, quiet = false;
};

int run_sheet(const SheetArgs& a) {
  using namespace subdiv::render;
  require_png_output(a.output);
  if (a.tile < 32 || a.tile > 4096) throw CliError("--tile: expected 32..4096 pixels, got " + std::to_string(a.tile));
  float az = 35, el = 20;
  if (!a.camera.empty() && std::sscanf(a.camera.c_str(), "%f,%f", &az, &el) != 2)
    throw CliError("--camera: expected AZ,EL in degrees, got '" + a.camera + "'");
  CurvatureField field;
  try {
    field = parse_curvature_field(a.field);
  } catch (const std::invalid_argument& e) {
    throw CliError(std::string("--field: ") + e.what());
  }
  std::optional<ColorScale> explicit_scale;
  if (!a.range.empty()) {
    try {
      explicit_scale = explicit_color_scale(a.range, curvature_field_signed(field), a.log);
    } catch (const std::invalid_argument& e) {
      throw CliError(std::string("--range: ") + e.what());
    }
  }
  const double percentile = checked_percentile(a.percentile);
  RenderInputs in = load_render_inputs(a.input, a.env);
  const render::ModelFrame model = orient_for_display(in.mesh, a.up, a.quiet);
  const Mesh& mesh = in.mesh;

  Mesh faired;
  if (!a.after.empty()) {
    faired = read_mesh(a.after);
    if (faired.n_vertices() != mesh.n_vertices() || faired.n_faces() != mesh.n_faces())
      throw CliError("--after " + a.after + ": not the same cage as " + a.input + " (" +
                     std::to_string(faired.n_vertices()) + " vs " + std::to_string(mesh.n_vertices()) + " vertices)");
    apply_model_frame(faired, model);  // the input's frame, so both rows show the same view
  }
  const int cols = 3, rows = a.after.empty() ? 2 : 3;
  Image sheet(cols * a.tile, rows * a.tile);
  SceneGeometry cage = build_scene(mesh, SceneOptions{0, false, false, CurvatureField::Mean, 0});
  // Every panel uses the same camera, framed to the cage (which encloses the levels).
  Bounds frame = cage.surface.bounds();
  for (const auto& p : cage.cage.positions) frame.min = glm::min(frame.min, p), frame.max = glm::max(frame.max, p);
  Camera camera = Camera::framed(frame, az, el, 1.0f);
  camera.fit_points(cage.cage.positions);

  ProgressBar bar = ProgressBar::for_terminal("sheet", "panels", a.quiet);
  Renderer r;  // one renderer: shaders compile once, the environment is prefiltered once
  if (!a.env.empty()) r.set_environment(in.env);
  auto panel = [&](int index, const SceneGeometry& g, RenderSettings s, bool cage_lines) {
    r.set_surface(g.surface);
    r.set_wire(g.wire);
    r.set_cage(cage_lines ? g.cage : LineSet{});
    s.width = s.height = a.tile;
    Camera c = camera;  // curvature panels: refitted to the part left of the colour bar
    if (view_aspect(s) < 0.999f) {
      c.aspect = view_aspect(s);
      c.fit_points(cage.cage.positions);
    }
    r.render(c, s);
    sheet.paste(r.read_image(), (index % cols) * a.tile, (index / cols) * a.tile);
    bar.update(size_t(index + 1), size_t(rows * cols));
  };

  RenderSettings base;
  base.shadows.mode = ShadowMode::Pcf;
  base.show_background_env = false;  // one background for every panel (the map still lights them)
  RenderSettings s = base;
  s.show_cage = true;
  s.caption = "control cage";
  panel(0, cage, s, true);
  for (int level = 1; level <= 3; ++level) {
    SceneGeometry g = build_scene(mesh, SceneOptions{level, false, false, CurvatureField::Mean, 0});
    s = base;
    s.show_wire = level < 3;
    s.caption = "level " + std::to_string(level);
    panel(level, g, s, false);
  }
  s = base;
  try {
    SceneGeometry g = build_scene(mesh, SceneOptions{3, false, true, field, 0});
    s.shading = Shading::Curvature;
    s.tone_map.curve = ToneMapCurve::Linear;
    s.field_label = g.field_label;
    s.field_log = a.log;
    s.field_percentile = percentile;
    s.field_scale = explicit_scale;
    s.caption = "limit surface, " + curvature_field_label(field);
    panel(4, g, s, false);
  } catch (const std::runtime_error& e) {
    // The exact evaluator may be missing from this build: show the limit positions instead.
    std::cerr << "subdiv: warning: " << e.what() << "; limit panel without curvature\n";
    SceneGeometry g = build_scene(mesh, SceneOptions{3, true, false, CurvatureField::Mean, 0});
    s.caption = "limit positions (no curvature)";
    panel(4, g, s, false);
  }
  s = base;
  s.shadows.mode = ShadowMode::Pcss;
  s.shading = a.env.empty() ? Shading::Phong : Shading::Env;
  s.caption = "presentation";
  panel(5, build_scene(mesh, SceneOptions{3, true, false, CurvatureField::Mean, 0}), s, false);

  if (!a.after.empty()) {  // before / after on the range of the input
    SceneGeometry before = build_scene(mesh, SceneOptions{3, false, true, field, 0});
    SceneGeometry after = build_scene(faired, SceneOptions{3, false, true, field, 0});
    r.set_surface(before.surface);
    s = base;
    s.shading = Shading::Curvature;
    s.tone_map.curve = ToneMapCurve::Linear;
    s.field_label = before.field_label;
    s.field_log = a.log;
    s.field_scale = explicit_scale ? *explicit_scale : r.auto_field_scale(a.log, percentile);
    s.caption = "before: " + curvature_field_label(field);
    panel(6, before, s, false);
    s.caption = "after: " + curvature_field_label(field) + " (same range)";
    panel(7, after, s, false);
    s = base;
    s.shadows.mode = ShadowMode::Pcss;
    s.shading = a.env.empty() ? Shading::Phong : Shading::Env;
    s.caption = "after: presentation";
    panel(8, build_scene(faired, SceneOptions{3, true, false, CurvatureField::Mean, 0}), s, false);
  }
  bar.finish();
  ensure_parent_dir(a.output);
  write_png(sheet, a.output);
  if (!a.quiet) std::printf("wrote %s (%d x %d, %d panels)\n", a.output.c_str(), sheet.width, sheet.height, rows * cols);
  return 0;
}

}  // namespace

SUBDIV_REGISTER_COMMAND(
    sheet, "sheet", "Contact sheet: cage, levels 1-3, limit curvature, lit render", [](CLI::App& sub) {
      auto args = std::make_shared<SheetArgs>();
      add_render_io_options(sub, args->input, args->output, "Output image (.png)");
      sub.add_option("--tile", args->tile, "Panel size in pixels, 32..4096 (default 320; the sheet is 3 x 2 panels)")
          ->check(CLI::Range(32, 4096));
      sub.add_option("--env", args->env, "Environment map (.hdr) for the presentation panel");
      sub.add_option("--camera", args->camera,
                     "Camera azimuth,elevation in degrees from the model's front (default 35,20: front three-quarter)");
      add_up_option(sub, args->up);
      sub.add_option(
          "--field", args->field,
          "Curvature field of the curvature panels: " + curvature_field_names() + " (default mean)");
      auto* range = sub.add_option("--range", args->range,
                                   "Colour range MIN,MAX of the curvature panels (default: the robust range of "
                                   "each; with --after, the input's)");
      add_percentile_option(sub, args->percentile, range);
      sub.add_flag("--log", args->log, "Curvature panels on a log scale (symmetric log for signed fields)");
      sub.add_flag("-q,--quiet", args->quiet, "No progress bar, framing or 'wrote' line");
      sub.add_option("--after", args->after, "The same cage faired (subdiv optimize/smooth): adds a before/after row");
      return [args]() { return run_sheet(*args); };
    });

}  // namespace subdiv::cli
