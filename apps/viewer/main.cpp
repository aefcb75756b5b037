// `subdiv-view IN`: interactive viewer. GLFW window + Dear ImGui panel over the same Renderer
// the headless CLI uses. The keys and mouse actions are listed in one table (key_help.cpp) that
// `--help` and the in-window help (h or ?) both show.
//
// Where things are: viewer.h/.cpp the state and what keys and picks do; viewer_panel.cpp the
// panel (docked left, collapsible; the view is framed in the area it leaves free), its colour
// legend with the field's histogram, the control-mesh statistics, the pick read-out and the
// popups; viewer_input.cpp the GLFW callbacks and scripted input (input_script.h); frame_loop.cpp
// progressive anti-aliasing (1 sample while the picture changes, the full MSAA count once it has
// been still for kRefineIdleSeconds, nothing after); screenshot.cpp screenshots with a name, a
// size and optionally the panel; frame_player and prt_mode the fairing-run player and PRT.
#include "apps/viewer/frame_loop.h"
#include "apps/viewer/key_help.h"
#include "apps/viewer/screenshot.h"
#include "apps/viewer/viewer.h"
#include "apps/viewer/viewer_input.h"
#include "render/core/env_map.h"
#include "render/gl/gl_context.h"
#include "render/gl/shading_choice.h"

#include <CLI/CLI.hpp>
#include <imgui.h>
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl3.h>

#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <optional>

namespace {

using namespace subdiv;
using namespace subdiv::render;
using namespace subdiv::viewer;

struct Options {
  std::string input, env_path, keys, screenshot, screenshot_size, size = "1024x768", frames_arg, range_arg;
  std::string shading, up = "auto", prt_basis = "sh:5", prt_transport = "shadowed";
  int frames = 0, level = 2, samples = RenderSettings{}.samples, prt_samples = 1024;
  double percentile = 1;
  bool stats = false, screenshot_ui = false;
  // Derived.
  std::string frames_dir;
  int width = 0, height = 0, shot_width = 0, shot_height = 0;
  std::vector<ScriptToken> script;
  PrtSettings prt;
  UpAxis up_axis = UpAxis::Auto;
  ShadingChoice choice;
  std::optional<ColorScale> explicit_scale;
};

void add_options(CLI::App& app, Options& o) {
  app.footer(help_footer());
  app.add_option("input", o.input, "Mesh to open (.obj, .off, .ply)");
  app.add_option("--env", o.env_path, "Environment map (.hdr)");
  app.add_option("--up", o.up, kUpAxisHelp);
  app.add_option("--level", o.level, "Initial subdivision level, 0..6 as in the panel (default 2)")
      ->check(CLI::Range(0, 6));
  app.add_option("--shading", o.shading, "Initial shading (phong, curvature[:FIELD], env, mirror, prt)");
  app.add_option("--basis", o.prt_basis, "PRT basis sh:ORDER | haar:TERMS | lights:COUNT (default sh:5)");
  app.add_option("--transport", o.prt_transport, "PRT transport unshadowed | shadowed | interreflected");
  app.add_option("--prt-samples", o.prt_samples, "PRT directions a vertex integrates, 16..16777216 (default 1024)")
      ->check(CLI::Range(16, 1 << 24));
  auto* range =
      app.add_option("--range", o.range_arg, "Curvature colour range MIN,MAX (default: robust auto range, as in render)");
  range->excludes(app.add_option("--percentile", o.percentile,
                                 "Curvature colour range from the [P, 100-P] percentiles by surface area, 0 <= P < 50 "
                                 "(default 1, as in render)"));
  app.add_option("--size", o.size, "Window size WxH (default 1024x768)");
  app.add_option("--keys", o.keys, "Scripted input, one token a frame (e.g. \"+wc[click:300,200]q\"; see below)");
  app.add_option("--frames", o.frames_arg,
                 "DIR: play the iterates of `subdiv optimize --frames DIR`; N: quit after N frames (as --quit-after)");
  app.add_option("--quit-after", o.frames, "Quit after N frames, 0..10^7 (0: run until closed)")
      ->check(CLI::Range(0, 10000000));
  app.add_option("--screenshot", o.screenshot, "Save the last frame to this PNG (a full-MSAA render; .png only)");
  app.add_option("--screenshot-size", o.screenshot_size, "Size WxH of --screenshot (default the window's)");
  app.add_flag("--screenshot-ui", o.screenshot_ui, "--screenshot with the panel drawn over the view");
  app.add_option("--samples", o.samples,
                 "MSAA samples of a refined (still) frame, 1..32 (default 4; moving frames use 1)")
      ->check(CLI::Range(1, 32));
  app.add_flag("--stats", o.stats,
               "On exit, print how many frames rendered the scene at 1 sample, at full MSAA, or not");
}

// The checks that need no window; false after printing one line.
bool check_options(Options& o) {
  auto fail = [](const std::string& what) {
    std::cerr << "subdiv-view: " << what << "\n";
    return false;
  };
  if (!o.frames_arg.empty()) {
    char* end = nullptr;
    const long n = std::strtol(o.frames_arg.c_str(), &end, 10);
    if (end && *end == '\0' && end != o.frames_arg.c_str()) {
      if (n < 0 || n > 10000000) return fail("--frames: a frame count must be in 0..10^7, got " + o.frames_arg);
      o.frames = static_cast<int>(n);
    } else {
      o.frames_dir = o.frames_arg;
    }
  }
  if (o.shading.empty()) o.shading = o.frames_dir.empty() ? "phong" : "curvature";
  try {
    o.script = parse_input_script(o.keys);
  } catch (const std::invalid_argument& e) {
    return fail(std::string("--keys: ") + e.what());
  }
  // A script without a quit key ends by itself: its tokens, two frames to settle, the last.
  if (!o.script.empty() && o.frames == 0 && !script_quits(o.script))
    o.frames = static_cast<int>(std::min<size_t>(o.script.size(), 10000000 - 3)) + 3;
  if (!o.screenshot.empty() && !screenshot_name_problem(o.screenshot).empty())
    return fail("--screenshot: " + screenshot_name_problem(o.screenshot));
  if (!o.screenshot_size.empty() && !parse_screenshot_size(o.screenshot_size, o.shot_width, o.shot_height))
    return fail("--screenshot-size: expected WxH, 16..16384 a side, got '" + o.screenshot_size + "'");
  if ((!o.screenshot_size.empty() || o.screenshot_ui) && o.screenshot.empty())
    return fail("--screenshot-size and --screenshot-ui need --screenshot FILE.png");
  char x = 0;
  if (std::sscanf(o.size.c_str(), "%d%c%d", &o.width, &x, &o.height) != 3 || o.width < 16 || o.height < 16)
    return fail("--size: expected WxH, got '" + o.size + "'");
  try {
    parse_prt_basis(o.prt_basis, o.prt);
    o.prt.transport = parse_prt_transport(o.prt_transport);
    o.prt.samples = o.prt_samples;
    check_prt_settings(o.prt);
  } catch (const std::exception& e) {
    return fail(std::string("--basis/--transport: ") + e.what());
  }
  try {
    o.up_axis = parse_up_axis(o.up);
  } catch (const std::invalid_argument& e) {
    return fail(std::string("--up: ") + e.what());
  }
  try {
    o.choice = parse_shading(o.shading);
  } catch (const std::exception& e) {
    return fail(std::string("--shading: ") + e.what());
  }
  try {
    check_color_percentile(o.percentile);
  } catch (const std::invalid_argument& e) {
    return fail(std::string("--percentile: ") + e.what());
  }
  try {
    if (!o.range_arg.empty())
      o.explicit_scale = explicit_color_scale(o.range_arg, curvature_field_signed(o.choice.field), false);
  } catch (const std::invalid_argument& e) {
    return fail(std::string("--range: ") + e.what());
  }
  return true;
}

// Opens the input (or the first frame of a run) and builds its geometry; false after one line.
bool open_input(Viewer& v, Options& o) {
  if (!o.frames_dir.empty()) {
    v.player.load(o.frames_dir);
    if (o.input.empty()) o.input = o.frames_dir + "/" + v.player.name();
  }
  if (o.input.empty()) return true;
  v.open(o.input);
  if (!v.have_mesh) return false;
  v.rebuild();  // the initial level is refused here, with the estimate, not shown as a blank frame
  if (v.geometry_failed) {
    std::cerr << "subdiv-view: " << v.status << "\n";
    return false;
  }
  if (v.player.empty()) return true;
  if (v.player.mesh().n_vertices() != v.mesh.n_vertices()) {
    std::cerr << "subdiv-view: --frames " << o.frames_dir << ": the frames do not match " << o.input << "\n";
    return false;
  }
  v.show_frame();
  v.rebuild();  // the colour range: the union over every frame (Viewer::run_color_scale)
  return true;
}

int run(Options& o) {
  GlWindow window(o.width, o.height, "subdiv-view");
  Renderer renderer;
  Viewer v;
  v.renderer = &renderer;
  v.window = &window;
  v.level = o.level;
  v.up = o.up_axis;
  v.field = o.choice.field;
  if (o.explicit_scale) v.settings.field_scale = o.explicit_scale, v.auto_range = false;
  v.settings.field_percentile = o.percentile;
  v.settings.samples = o.samples;
  const bool scripted = !o.script.empty() || o.frames > 0;
  EnvMap env;  // kept: PRT relights from it
  if (!o.env_path.empty()) env = load_env_map(o.env_path), renderer.set_environment(env);
  v.prt = std::make_unique<PrtMode>(o.prt, scripted);
  v.prt->set_environment(o.env_path.empty() ? nullptr : &env);
  if (o.choice.shading == Shading::Prt && o.prt.basis != PrtBasis::Lights && !renderer.has_environment()) {
    std::cerr << "subdiv-view: --shading prt with --basis " << o.prt_basis << " needs --env FILE.hdr\n";
    return 1;
  }
  if ((o.choice.shading == Shading::Env || o.choice.shading == Shading::Mirror) && !renderer.has_environment()) {
    std::cerr << "subdiv-view: --shading " << o.shading << " needs --env FILE.hdr\n";
    return 1;
  }
  v.set_shading(o.choice.shading);
  if (!open_input(v, o)) return 1;
  install_input_callbacks(v, window.handle());
  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  ImGui::GetIO().IniFilename = nullptr;                 // no imgui.ini next to the user's files
  ImGui_ImplGlfw_InitForOpenGL(window.handle(), true);  // chains to the callbacks above
  ImGui_ImplOpenGL3_Init("#version 450");
  LoopOptions loop;
  loop.script = o.script;
  loop.frames = o.frames;
  loop.scripted = scripted;
  loop.stats = o.stats;
  if (!o.screenshot.empty())
    loop.final_screenshot = ScreenshotRequest{o.screenshot, o.shot_width, o.shot_height, o.screenshot_ui};
  run_frame_loop(v, loop);
  ImGui_ImplOpenGL3_Shutdown();
  ImGui_ImplGlfw_Shutdown();
  ImGui::DestroyContext();
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"subdiv-view: interactive viewer of a subdivision mesh"};
  Options o;
  add_options(app, o);
  CLI11_PARSE(app, argc, argv);
  if (!check_options(o)) return 1;
  try {
    return run(o);
  } catch (const GlContextError& e) {
    std::cerr << "subdiv-view: " << e.what() << "\n";
  } catch (const std::exception& e) {
    std::cerr << "subdiv-view: " << e.what() << "\n";
  }
  return 1;
}
