#include "apps/viewer/viewer_input.h"

#include <imgui.h>
#include <backends/imgui_impl_glfw.h>

#include <cmath>
#include <cstdio>

namespace subdiv::viewer {

namespace {

Viewer* g_viewer = nullptr;
unsigned long g_events = 0;
// The mouse: where the left button went down, whether over the view, how far it travelled.
struct MouseState {
  double last_x = 0, last_y = 0, press_x = 0, press_y = 0;
  bool left_in_view = false, drag_in_view = false;
  double travel = 0;
} g_mouse;
constexpr double kClickPixels = 4.0;  // a press and release closer than this is a click
int g_pending_release = -1, g_pending_mods = 0;

bool keyboard_taken(const Viewer& v) {
  const ImGuiIO& io = ImGui::GetIO();
  return v.text_popup_visible || io.WantCaptureKeyboard || io.WantTextInput;
}

void on_key(GLFWwindow*, int key, int, int action, int mods) {
  ++g_events;
  if (action == GLFW_RELEASE) return;
  Viewer& v = *g_viewer;
  if (keyboard_taken(v)) {
    if (key == GLFW_KEY_ESCAPE && v.text_popup_visible) v.close_text_popups = true;  // Esc: leave the popup
    return;
  }
  v.key(key, mods & GLFW_MOD_SHIFT);
}

void on_drop(GLFWwindow*, int n, const char** paths) {
  ++g_events;
  if (n > 0) g_viewer->open(paths[0]);
}

void on_scroll(GLFWwindow*, double, double dy) {
  ++g_events;
  if (!ImGui::GetIO().WantCaptureMouse) g_viewer->camera.zoom(std::pow(0.9f, float(dy)));
}

// Framebuffer pixels per window pixel (HiDPI).
void framebuffer_scale(GLFWwindow* w, double& sx, double& sy) {
  int ww = 1, wh = 1, fw = 1, fh = 1;
  glfwGetWindowSize(w, &ww, &wh);
  glfwGetFramebufferSize(w, &fw, &fh);
  sx = ww > 0 ? double(fw) / ww : 1.0, sy = wh > 0 ? double(fh) / wh : 1.0;
}

void on_cursor(GLFWwindow* w, double x, double y) {
  ++g_events;
  Viewer& v = *g_viewer;
  const double dx = x - g_mouse.last_x, dy = y - g_mouse.last_y;
  g_mouse.last_x = x, g_mouse.last_y = y;
  if (g_mouse.left_in_view)
    g_mouse.travel = std::max(g_mouse.travel, std::hypot(x - g_mouse.press_x, y - g_mouse.press_y));
  if (!g_mouse.drag_in_view) return;  // a drag that began on the panel belongs to the panel
  int width = 1, height = 1;
  glfwGetWindowSize(w, &width, &height);
  if (glfwGetMouseButton(w, GLFW_MOUSE_BUTTON_LEFT) == GLFW_PRESS)
    v.camera.orbit(float(-dx) * 0.4f, float(dy) * 0.4f);
  else if (glfwGetMouseButton(w, GLFW_MOUSE_BUTTON_RIGHT) == GLFW_PRESS ||
           glfwGetMouseButton(w, GLFW_MOUSE_BUTTON_MIDDLE) == GLFW_PRESS)
    v.camera.pan(float(dx) / float(height), float(dy) / float(height));
}

void on_mouse_button(GLFWwindow* w, int button, int action, int) {
  ++g_events;
  const bool over_ui = ImGui::GetIO().WantCaptureMouse;
  double x = 0, y = 0;
  glfwGetCursorPos(w, &x, &y);
  if (action == GLFW_PRESS) {
    g_mouse.drag_in_view = !over_ui;
    if (button == GLFW_MOUSE_BUTTON_LEFT)
      g_mouse.left_in_view = !over_ui, g_mouse.press_x = x, g_mouse.press_y = y, g_mouse.travel = 0;
    return;
  }
  const bool any_held = glfwGetMouseButton(w, GLFW_MOUSE_BUTTON_LEFT) == GLFW_PRESS ||
                        glfwGetMouseButton(w, GLFW_MOUSE_BUTTON_RIGHT) == GLFW_PRESS ||
                        glfwGetMouseButton(w, GLFW_MOUSE_BUTTON_MIDDLE) == GLFW_PRESS;
  if (!any_held) g_mouse.drag_in_view = false;
  if (button != GLFW_MOUSE_BUTTON_LEFT || !g_mouse.left_in_view) return;
  g_mouse.left_in_view = false;
  if (g_mouse.travel >= kClickPixels) return;  // that was a drag
  double sx = 1, sy = 1;
  framebuffer_scale(w, sx, sy);
  g_viewer->pick_at(x * sx, y * sy, g_viewer->settings);
}

void on_any_char(GLFWwindow*, unsigned) { ++g_events; }
void on_focus(GLFWwindow*, int) { ++g_events; }
void on_size(GLFWwindow*, int, int) { ++g_events; }
void on_refresh(GLFWwindow*) { ++g_events; }

}  // namespace

void install_input_callbacks(Viewer& v, GLFWwindow* window) {
  g_viewer = &v;
  glfwSetKeyCallback(window, on_key);
  glfwSetDropCallback(window, on_drop);
  glfwSetScrollCallback(window, on_scroll);
  glfwSetCursorPosCallback(window, on_cursor);
  glfwSetMouseButtonCallback(window, on_mouse_button);
  glfwSetCharCallback(window, on_any_char);
  glfwSetWindowFocusCallback(window, on_focus);
  glfwSetFramebufferSizeCallback(window, on_size);
  glfwSetWindowRefreshCallback(window, on_refresh);
}

unsigned long input_event_count() { return g_events; }

bool mouse_drag_in_progress() { return g_mouse.drag_in_view; }

void deliver_script_token(Viewer& v, GLFWwindow* window, const ScriptToken& t) {
  if (g_pending_release >= 0) {  // ImGui 1.86 reads key state per frame: release a frame later
    ImGui_ImplGlfw_KeyCallback(window, g_pending_release, 0, GLFW_RELEASE, g_pending_mods);
    g_pending_release = -1;
  }
  switch (t.kind) {
    case ScriptToken::Kind::Key: {
      const int mods = t.shift ? GLFW_MOD_SHIFT : 0;
      ImGui_ImplGlfw_KeyCallback(window, t.key, 0, GLFW_PRESS, mods);  // chains to on_key
      if (t.character) ImGui_ImplGlfw_CharCallback(window, t.character);
      g_pending_release = t.key, g_pending_mods = mods;
      break;
    }
    case ScriptToken::Kind::Text:
      for (unsigned char c : t.text) ImGui_ImplGlfw_CharCallback(window, c);
      break;
    case ScriptToken::Kind::Click: {
      ++g_events;
      // The click lands on the panel when it lies inside it (framebuffer pixels -> window pixels).
      double sx = 1, sy = 1;
      framebuffer_scale(window, sx, sy);
      const double x = (t.x + 0.5) / sx, y = (t.y + 0.5) / sy;
      if (x < v.panel_x1 && y < v.panel_y1) {
        std::printf("subdiv-view pick: %g,%g is on the panel\n", t.x, t.y);
        std::fflush(stdout);
      } else {
        v.pick_at(t.x + 0.5, t.y + 0.5, v.settings);
      }
      break;
    }
    case ScriptToken::Kind::Nothing:
      break;
  }
}

}  // namespace subdiv::viewer
