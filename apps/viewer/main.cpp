// `subdiv-view IN`: interactive viewer. GLFW window + Dear ImGui panel over the same
// Renderer the headless CLI uses. Mouse: left drag orbits, right/middle drag pans, wheel
// zooms. Keys: + / - level, c cage, w wire, g ground, s shadows (none/hard/pcf/pcss),
// m shading, f curvature field, l / L light azimuth, e / E environment rotation, o open,
// p screenshot, q / Esc quit. Files dropped on the window are opened.
// Fairing runs: --frames DIR plays the iterates `subdiv optimize --frames DIR` kept (curvature
// colours by default, one colour range for the whole run): a frame slider, a play / pause
// button (a) and the rate; j / k step back / forward.
// For tests and scripts: --keys "..." feeds one key per frame, --frames N (or --quit-after N)
// stops after N frames, --screenshot F.png saves the last frame (the image without the UI panel, always a
// full-MSAA render), --stats prints how many frames re-rendered the scene and how.
//
// Progressive anti-aliasing: the scene is rendered only when the picture changes. While
// anything changes (camera, key, panel, light or environment, window size) a frame renders
// the scene with 1 sample a pixel; the first frame in which nothing changed renders it once
// with the full MSAA count (RenderSettings::samples, --samples); after that the loop waits
// for events (glfwWaitEventsTimeout) and only re-presents the kept image (a blit) under a
// freshly drawn UI panel.
#include "apps/viewer/frame_player.h"
#include "apps/viewer/prt_mode.h"
#include "mesh/mesh_io.h"
#include "render/core/env_map.h"
#include "render/gl/gl_context.h"
#include "render/gl/gl_window.h"
#include "render/gl/renderer.h"
#include "render/core/scene_geometry.h"
#include "render/gl/shading_choice.h"

#include <optional>
#include <CLI/CLI.hpp>
#include <epoxy/gl.h>
#include <GLFW/glfw3.h>
#include <imgui.h>
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl3.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <memory>
#include <vector>

namespace {

using namespace subdiv;
using namespace subdiv::render;

const char* kShadingNames[] = {"phong", "curvature", "env", "mirror", "prt"};
constexpr int kFieldCount = int(sizeof(kCurvatureFields) / sizeof(kCurvatureFields[0]));
// ImGui's combo of the fields: their names in CurvatureField order.
bool field_name_getter(void*, int i, const char** out) {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n;
    for (CurvatureField k : kCurvatureFields) n.push_back(curvature_field_name(k));
    return n;
  }();
  if (i < 0 || i >= kFieldCount) return false;
  *out = names[i].c_str();
  return true;
}
const char* kShadowNames[] = {"none", "hard", "pcf", "pcss"};

// Input events seen (any GLFW callback): the idle loop wakes on them and redraws the panel.
unsigned long g_events = 0;

// What kind of work a frame did for the scene image.
enum class FrameKind { None, Interactive, Refined, Idle };

// Everything the scene image depends on (the UI panel aside); two equal keys give the
// same picture, so a frame whose key equals the last rendered one need not render.
struct SceneKey {
  std::vector<float> numbers;
  std::string text;
  bool operator==(const SceneKey& o) const { return numbers == o.numbers && text == o.text; }
  bool operator!=(const SceneKey& o) const { return !(*this == o); }
};

struct Viewer {
  std::string mesh_path, screenshot_path, status;
  Mesh mesh;
  bool have_mesh = false;
  int level = 2;
  CurvatureField field = CurvatureField::Mean;
  bool dirty_geometry = true;
  Renderer* renderer = nullptr;
  GlWindow* window = nullptr;
  Camera camera;
  bool camera_framed = false;
  RenderSettings settings;
  bool auto_range = true;
  bool want_screenshot = false;
  bool open_popup = false;
  char open_path[1024] = "";
  double last_x = 0, last_y = 0;
  unsigned geometry_version = 0;  // bumped by every rebuild that replaced the geometry
  // The frame loop's bookkeeping (progressive anti-aliasing).
  FrameKind last_kind = FrameKind::None;   // what the last frame did
  FrameKind shown_kind = FrameKind::None;  // how the image on screen was rendered
  // The last completed frame that rendered the scene (what the panel shows).
  FrameKind scene_kind = FrameKind::None;
  float scene_ms = 0.0f;
  float frame_ms = 0.0f;                         // duration of the last frame (any kind)
  subdiv::viewer::FramePlayer player;            // iterates of a fairing run (--frames DIR)
  std::unique_ptr<subdiv::viewer::PrtMode> prt;  // PRT shading (prt_mode.h)
  unsigned prt_version = 0;                      // changes with every relit upload

  void show_frame() {
    const Mesh& m = player.mesh();
    for (auto v : m.poly.vertices()) mesh.poly.set_point(mesh.poly.vertex_handle(v.idx()), m.poly.point(v));
    dirty_geometry = true;
    status = player.name() + " (" + std::to_string(player.current() + 1) + " / " + std::to_string(player.size()) + ")";
  }

  SceneKey scene_key(int fw, int fh) const {
    const RenderSettings& s = settings;
    SceneKey k;
    k.numbers = {float(fw),
                 float(fh),
                 float(geometry_version),
                 float(int(s.shading)),
                 float(int(s.shadows.mode)),
                 float(s.shadows.map_size),
                 s.shadows.pcf_radius_texels,
                 s.shadows.light_size,
                 s.shadows.slope_bias,
                 s.shadows.normal_offset_texels,
                 float(s.show_cage),
                 float(s.show_wire),
                 float(s.show_ground),
                 float(s.show_background_env),
                 float(s.deferred_shading),
                 float(s.ground_bake_size),
                 s.light_azimuth_deg,
                 s.light_elevation_deg,
                 s.light_intensity,
                 s.env_rotation_deg,
                 s.env_intensity,
                 s.albedo.x,
                 s.albedo.y,
                 s.albedo.z,
                 s.roughness,
                 s.ground_albedo.x,
                 s.ground_albedo.y,
                 s.ground_albedo.z,
                 s.tone_map.exposure,
                 float(int(s.tone_map.curve)),
                 float(s.color_map ? int(*s.color_map) : -1),
                 float(s.field_scale ? s.field_scale->lo : 0.0),
                 float(s.field_scale ? s.field_scale->hi : 0.0),
                 float(s.field_log),
                 float(s.show_color_bar),
                 camera.target.x,
                 camera.target.y,
                 camera.target.z,
                 camera.radius,
                 camera.azimuth_deg,
                 camera.elevation_deg,
                 camera.distance,
                 camera.fov_y_deg,
                 float(prt_version)};
    k.text = s.field_label + '\n' + s.caption;
    return k;
  }

  void open(const std::string& path) {
    try {
      mesh = read_mesh(path);
      mesh_path = path;
      have_mesh = true;
      dirty_geometry = true;
      camera_framed = false;
      status = "opened " + path;
    } catch (const std::exception& e) {
      status = e.what();
      std::cerr << e.what() << "\n";
    }
  }

  bool geometry_failed = false;  // the last rebuild threw (e.g. a level that cannot fit in memory)
  void rebuild() {
    if (!have_mesh || !dirty_geometry) return;
    geometry_failed = false;
    SceneOptions o;
    o.level = level;
    o.curvature = settings.shading == Shading::Curvature;
    o.exact_limit = settings.shading == Shading::Prt;  // PRT lights the exact limit (exact normals)
    o.field = field;
    try {
      SceneGeometry g = build_scene(mesh, o);
      renderer->set_surface(g.surface);
      renderer->set_cage(g.cage);
      renderer->set_wire(g.wire);
      if (prt && o.exact_limit) prt->set_surface(g.surface);
      ++geometry_version;
      settings.field_label = g.field_label;
      if (auto_range && o.curvature) settings.field_scale = renderer->auto_field_scale(settings.field_log);
    } catch (const std::exception& e) {
      status = e.what();
      geometry_failed = true;
      settings.shading = Shading::Phong;
    }
    if (!camera_framed) camera = Camera::framed(renderer->bounds()), camera_framed = true;
    dirty_geometry = false;
  }

  void key(int k, bool shift) {
    switch (k) {
      case GLFW_KEY_EQUAL:
      case GLFW_KEY_KP_ADD:
        level = std::min(level + 1, 6), dirty_geometry = true;
        break;
      case GLFW_KEY_MINUS:
      case GLFW_KEY_KP_SUBTRACT:
        level = std::max(level - 1, 0), dirty_geometry = true;
        break;
      case GLFW_KEY_C:
        settings.show_cage = !settings.show_cage;
        break;
      case GLFW_KEY_W:
        settings.show_wire = !settings.show_wire;
        break;
      case GLFW_KEY_G:
        settings.show_ground = !settings.show_ground;
        break;
      case GLFW_KEY_S:
        settings.shadows.mode = ShadowMode((int(settings.shadows.mode) + 1) % 4);
        break;
      case GLFW_KEY_M: {
        int n = renderer->has_environment() ? 5 : 2;
        set_shading(Shading((int(settings.shading) + 1) % n));
        break;
      }
      case GLFW_KEY_F:
        field = CurvatureField((int(field) + 1) % kFieldCount), dirty_geometry = true;
        break;
      case GLFW_KEY_L:
        settings.light_azimuth_deg += shift ? -15.0f : 15.0f;
        break;
      case GLFW_KEY_E:
        settings.env_rotation_deg += shift ? -15.0f : 15.0f;
        break;
      case GLFW_KEY_O:
        open_popup = true;
        break;
      case GLFW_KEY_A:
        player.playing = !player.playing;
        break;
      case GLFW_KEY_J:
        if (player.seek(player.current() - 1)) show_frame();
        break;
      case GLFW_KEY_K:
        if (player.seek(player.current() + 1)) show_frame();
        break;
      case GLFW_KEY_P:
        want_screenshot = true;
        break;
      case GLFW_KEY_Q:
      case GLFW_KEY_ESCAPE:
        window->request_close();
        break;
      default:
        break;
    }
  }

  void set_shading(Shading s) {
    bool was_curv = settings.shading == Shading::Curvature, was_prt = settings.shading == Shading::Prt;
    settings.shading = s;
    settings.tone_map.curve = s == Shading::Curvature ? ToneMapCurve::Linear : ToneMapCurve::Filmic;
    if (was_curv != (s == Shading::Curvature) || was_prt != (s == Shading::Prt)) dirty_geometry = true;
  }

  void panel() {
    ImGui::SetNextWindowPos(ImVec2(8, 8), ImGuiCond_FirstUseEver);
    ImGui::Begin("subdiv-view");
    ImGui::Text("%s", mesh_path.c_str());
    // Progressive anti-aliasing: how the image on screen was made, and what that frame cost.
    ImGui::Text("%zu triangles", renderer->n_triangles());
    const bool refined = scene_kind == FrameKind::Refined;  // refined frames use the full count
    ImGui::Text("%s %dx: %.2f ms / frame (%.0f fps)", refined ? "refined" : "interactive",
                refined ? settings.samples : 1, double(scene_ms), scene_ms > 0 ? 1000.0 / scene_ms : 0.0);
    if (last_kind == FrameKind::Idle) ImGui::Text("idle: image kept, %.2f ms to present", double(frame_ms));
    if (ImGui::SliderInt("level", &level, 0, 6)) dirty_geometry = true;
    if (!player.empty()) {
      int f = player.current();
      if (ImGui::SliderInt("frame", &f, 0, player.size() - 1) && player.seek(f)) show_frame();
      if (ImGui::Button(player.playing ? "pause (a)" : "play (a)")) player.playing = !player.playing;
      ImGui::SameLine();
      ImGui::SliderFloat("fps", &player.fps, 1.0f, 60.0f, "%.0f");
    }
    ImGui::Checkbox("cage", &settings.show_cage);
    ImGui::SameLine();
    ImGui::Checkbox("wire", &settings.show_wire);
    ImGui::SameLine();
    ImGui::Checkbox("ground", &settings.show_ground);
    int shading = int(settings.shading);
    if (ImGui::Combo("shading", &shading, kShadingNames, renderer->has_environment() ? 5 : 2))
      set_shading(Shading(shading));
    if (settings.shading == Shading::Prt && prt) prt->panel();
    if (settings.shading == Shading::Curvature) {
      int f = int(field);
      if (ImGui::Combo("field", &f, field_name_getter, nullptr, kFieldCount)) field = CurvatureField(f), dirty_geometry = true;
      ImGui::Checkbox("auto range", &auto_range);
      ImGui::SameLine();
      ImGui::Checkbox("log", &settings.field_log);
      ColorScale scale =
          auto_range || !settings.field_scale ? renderer->auto_field_scale(settings.field_log) : *settings.field_scale;
      float lo = float(scale.lo), hi = float(scale.hi);
      if (ImGui::DragFloatRange2("range", &lo, &hi, 0.01f)) {
        ScaleOptions o;  // the dragged range, under the same rules as --range (color_scale.h)
        o.range = std::make_pair(double(lo), double(hi));
        o.log = scale.log;
        o.symmetric = renderer->surface().field_signed;
        try {
          scale = make_color_scale({}, o);
          auto_range = false;
        } catch (const std::invalid_argument&) {  // an empty range, or a log one not above 0: ignored
        }
      }
      settings.field_scale = scale;
    }
    int shadows = int(settings.shadows.mode);
    if (ImGui::Combo("shadows", &shadows, kShadowNames, 4)) settings.shadows.mode = ShadowMode(shadows);
    if (settings.shadows.mode == ShadowMode::Pcss)
      ImGui::SliderFloat("light size", &settings.shadows.light_size, 0.0f, 0.2f);
    ImGui::SliderFloat("light azimuth", &settings.light_azimuth_deg, -180.0f, 180.0f);
    ImGui::SliderFloat("light elevation", &settings.light_elevation_deg, 5.0f, 89.0f);
    ImGui::SliderFloat("light intensity", &settings.light_intensity, 0.0f, 10.0f);
    if (renderer->has_environment()) ImGui::SliderFloat("env rotation", &settings.env_rotation_deg, -180.0f, 180.0f);
    ImGui::SliderFloat("exposure", &settings.tone_map.exposure, 0.05f, 8.0f, "%.2f", ImGuiSliderFlags_Logarithmic);
    if (ImGui::Button("open (o)")) open_popup = true;
    ImGui::SameLine();
    if (ImGui::Button("screenshot (p)")) want_screenshot = true;
    if (!status.empty()) ImGui::TextWrapped("%s", status.c_str());
    ImGui::End();
    if (open_popup) ImGui::OpenPopup("open mesh"), open_popup = false;
    if (ImGui::BeginPopup("open mesh")) {
      // The field takes the keyboard as the popup opens: typed keys go to the path, not to the
      // viewer's shortcuts (on_key ignores keys while ImGui wants the keyboard).
      if (ImGui::IsWindowAppearing()) ImGui::SetKeyboardFocusHere();
      bool enter = ImGui::InputText("path", open_path, sizeof open_path, ImGuiInputTextFlags_EnterReturnsTrue);
      if (enter || ImGui::Button("open")) open(open_path), ImGui::CloseCurrentPopup();
      ImGui::EndPopup();
    }
  }
};

Viewer* g_viewer = nullptr;

void on_key(GLFWwindow*, int key, int, int action, int mods) {
  ++g_events;
  if (action == GLFW_RELEASE || ImGui::GetIO().WantCaptureKeyboard) return;
  g_viewer->key(key, mods & GLFW_MOD_SHIFT);
}
void on_drop(GLFWwindow*, int n, const char** paths) {
  ++g_events;
  if (n > 0) g_viewer->open(paths[0]);
}
void on_scroll(GLFWwindow*, double, double dy) {
  ++g_events;
  if (!ImGui::GetIO().WantCaptureMouse) g_viewer->camera.zoom(std::pow(0.9f, float(dy)));
}
void on_cursor(GLFWwindow* w, double x, double y) {
  ++g_events;
  Viewer& v = *g_viewer;
  double dx = x - v.last_x, dy = y - v.last_y;
  v.last_x = x, v.last_y = y;
  if (ImGui::GetIO().WantCaptureMouse) return;
  int width = 1, height = 1;
  glfwGetWindowSize(w, &width, &height);
  if (glfwGetMouseButton(w, GLFW_MOUSE_BUTTON_LEFT) == GLFW_PRESS)
    v.camera.orbit(float(-dx) * 0.4f, float(dy) * 0.4f);
  else if (glfwGetMouseButton(w, GLFW_MOUSE_BUTTON_RIGHT) == GLFW_PRESS ||
           glfwGetMouseButton(w, GLFW_MOUSE_BUTTON_MIDDLE) == GLFW_PRESS)
    v.camera.pan(float(dx) / float(height), float(dy) / float(height));
}
void on_any_event(GLFWwindow*, int, int, int) { ++g_events; }  // mouse buttons
void on_char(GLFWwindow*, unsigned) { ++g_events; }
void on_focus(GLFWwindow*, int) { ++g_events; }
void on_size(GLFWwindow*, int, int) { ++g_events; }
void on_refresh(GLFWwindow*) { ++g_events; }

// Scripted key names: one character a key; '+'/'-' level, letters as on the keyboard,
// upper case = with shift.
int key_for_char(char c, bool& shift) {
  shift = c >= 'A' && c <= 'Z';
  if (c == '+') return GLFW_KEY_EQUAL;
  if (c == '-') return GLFW_KEY_MINUS;
  char l = char(std::tolower(static_cast<unsigned char>(c)));
  if (l >= 'a' && l <= 'z') return GLFW_KEY_A + (l - 'a');
  return -1;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"subdiv-view: interactive viewer of a subdivision mesh"};
  app.footer(
      "Keys: + / - level up / down (0..6), c cage, w wireframe, g ground, s shadows (none, hard, pcf, pcss),\n"
      "  m shading (phong, curvature; env, mirror, prt with --env), f curvature field, l / L key light +-15 deg,\n"
      "  e / E environment +-15 deg, o open a mesh, a play / pause frames, j / k previous / next frame,\n"
      "  p screenshot, q or Esc quit.\n"
      "Mouse: left drag orbits, right or middle drag pans, wheel zooms; drop a file to open it.\n"
      "Headless: --keys \"+wq\" plays keys one a frame (a script without q ends 3 frames after its last key);\n"
      "  --quit-after N ends after N frames.");
  std::string input, env_path, keys, screenshot, size = "1024x768", frames_arg, range_arg;
  int frames = 0, level = 2, samples = RenderSettings{}.samples;
  bool stats = false;
  std::string shading;
  app.add_option("input", input, "Mesh to open (.obj, .off, .ply)");
  app.add_option("--env", env_path, "Environment map (.hdr)");
  app.add_option("--level", level, "Initial subdivision level, 0..6 as in the panel (default 2)")
      ->check(CLI::Range(0, 6));
  app.add_option("--shading", shading, "Initial shading (phong, curvature[:FIELD], env, mirror, prt)");
  std::string prt_basis = "sh:5", prt_transport = "shadowed";
  int prt_samples = 1024;
  app.add_option("--basis", prt_basis, "PRT basis sh:ORDER | haar:TERMS | lights:COUNT (default sh:5)");
  app.add_option("--transport", prt_transport, "PRT transport unshadowed | shadowed | interreflected");
  app.add_option("--prt-samples", prt_samples, "PRT directions a vertex integrates, 16..16777216 (default 1024)")
      ->check(CLI::Range(16, 1 << 24));
  app.add_option("--range", range_arg, "Curvature colour range MIN,MAX (default: robust auto range, as in render)");
  app.add_option("--size", size, "Window size WxH (default 1024x768)");
  app.add_option("--keys", keys, "Scripted keys, one a frame (e.g. \"+wcq\")");
  app.add_option("--frames", frames_arg,
                 "DIR: play the iterates of `subdiv optimize --frames DIR`; N: quit after N frames (as --quit-after)");
  app.add_option("--quit-after", frames, "Quit after N frames, 0..10^7 (0: run until closed)")
      ->check(CLI::Range(0, 10000000));
  app.add_option("--screenshot", screenshot, "Save the last frame to this PNG");
  app.add_option("--samples", samples,
                 "MSAA samples of a refined (still) frame, 1..32 (default 4; moving frames use 1)")
      ->check(CLI::Range(1, 32));
  app.add_flag("--stats", stats, "On exit, print how many frames rendered the scene at 1 sample, at full MSAA, or not");
  CLI11_PARSE(app, argc, argv);
  std::string frames_dir;
  if (!frames_arg.empty()) {
    char* end = nullptr;
    const long n = std::strtol(frames_arg.c_str(), &end, 10);
    if (end && *end == '\0' && end != frames_arg.c_str()) {
      if (n < 0 || n > 10000000) {
        std::cerr << "subdiv-view: --frames: a frame count must be in 0..10^7, got " << frames_arg << "\n";
        return 1;
      }
      frames = static_cast<int>(n);
    } else {
      frames_dir = frames_arg;
    }
  }
  if (shading.empty()) shading = frames_dir.empty() ? "phong" : "curvature";
  // A key script without a quit key ends by itself: its keys, two frames to settle, the last.
  if (!keys.empty() && frames == 0 && keys.find_first_of("qQ") == std::string::npos)
    frames = static_cast<int>(std::min<size_t>(keys.size(), 10000000 - 3)) + 3;
  if (!screenshot.empty()) {
    std::string ext = std::filesystem::path(screenshot).extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
    if (ext != ".png") {
      std::cerr << "subdiv-view: --screenshot: screenshots are PNG; '" << screenshot << "' does not end in .png\n";
      return 1;
    }
  }

  int width = 0, height = 0;
  char x = 0;
  if (std::sscanf(size.c_str(), "%d%c%d", &width, &x, &height) != 3 || width < 16 || height < 16) {
    std::cerr << "subdiv-view: --size: expected WxH, got '" << size << "'\n";
    return 1;
  }
  if (samples < 1) {
    std::cerr << "subdiv-view: --samples: expected N >= 1, got " << samples << "\n";
    return 1;
  }
  PrtSettings prt_settings;
  try {
    parse_prt_basis(prt_basis, prt_settings);
    prt_settings.transport = parse_prt_transport(prt_transport);
    prt_settings.samples = prt_samples;
    check_prt_settings(prt_settings);
  } catch (const std::exception& e) {
    std::cerr << "subdiv-view: --basis/--transport: " << e.what() << "\n";
    return 1;
  }
  ShadingChoice choice;
  try {
    choice = parse_shading(shading);
  } catch (const std::exception& e) {
    std::cerr << "subdiv-view: --shading: " << e.what() << "\n";
    return 1;
  }
  std::optional<ColorScale> explicit_scale;
  if (!range_arg.empty()) {
    try {
      explicit_scale = explicit_color_scale(range_arg, curvature_field_signed(choice.field), false);
    } catch (const std::invalid_argument& e) {
      std::cerr << "subdiv-view: --range: " << e.what() << "\n";
      return 1;
    }
  }
  try {
    GlWindow window(width, height, "subdiv-view");
    Renderer renderer;
    Viewer v;
    g_viewer = &v;
    v.renderer = &renderer;
    v.window = &window;
    v.level = level;
    v.field = choice.field;
    v.screenshot_path = screenshot;
    if (explicit_scale) v.settings.field_scale = explicit_scale, v.auto_range = false;
    v.settings.samples = samples;
    EnvMap env;  // kept: PRT relights from it
    if (!env_path.empty()) env = load_env_map(env_path), renderer.set_environment(env);
    v.prt = std::make_unique<subdiv::viewer::PrtMode>(prt_settings, !keys.empty() || frames > 0);
    v.prt->set_environment(env_path.empty() ? nullptr : &env);
    if (choice.shading == Shading::Prt && prt_settings.basis != PrtBasis::Lights && !renderer.has_environment()) {
      std::cerr << "subdiv-view: --shading prt with --basis " << prt_basis << " needs --env FILE.hdr\n";
      return 1;
    }
    if ((choice.shading == Shading::Env || choice.shading == Shading::Mirror) && !renderer.has_environment()) {
      std::cerr << "subdiv-view: --shading " << shading << " needs --env FILE.hdr\n";
      return 1;
    }
    v.set_shading(choice.shading);
    if (!frames_dir.empty()) {
      v.player.load(frames_dir);
      if (input.empty()) input = frames_dir + "/" + v.player.name();
    }
    if (!input.empty()) {
      v.open(input);
      if (!v.have_mesh) return 1;
      v.rebuild();  // the initial level is refused here, with the estimate, not shown as a blank frame
      if (v.geometry_failed) {
        std::cerr << "subdiv-view: " << v.status << "\n";
        return 1;
      }
      if (!v.player.empty()) {
        if (v.player.mesh().n_vertices() != v.mesh.n_vertices()) {
          std::cerr << "subdiv-view: --frames " << frames_dir << ": the frames do not match " << input << "\n";
          return 1;
        }
        v.show_frame();
        v.rebuild();
        v.auto_range = false;  // one colour range for the whole run (that of its first frame)
      }
    }
    glfwSetKeyCallback(window.handle(), on_key);
    glfwSetDropCallback(window.handle(), on_drop);
    glfwSetScrollCallback(window.handle(), on_scroll);
    glfwSetCursorPosCallback(window.handle(), on_cursor);
    glfwSetMouseButtonCallback(window.handle(), on_any_event);
    glfwSetCharCallback(window.handle(), on_char);
    glfwSetWindowFocusCallback(window.handle(), on_focus);
    glfwSetFramebufferSizeCallback(window.handle(), on_size);
    glfwSetWindowRefreshCallback(window.handle(), on_refresh);
    IMGUI_CHECKVERSION();
    ImGui::CreateContext();
    ImGui::GetIO().IniFilename = nullptr;                 // no imgui.ini next to the user's files
    ImGui_ImplGlfw_InitForOpenGL(window.handle(), true);  // chains to the callbacks above
    ImGui_ImplOpenGL3_Init("#version 450");

    size_t next_key = 0;
    int frame = 0;
    // Progressive anti-aliasing state: the key of the image in the renderer's target and
    // whether it was rendered with the full sample count.
    const bool scripted = !keys.empty() || frames > 0;
    SceneKey rendered;
    bool have_image = false, image_full = false;
    int n_interactive = 0, n_refined = 0, n_idle = 0;
    std::vector<double> ms_interactive, ms_refined, ms_idle;  // frame times, by kind (--stats)
    unsigned long events_before = g_events;
    int ui_frames_owed = 2;  // after input ImGui may need another frame or two to settle
    auto render_scene = [&](bool full) {
      RenderSettings s = v.settings;
      if (!full) s.samples = 1;
      renderer.render(v.camera, s);
      v.shown_kind = full ? FrameKind::Refined : FrameKind::Interactive;
      ++(full ? n_refined : n_interactive);
    };
    // A screenshot is always of a full-MSAA frame of the current state.
    auto save_screenshot = [&](const std::string& path, const SceneKey& key) {
      if (!have_image || !image_full || rendered != key)
        render_scene(true), rendered = key, have_image = image_full = true;
      write_png(renderer.read_image(), path);
    };
    while (!window.should_close()) {
      // Idle (the refined image is on screen, the panel has settled): sleep until an event
      // (or a timeout, for the panel's own animations). Scripted runs never block.
      bool still = v.last_kind == FrameKind::Idle || v.last_kind == FrameKind::None;  // None: nothing to draw
      if (still && ui_frames_owed == 0 && !scripted && !v.player.playing)
        glfwWaitEventsTimeout(0.5);
      else
        glfwPollEvents();
      auto t0 = std::chrono::steady_clock::now();
      static auto last_tick = t0;
      if (v.player.advance(std::chrono::duration<double>(t0 - last_tick).count())) v.show_frame();
      last_tick = t0;
      if (g_events != events_before)
        ui_frames_owed = 2, events_before = g_events;
      else
        ui_frames_owed = std::max(0, ui_frames_owed - 1);
      if (next_key < keys.size()) {
        bool shift = false;
        int k = key_for_char(keys[next_key++], shift);
        if (k >= 0) v.key(k, shift);
      }
      v.rebuild();
      int fw = 0, fh = 0;
      window.framebuffer_size(fw, fh);
      SceneKey key;
      if (fw > 0 && fh > 0 && v.have_mesh) {
        v.settings.width = fw, v.settings.height = fh;
        if (v.settings.shading == Shading::Prt) v.prt_version = v.prt->update(renderer, v.settings);
        key = v.scene_key(fw, fh);
        if (!have_image || key != rendered) {
          // Something changed: a quick one-sample frame (full quality if that is 1 anyway).
          render_scene(v.settings.samples <= 1);
          image_full = v.settings.samples <= 1;
          v.last_kind = v.shown_kind;
        } else if (!image_full) {
          // Nothing changed for a frame: refine once with the full MSAA count.
          render_scene(true);
          image_full = true;
          v.last_kind = FrameKind::Refined;
        } else {
          ++n_idle;
          v.last_kind = FrameKind::Idle;
        }
        rendered = key, have_image = true;
        renderer.blit_to(0, fw, fh);  // the back buffer is undefined after a swap: re-present
      } else {
        v.last_kind = FrameKind::None;
        glBindFramebuffer(GL_FRAMEBUFFER, 0);
        glClearColor(0.16f, 0.17f, 0.19f, 1.0f);
        glClear(GL_COLOR_BUFFER_BIT);
      }
      bool last = frames > 0 && frame + 1 >= frames;
      if ((v.want_screenshot || (last && !screenshot.empty())) && v.have_mesh && have_image) {
        std::string path = screenshot.empty() ? "subdiv-view.png" : screenshot;
        bool was_full = image_full && rendered == key;
        save_screenshot(path, key);
        if (!was_full) renderer.blit_to(0, fw, fh);
        v.status = "saved " + path;
        v.want_screenshot = false;
      }
      glBindFramebuffer(GL_FRAMEBUFFER, 0);
      glViewport(0, 0, fw, fh);
      ImGui_ImplOpenGL3_NewFrame();
      ImGui_ImplGlfw_NewFrame();
      ImGui::NewFrame();
      v.panel();
      ImGui::Render();
      ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
      window.swap_buffers();
      float ms = std::chrono::duration<float, std::milli>(std::chrono::steady_clock::now() - t0).count();
      v.frame_ms = ms;
      if (v.last_kind == FrameKind::Interactive || v.last_kind == FrameKind::Refined)
        v.scene_kind = v.shown_kind, v.scene_ms = ms;
      if (stats && v.last_kind != FrameKind::None)
        (v.last_kind == FrameKind::Interactive ? ms_interactive
         : v.last_kind == FrameKind::Refined   ? ms_refined
                                               : ms_idle)
            .push_back(ms);
      if (last) window.request_close();
      ++frame;
    }
    // Scripted runs that quit on a key also leave their screenshot.
    if (frames == 0 && !screenshot.empty() && v.have_mesh && have_image) {
      int fw = 0, fh = 0;
      window.framebuffer_size(fw, fh);
      save_screenshot(screenshot, fw > 0 && fh > 0 ? v.scene_key(fw, fh) : rendered);
    }
    if (stats && !v.player.empty())
      std::printf("subdiv-view run: showing frame %d of %d (%s)\n", v.player.current() + 1, v.player.size(),
                  v.player.name().c_str());
    if (stats)
      std::printf(
          "subdiv-view stats: frames %d, interactive (1x) renders %d, refined (%dx) renders %d, idle frames %d\n",
          frame, n_interactive, v.settings.samples, n_refined, n_idle);
    auto median = [](std::vector<double> ms) {
      if (ms.empty()) return 0.0;
      std::nth_element(ms.begin(), ms.begin() + std::ptrdiff_t(ms.size() / 2), ms.end());
      return ms[ms.size() / 2];
    };
    if (stats)
      std::printf(
          "subdiv-view timing: %zu triangles, median frame interactive %.2f ms, refined %.2f ms, idle %.2f ms\n",
          renderer.n_triangles(), median(ms_interactive), median(ms_refined), median(ms_idle));
    ImGui_ImplOpenGL3_Shutdown();
    ImGui_ImplGlfw_Shutdown();
    ImGui::DestroyContext();
  } catch (const GlContextError& e) {
    std::cerr << "subdiv-view: " << e.what() << "\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "subdiv-view: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
