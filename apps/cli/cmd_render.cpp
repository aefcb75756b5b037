// `subdiv render IN -o OUT.png [...]`: headless render (EGL, no X or GPU needed) of a
// control mesh at a subdivision level, with the shading, shadows, environment, overlays
// and camera chosen on the command line; `--turntable N` writes N frames around the model.
#include "subdiv/tessellate/curvature_field.h"
#include "apps/cli/commands.h"
#include "apps/cli/progress_bar.h"
#include "apps/cli/prt_options.h"
#include "apps/cli/render_options.h"
#include "apps/cli/up_option.h"
#include "apps/cli/vocabulary.h"
#include "mesh/resource.h"
#include "render/gl/renderer.h"
#include "render/core/scene_geometry.h"
#include "render/gl/shading_choice.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>

namespace subdiv::cli {
namespace {

struct RenderArgs {
  std::string input, output = "", size = "512x512", shading = "phong", shadows = "pcf", env, camera, light, up = "auto";
  std::string range, map;
  bool log = false;
  int level = 2, turntable = 0, samples = 4, shadow_map = 2048, grid = 0;
  double tolerance = 0.0, exposure = 1.0, light_size = 0.04, light_intensity = 2.5, env_rotation = 0.0;
  double percentile = 1;
  bool limit = false, cage = false, wire = false, no_ground = false, linear = false, fixed_exposure = false;
  bool opaque_lines = false;
  PrtArgs prt;
};

// "A,B,..." -> exactly n numbers, else CliError naming the option.
std::vector<float> parse_numbers(const std::string& text, size_t n, const std::string& option) {
  std::vector<float> v;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    char* end = nullptr;
    float x = std::strtof(item.c_str(), &end);
    if (item.empty() || *end != '\0' || !std::isfinite(x))
      throw CliError(option + ": expected " + std::to_string(n) + " comma-separated numbers, got '" + text + "'");
    v.push_back(x);
  }
  if (v.size() != n)
    throw CliError(option + ": expected " + std::to_string(n) + " comma-separated numbers, got '" + text + "'");
  return v;
}

std::pair<int, int> parse_size(const std::string& s) {
  int w = 0, h = 0;
  char x = 0, extra = 0;
  if (std::sscanf(s.c_str(), "%d%c%d%c", &w, &x, &h, &extra) != 3 || (x != 'x' && x != 'X') || w < 1 || h < 1 ||
      w > 16384 || h > 16384)
    throw CliError("--size: expected WxH with 1 <= W, H <= 16384, got '" + s + "'");
  return {w, h};
}

std::string frame_path(const std::string& out, int i) {
  std::filesystem::path p(out);
  char num[16];
  std::snprintf(num, sizeof num, "_%03d", i);
  return (p.parent_path() / (p.stem().string() + num + p.extension().string())).string();
}

int run_render(const RenderArgs& a) {
  using namespace subdiv::render;
  require_png_output(a.output);
  if (a.tolerance < 0.0 || (a.tolerance > 0.0 && !(a.tolerance < 1.0)))
    throw CliError("--tolerance: expected 0 < T < 1 (relative to the bounding-box diagonal)");
  if (a.level < 0 || a.level > 8) throw CliError("--level: expected 0..8, got " + std::to_string(a.level));
  if (a.turntable < 0 || a.turntable > 3600) throw CliError("--turntable: expected 1..3600 frames");
  auto [width, height] = parse_size(a.size);
  {
    // Frame targets: MSAA colour (RGBA16F) and depth per sample, resolve, tone-mapped RGBA8, read back.
    const std::int64_t pixels = sat_mul(width, height);
    const std::int64_t need =
        sat_add(sat_mul(pixels, sat_add(sat_mul(a.samples, 12), 48)), sat_mul(sat_mul(a.shadow_map, a.shadow_map), 8));
    try {
      check_memory(need, "render " + a.size + " at " + std::to_string(a.samples) + " samples");
    } catch (const std::runtime_error& e) {
      throw CliError(e.what());
    }
  }
  ShadingChoice choice;
  ShadowMode shadow_mode;
  try {
    choice = parse_shading(a.shading);
    shadow_mode = parse_shadow_mode(a.shadows);
  } catch (const std::invalid_argument& e) {
    throw CliError(std::string(a.shading == "" ? "--shading" : "--shading/--shadows") + ": " + e.what());
  }
  if ((choice.shading == Shading::Env || choice.shading == Shading::Mirror) && a.env.empty())
    throw CliError("--shading " + a.shading + " needs --env FILE.hdr");
  const bool prt = choice.shading == Shading::Prt;
  // --transfer FILE: the basis and transport are the file's (read_given_transfer).
  std::optional<PrtTransfer> given;
  if (prt && !a.prt.transfer.empty()) given = read_given_transfer(a.prt);
  const PrtSettings prt_settings = given ? given->settings : prt ? prt_settings_from(a.prt) : PrtSettings{};
  if (prt && prt_settings.basis != PrtBasis::Lights && a.env.empty())
    throw CliError("--shading prt with basis " + prt_basis_name(prt_settings) +
                   (given ? " (from " + a.prt.transfer + ")" : "") + " needs --env FILE.hdr (or --basis lights:N)");
  std::vector<float> cam = a.camera.empty() ? std::vector<float>{35, 20, 1} : parse_numbers(a.camera, 3, "--camera");
  if (!(cam[2] > 0)) throw CliError("--camera: the distance must be > 0");
  std::vector<float> light = a.light.empty() ? std::vector<float>{-35, 55} : parse_numbers(a.light, 2, "--light");
  RenderSettings s;
  if (!a.range.empty()) {
    try {
      s.field_scale = explicit_color_scale(a.range, curvature_field_signed(choice.field), a.log);
    } catch (const std::invalid_argument& e) {
      throw CliError(std::string("--range: ") + e.what());
    }
  }
  s.field_log = a.log;
  s.field_percentile = checked_percentile(a.percentile);
  if (!a.map.empty()) {
    try {
      s.color_map = parse_color_map(a.map);
    } catch (const std::invalid_argument& e) {
      throw CliError(std::string("--map: ") + e.what());
    }
  }
  if (a.shadow_map < 16 || a.shadow_map > 16384) throw CliError("--shadow-map: expected 16..16384 texels");

  RenderInputs in = load_render_inputs(a.input, a.env);
  orient_for_display(in.mesh, a.up, a.prt.quiet);
  SceneOptions so;
  so.level = a.level;
  so.limit = a.limit;
  so.curvature = choice.shading == Shading::Curvature;
  so.field = choice.field;
  so.grid = a.grid;
  so.tolerance = a.tolerance;
  so.exact_limit = prt;  // PRT lights the exact limit tessellation (exact normals)
  SceneGeometry scene;
  {
    ProgressBar bar = ProgressBar::for_terminal("render: geometry", "", a.prt.quiet);
    so.progress = bar.callback();
    scene = build_scene(in.mesh, so);
  }
  std::vector<glm::vec3> prt_irradiance;
  std::optional<glm::vec3> prt_lights_up;
  if (prt) {
    const PrtTransfer transfer = given ? check_given_transfer(std::move(*given), scene.surface, a.prt)
                                       : obtain_transfer(scene.surface, prt_settings, a.prt, "render");
    prt_irradiance = relight_once(transfer, a.prt, in.env, a.env_rotation);
    if (transfer.settings.basis == PrtBasis::Lights) prt_lights_up = prt_lights_irradiance_up(transfer, a.prt, in.env, a.env_rotation);
  }
  Renderer renderer;
  renderer.set_surface(scene.surface);
  renderer.set_cage(scene.cage);
  renderer.set_wire(scene.wire);
  if (!a.env.empty()) renderer.set_environment(in.env);
  if (prt) renderer.set_vertex_rgb(prt_irradiance);

  s.width = width, s.height = height;
  s.samples = a.samples;
  s.shading = choice.shading;
  s.shadows.mode = shadow_mode;
  s.shadows.map_size = a.shadow_map;
  s.shadows.light_size = float(a.light_size);
  s.line_fade = !a.opaque_lines;
  s.show_cage = a.cage, s.show_wire = a.wire, s.show_ground = !a.no_ground;
  s.prt_irradiance_up = prt_lights_up;  // the lights basis lights the ground and sets the exposure
  s.light_azimuth_deg = light[0], s.light_elevation_deg = light[1];
  s.light_intensity = float(a.light_intensity);
  s.env_rotation_deg = float(a.env_rotation);
  s.tone_map.exposure = float(a.exposure);
  s.auto_exposure = !a.fixed_exposure;
  s.tone_map.curve = a.linear || s.shading == Shading::Curvature ? ToneMapCurve::Linear : ToneMapCurve::Filmic;
  s.field_label = scene.field_label;
  // Fitted to the part of the frame the view fills (left of a curvature colour bar's margin).
  Camera camera = Camera::framed(renderer.bounds(), cam[0], cam[1], cam[2], view_aspect(s));
  {  // Fit what is drawn. With the cage shown, its points alone: every Catmull-Clark rule is a
    // convex combination, so the surface lies in the cage's convex hull, and the fit (a convex
    // function of the point) is largest at the hull's vertices. A turntable keeps one size: the
    // farthest fit over its frames, sampled at 72 azimuths at most (5 degrees apart; between them
    // the fit changes by well under its 10% margin).
    std::vector<float> azimuths;
    const int samples = std::min(a.turntable, 72);
    for (int i = 0; i < samples; ++i) azimuths.push_back(cam[0] + 360.0f * float(i) / float(samples));
    camera.fit_points(a.cage ? scene.cage.positions : scene.surface.positions, azimuths);
  }

  ensure_parent_dir(a.output);
  if (s.shading == Shading::Curvature && !a.prt.quiet) {  // the range the colours span, as `curvature` says it
    const ColorScale used = renderer.field_scale(s);
    std::printf("colour range [%.6g, %.6g] of %s (%s)%s\n", used.lo, used.hi, scene.field_label.c_str(),
                s.field_scale ? "--range" : percentile_range_words(a.percentile, scene.surface.field_by_area.empty()).c_str(),
                used.log ? ", log scale" : "");
  }
  if (!a.prt.quiet && s.shading != Shading::Curvature) {
    if (s.auto_exposure)
      std::printf("exposure %.4g (automatic %.4g x --exposure %.4g)\n", renderer.exposure_factor(s) * s.tone_map.exposure,
                  renderer.exposure_factor(s), s.tone_map.exposure);
    else
      std::printf("exposure %.4g (fixed)\n", s.tone_map.exposure);
  }
  if (a.turntable == 0) {
    renderer.render(camera, s);
    write_png(renderer.read_image(), a.output);
    if (!a.prt.quiet) std::printf("wrote %s (%d x %d)\n", a.output.c_str(), width, height);
    return 0;
  }
  ProgressBar frames = ProgressBar::for_terminal("render", "frames", a.prt.quiet);
  for (int i = 0; i < a.turntable; ++i) {
    Camera c = camera;
    c.azimuth_deg = cam[0] + 360.0f * float(i) / float(a.turntable);
    renderer.render(c, s);
    write_png(renderer.read_image(), frame_path(a.output, i));
    frames.update(size_t(i + 1), size_t(a.turntable));
  }
  frames.finish();
  if (!a.prt.quiet)
    std::printf("wrote %d frames %s .. %s (%d x %d)\n", a.turntable, frame_path(a.output, 0).c_str(),
                frame_path(a.output, a.turntable - 1).c_str(), width, height);
  // A video too when ffmpeg is installed (frames stay either way).
  if (std::system("command -v ffmpeg > /dev/null 2>&1") == 0) {
    std::filesystem::path p(a.output);
    std::string pattern = (p.parent_path() / (p.stem().string() + "_%03d.png")).string();
    std::string video = (p.parent_path() / (p.stem().string() + ".mp4")).string();
    std::string cmd = "ffmpeg -loglevel error -y -framerate 30 -i '" + pattern +
                      "' -pix_fmt yuv420p -vf 'pad=ceil(iw/2)*2:ceil(ih/2)*2' '" + video + "'";
    if (std::system(cmd.c_str()) != 0) std::cerr << "subdiv: warning: ffmpeg failed; frames kept\n";
  } else {
    std::cerr << "subdiv: " << a.turntable << " frames written; no video (ffmpeg is not installed)\n";
  }
  return 0;
}

}  // namespace

SUBDIV_REGISTER_COMMAND(render, "render", "Render a mesh to PNG headlessly (OpenGL through EGL)", [](CLI::App& sub) {
  auto args = std::make_shared<RenderArgs>();
  add_render_io_options(sub, args->input, args->output, "Output image (.png); with --turntable, OUT_000.png ...");
  sub.add_option("--size", args->size, "Image size WxH (default 512x512)");
  auto* level =
      sub.add_option("-l,--level", args->level, "Subdivision level K, 0..8 (default 2)")->check(CLI::Range(0, 8));
  sub.add_option("--tolerance,--tol", args->tolerance,
                 "Adaptive limit tessellation to this deviation (relative to the bbox diagonal) instead of --level")
      ->excludes(level);
  sub.add_flag("--limit", args->limit, "Move the level's vertices to the limit surface");
  sub.add_option("--shading", args->shading,
                 "phong | curvature[:FIELD] (FIELD: " + curvature_field_names() +
                     ") | env | mirror | prt (precomputed radiance transfer: see --basis, --transport)");
  sub.add_option("--shadows", args->shadows, "none | hard | pcf | pcss (default pcf)");
  sub.add_option("--shadow-map", args->shadow_map, "Shadow map size in texels, 16..16384 (default 2048)")
      ->check(CLI::Range(16, 16384));
  sub.add_option("--light-size", args->light_size,
                 "PCSS light size: tangent of its angular radius, 0..1 (default 0.04)")
      ->check(CLI::Range(0.0, 1.0));
  sub.add_option("--light", args->light, "Key light azimuth,elevation in degrees (default -35,55)");
  sub.add_option("--light-intensity", args->light_intensity,
                 "Key light irradiance, 0..1e6 (default 2.5; with --shading prt beside the transferred light, 0: "
                 "that alone)")
      ->check(CLI::Range(0.0, 1e6));
  sub.add_option("--env", args->env, "Environment map (.hdr, equirectangular)");
  sub.add_option("--env-rotation", args->env_rotation, "Rotate the environment about +y, -3600..3600 degrees")
      ->check(CLI::Range(-3600.0, 3600.0));
  sub.add_option("--exposure", args->exposure,
                 "Exposure factor before tone mapping, 1e-6..1e6 (default 1), times the automatic one")
      ->check(CLI::Range(1e-6, 1e6));
  sub.add_flag("--linear", args->linear, "Linear tone curve instead of filmic");
  sub.add_flag("--fixed-exposure", args->fixed_exposure,
               "No automatic exposure: --exposure alone (the automatic one exposes for the light a horizontal "
               "surface receives from the map and the key light, docs/RENDERING.md)");
  auto* range = sub.add_option("--range", args->range, "Curvature colour range MIN,MAX (default: robust auto range)");
  add_percentile_option(sub, args->percentile, range);
  sub.add_option("--map", args->map,
                 "Curvature colour map coolwarm | viridis | magma (default: coolwarm for signed fields, viridis for "
                 "magnitudes)");
  sub.add_flag("--log", args->log, "Curvature on a log scale (symmetric log for signed fields)");
  sub.add_option("--grid", args->grid, "Curvature: limit samples per face edge, 1..1024 (default max(8, 2^level))")
      ->check(CLI::Range(1, 1024));
  sub.add_flag("--cage", args->cage, "Overlay the control cage");
  sub.add_flag("--wire", args->wire, "Overlay the wireframe of the drawn polygons");
  sub.add_flag("--no-ground", args->no_ground, "No ground plane");
  sub.add_flag("--opaque-lines", args->opaque_lines,
               "Wire and cage lines fully opaque (default: segments under 8 (cage 5) pixels on screen fade)");
  sub.add_option("--camera", args->camera,
                 "Camera azimuth,elevation,distance (degrees from the model's front, relative distance; default "
                 "35,20,1: the front three-quarter view, the model fitted to the frame)");
  add_up_option(sub, args->up);
  sub.add_option("--msaa", args->samples, "MSAA samples, 1..32 (default 4)")->check(CLI::Range(1, 32));
  add_old_spelling(sub, "--samples", args->samples, "--msaa")->check(CLI::Range(1, 32));
  sub.add_option("--turntable", args->turntable, "Write N frames around the model (and an MP4 with ffmpeg), 1..3600")
      ->check(CLI::Range(1, 3600));
  sub.add_flag("-q,--quiet", args->prt.quiet, "No progress bar, framing, exposure, colour range or 'wrote' line");
  add_prt_options(sub, args->prt, true);
  return [args]() { return run_render(*args); };
});

}  // namespace subdiv::cli
