// `subdiv-view IN`: interactive viewer. GLFW window + Dear ImGui panel over the same
// Renderer the headless CLI uses. Mouse: left drag orbits, right/middle drag pans, wheel
// zooms. Keys: + / - level, c cage, w wire, g ground, s shadows (none/hard/pcf/pcss),
// m shading, f curvature field, l / L light azimuth, e / E environment rotation, o open,
// p screenshot, q / Esc quit. Files dropped on the window are opened.
// For tests and scripts: --keys "..." feeds one key per frame, --frames N stops after N
// frames, --screenshot F.png saves the last frame (the image without the UI panel).
#include "mesh/mesh_io.h"
#include "render/env_map.h"
#include "render/gl_context.h"
#include "render/gl_window.h"
#include "render/renderer.h"
#include "render/scene_geometry.h"
#include "render/shading_choice.h"

#include <CLI/CLI.hpp>
#include <epoxy/gl.h>
#include <GLFW/glfw3.h>
#include <imgui.h>
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl3.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <memory>

namespace {

using namespace subdiv;
using namespace subdiv::render;

const char* kShadingNames[] = {"phong", "curvature", "env", "mirror"};
const char* kFieldNames[] = {"mean", "gaussian", "k1", "k2"};
const char* kShadowNames[] = {"none", "hard", "pcf", "pcss"};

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
  float frame_ms = 0.0f;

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

  void rebuild() {
    if (!have_mesh || !dirty_geometry) return;
    SceneOptions o;
    o.level = level;
    o.curvature = settings.shading == Shading::Curvature;
    o.field = field;
    try {
      SceneGeometry g = build_scene(mesh, o);
      renderer->set_surface(g.surface);
      renderer->set_cage(g.cage);
      renderer->set_wire(g.wire);
      settings.field_label = g.field_label;
      if (auto_range && o.curvature) settings.field_range = renderer->auto_field_range();
    } catch (const std::exception& e) {
      status = e.what();
      settings.shading = Shading::Phong;
    }
    if (!camera_framed) camera = Camera::framed(renderer->bounds()), camera_framed = true;
    dirty_geometry = false;
  }

  void key(int k, bool shift) {
    switch (k) {
      case GLFW_KEY_EQUAL: case GLFW_KEY_KP_ADD: level = std::min(level + 1, 6), dirty_geometry = true; break;
      case GLFW_KEY_MINUS: case GLFW_KEY_KP_SUBTRACT: level = std::max(level - 1, 0), dirty_geometry = true; break;
      case GLFW_KEY_C: settings.show_cage = !settings.show_cage; break;
      case GLFW_KEY_W: settings.show_wire = !settings.show_wire; break;
      case GLFW_KEY_G: settings.show_ground = !settings.show_ground; break;
      case GLFW_KEY_S: settings.shadows.mode = ShadowMode((int(settings.shadows.mode) + 1) % 4); break;
      case GLFW_KEY_M: {
        int n = renderer->has_environment() ? 4 : 2;
        set_shading(Shading((int(settings.shading) + 1) % n));
        break;
      }
      case GLFW_KEY_F: field = CurvatureField((int(field) + 1) % 4), dirty_geometry = true; break;
      case GLFW_KEY_L: settings.light_azimuth_deg += shift ? -15.0f : 15.0f; break;
      case GLFW_KEY_E: settings.env_rotation_deg += shift ? -15.0f : 15.0f; break;
      case GLFW_KEY_O: open_popup = true; break;
      case GLFW_KEY_P: want_screenshot = true; break;
      case GLFW_KEY_Q: case GLFW_KEY_ESCAPE: window->request_close(); break;
      default: break;
    }
  }

  void set_shading(Shading s) {
    bool was_curv = settings.shading == Shading::Curvature;
    settings.shading = s;
    settings.tone_map.curve = s == Shading::Curvature ? ToneMapCurve::Linear : ToneMapCurve::Filmic;
    if (was_curv != (s == Shading::Curvature)) dirty_geometry = true;
  }

  void panel() {
    ImGui::SetNextWindowPos(ImVec2(8, 8), ImGuiCond_FirstUseEver);
    ImGui::Begin("subdiv-view");
    ImGui::Text("%s", mesh_path.c_str());
    ImGui::Text("%.2f ms / frame (%.0f fps), %zu triangles", double(frame_ms), frame_ms > 0 ? 1000.0 / frame_ms : 0.0,
                renderer->n_triangles());
    if (ImGui::SliderInt("level", &level, 0, 6)) dirty_geometry = true;
    ImGui::Checkbox("cage", &settings.show_cage);
    ImGui::SameLine();
    ImGui::Checkbox("wire", &settings.show_wire);
    ImGui::SameLine();
    ImGui::Checkbox("ground", &settings.show_ground);
    int shading = int(settings.shading);
    if (ImGui::Combo("shading", &shading, kShadingNames, renderer->has_environment() ? 4 : 2)) set_shading(Shading(shading));
    if (settings.shading == Shading::Curvature) {
      int f = int(field);
      if (ImGui::Combo("field", &f, kFieldNames, 4)) field = CurvatureField(f), dirty_geometry = true;
      ImGui::Checkbox("auto range", &auto_range);
      if (auto_range) settings.field_range = renderer->auto_field_range();
      ImGui::DragFloatRange2("range", &settings.field_range.min, &settings.field_range.max, 0.01f);
    }
    int shadows = int(settings.shadows.mode);
    if (ImGui::Combo("shadows", &shadows, kShadowNames, 4)) settings.shadows.mode = ShadowMode(shadows);
    if (settings.shadows.mode == ShadowMode::Pcss) ImGui::SliderFloat("light size", &settings.shadows.light_size, 0.0f, 0.2f);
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
      bool enter = ImGui::InputText("path", open_path, sizeof open_path, ImGuiInputTextFlags_EnterReturnsTrue);
      if (enter || ImGui::Button("open")) open(open_path), ImGui::CloseCurrentPopup();
      ImGui::EndPopup();
    }
  }
};

Viewer* g_viewer = nullptr;

void on_key(GLFWwindow*, int key, int, int action, int mods) {
  if (action == GLFW_RELEASE || ImGui::GetIO().WantCaptureKeyboard) return;
  g_viewer->key(key, mods & GLFW_MOD_SHIFT);
}
void on_drop(GLFWwindow*, int n, const char** paths) {
  if (n > 0) g_viewer->open(paths[0]);
}
void on_scroll(GLFWwindow*, double, double dy) {
  if (!ImGui::GetIO().WantCaptureMouse) g_viewer->camera.zoom(std::pow(0.9f, float(dy)));
}
void on_cursor(GLFWwindow* w, double x, double y) {
  Viewer& v = *g_viewer;
  double dx = x - v.last_x, dy = y - v.last_y;
  v.last_x = x, v.last_y = y;
  if (ImGui::GetIO().WantCaptureMouse) return;
  int width = 1, height = 1;
  glfwGetWindowSize(w, &width, &height);
  if (glfwGetMouseButton(w, GLFW_MOUSE_BUTTON_LEFT) == GLFW_PRESS) v.camera.orbit(float(-dx) * 0.4f, float(dy) * 0.4f);
  else if (glfwGetMouseButton(w, GLFW_MOUSE_BUTTON_RIGHT) == GLFW_PRESS ||
           glfwGetMouseButton(w, GLFW_MOUSE_BUTTON_MIDDLE) == GLFW_PRESS)
    v.camera.pan(float(dx) / float(height), float(dy) / float(height));
}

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
  std::string input, env_path, keys, screenshot, size = "1024x768";
  int frames = 0, level = 2;
  std::string shading = "phong";
  app.add_option("input", input, "Mesh to open (.obj, .off)");
  app.add_option("--env", env_path, "Environment map (.hdr)");
  app.add_option("--level", level, "Initial subdivision level (default 2)");
  app.add_option("--shading", shading, "Initial shading (phong, curvature[:FIELD], env, mirror)");
  app.add_option("--size", size, "Window size WxH (default 1024x768)");
  app.add_option("--keys", keys, "Scripted keys, one a frame (e.g. \"+wcq\")");
  app.add_option("--frames", frames, "Quit after N frames (0: run until closed)");
  app.add_option("--screenshot", screenshot, "Save the last frame to this PNG");
  CLI11_PARSE(app, argc, argv);

  int width = 0, height = 0;
  char x = 0;
  if (std::sscanf(size.c_str(), "%d%c%d", &width, &x, &height) != 3 || width < 16 || height < 16) {
    std::cerr << "subdiv-view: --size: expected WxH, got '" << size << "'\n";
    return 1;
  }
  ShadingChoice choice;
  try {
    choice = parse_shading(shading);
  } catch (const std::exception& e) {
    std::cerr << "subdiv-view: --shading: " << e.what() << "\n";
    return 1;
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
    if (!env_path.empty()) renderer.set_environment(load_env_map(env_path));
    if ((choice.shading == Shading::Env || choice.shading == Shading::Mirror) && !renderer.has_environment()) {
      std::cerr << "subdiv-view: --shading " << shading << " needs --env FILE.hdr\n";
      return 1;
    }
    v.set_shading(choice.shading);
    if (!input.empty()) {
      v.open(input);
      if (!v.have_mesh) return 1;
    }
    glfwSetKeyCallback(window.handle(), on_key);
    glfwSetDropCallback(window.handle(), on_drop);
    glfwSetScrollCallback(window.handle(), on_scroll);
    glfwSetCursorPosCallback(window.handle(), on_cursor);
    IMGUI_CHECKVERSION();
    ImGui::CreateContext();
    ImGui::GetIO().IniFilename = nullptr;  // no imgui.ini next to the user's files
    ImGui_ImplGlfw_InitForOpenGL(window.handle(), true);  // chains to the callbacks above
    ImGui_ImplOpenGL3_Init("#version 450");

    size_t next_key = 0;
    int frame = 0;
    while (!window.should_close()) {
      auto t0 = std::chrono::steady_clock::now();
      glfwPollEvents();
      if (next_key < keys.size()) {
        bool shift = false;
        int k = key_for_char(keys[next_key++], shift);
        if (k >= 0) v.key(k, shift);
      }
      v.rebuild();
      int fw = 0, fh = 0;
      window.framebuffer_size(fw, fh);
      if (fw > 0 && fh > 0 && v.have_mesh) {
        v.settings.width = fw, v.settings.height = fh;
        renderer.render(v.camera, v.settings);
        renderer.blit_to(0, fw, fh);
      } else {
        glBindFramebuffer(GL_FRAMEBUFFER, 0);
        glClearColor(0.16f, 0.17f, 0.19f, 1.0f);
        glClear(GL_COLOR_BUFFER_BIT);
      }
      bool last = frames > 0 && frame + 1 >= frames;
      if ((v.want_screenshot || (last && !screenshot.empty())) && v.have_mesh) {
        std::string path = screenshot.empty() ? "subdiv-view.png" : screenshot;
        write_png(renderer.read_image(), path);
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
      v.frame_ms = std::chrono::duration<float, std::milli>(std::chrono::steady_clock::now() - t0).count();
      if (last) window.request_close();
      ++frame;
    }
    // Scripted runs that quit on a key also leave their screenshot.
    if (frames == 0 && !screenshot.empty() && v.have_mesh) write_png(renderer.read_image(), screenshot);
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
