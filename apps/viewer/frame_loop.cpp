// epoxy before anything that includes GL/gl.h (GLFW).
#include <epoxy/gl.h>

#include "apps/viewer/frame_loop.h"

#include "apps/viewer/screenshot.h"
#include "apps/viewer/viewer_input.h"

#include <GLFW/glfw3.h>
#include <imgui.h>
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl3.h>

#include <algorithm>
#include <chrono>
#include <cstdio>

namespace subdiv::viewer {

using namespace subdiv::render;

namespace {

class FrameLoop {
 public:
  FrameLoop(Viewer& v, const LoopOptions& o) : v_(v), o_(o), start_(std::chrono::steady_clock::now()) {}
  void run();

 private:
  void wait_for_input();
  void scene_frame(int fw, int fh);
  void ui_frame();
  void render_scene(const RenderSettings& s, bool full);
  void take_screenshot(const ScreenshotRequest& r, bool restore);
  void print_stats() const;
  double now() const {
    return o_.scripted ? frame_ * kScriptedFrameSeconds
                       : std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }

  Viewer& v_;
  const LoopOptions& o_;
  std::chrono::steady_clock::time_point start_;
  int frame_ = 0;
  size_t next_token_ = 0;
  // The image in the renderer's target: its key and whether it has the full sample count.
  SceneKey rendered_, on_screen_;
  bool have_image_ = false, image_full_ = false;
  double last_change_ = 0;  // when the picture last changed (seconds, simulated when scripted)
  unsigned long events_before_ = 0;
  int ui_frames_owed_ = 2;  // after input ImGui may need another frame or two to settle
  int n_interactive_ = 0, n_refined_ = 0, n_idle_ = 0, n_waiting_ = 0;
  std::vector<double> ms_interactive_, ms_refined_, ms_idle_;  // frame times, by kind (--stats)
};

void FrameLoop::wait_for_input() {
  const FrameKind k = v_.last_kind;
  const bool may_sleep = !o_.scripted && !v_.player.playing && ui_frames_owed_ == 0;
  if (may_sleep && k == FrameKind::Waiting)
    glfwWaitEventsTimeout(std::max(1e-3, kRefineIdleSeconds - v_.waiting_for_s));
  else if (may_sleep && (k == FrameKind::Idle || k == FrameKind::None))
    glfwWaitEventsTimeout(0.5);  // the panel's own animations
  else
    glfwPollEvents();
}

void FrameLoop::render_scene(const RenderSettings& s, bool full) {
  RenderSettings r = s;
  if (!full) r.samples = 1;
  v_.renderer->render(v_.camera, r);
  v_.shown_kind = full ? FrameKind::Refined : FrameKind::Interactive;
  ++(full ? n_refined_ : n_interactive_);
}

void FrameLoop::scene_frame(int fw, int fh) {
  RenderSettings& s = v_.settings;
  s.width = fw, s.height = fh, s.view_left_px = v_.view_left_px(fw);
  if (s.shading == Shading::Prt) {
    v_.prt_version = v_.prt->update(*v_.renderer, s);
    s.prt_irradiance_up = v_.prt->lights_irradiance_up();  // the lights light the ground, as in `render`
  }
  v_.update_derived();
  const SceneKey key = v_.scene_key(s);
  const double t = now();
  if (!have_image_ || key != rendered_) {
    // Something changed: a quick one-sample frame (full quality if that is 1 anyway).
    render_scene(s, s.samples <= 1);
    image_full_ = s.samples <= 1;
    v_.last_kind = v_.shown_kind;
    last_change_ = t;
  } else if (!image_full_) {
    if (!o_.scripted && mouse_drag_in_progress()) last_change_ = t;  // a paused drag goes on
    v_.waiting_for_s = t - last_change_;
    if (v_.waiting_for_s + 1e-9 >= kRefineIdleSeconds) {
      render_scene(s, true);  // still long enough: refine once with the full MSAA count
      image_full_ = true;
      v_.last_kind = FrameKind::Refined;
    } else {
      ++n_waiting_;
      v_.last_kind = FrameKind::Waiting;
    }
  } else {
    ++n_idle_;
    v_.last_kind = FrameKind::Idle;
  }
  rendered_ = on_screen_ = key, have_image_ = true;
  v_.renderer->blit_to(0, fw, fh);  // the back buffer is undefined after a swap: re-present
}

void FrameLoop::ui_frame() {
  ImGui_ImplOpenGL3_NewFrame();
  ImGui_ImplGlfw_NewFrame();
  ImGui::NewFrame();
  v_.panel();
  ImGui::Render();
  ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
}

// A screenshot is always of a full-MSAA render of the current state, at its own size; without
// the panel the view fills the whole image. `restore`: render the on-screen image again after.
void FrameLoop::take_screenshot(const ScreenshotRequest& r, bool restore) {
  RenderSettings s = v_.settings;
  s.width = r.width > 0 ? r.width : s.width, s.height = r.height > 0 ? r.height : s.height;
  s.view_left_px = r.with_ui ? v_.view_left_px(s.width) : 0;
  const SceneKey key = v_.scene_key(s);
  if (!have_image_ || !image_full_ || rendered_ != key) render_scene(s, true), rendered_ = key;
  have_image_ = image_full_ = true;
  try {
    const Image img =
        r.with_ui ? compose_with_ui(*v_.renderer, s.width, s.height, ImGui::GetDrawData()) : v_.renderer->read_image();
    write_png(img, r.path);
    v_.status = "saved " + r.path + " (" + std::to_string(s.width) + "x" + std::to_string(s.height) + ")";
    std::printf("subdiv-view: saved %s (%dx%d%s)\n", r.path.c_str(), s.width, s.height,
                r.with_ui ? ", with the panel" : "");
  } catch (const std::exception& e) {
    v_.status = e.what();
    std::fprintf(stderr, "subdiv-view: %s\n", e.what());
  }
  std::fflush(stdout);
  if (restore && rendered_ != on_screen_) render_scene(v_.settings, true), rendered_ = on_screen_;
}

void FrameLoop::print_stats() const {
  std::printf(
      "subdiv-view stats: frames %d, interactive (1x) renders %d, refined (%dx) renders %d, idle frames %d, "
      "waiting frames %d\n",
      frame_, n_interactive_, v_.settings.samples, n_refined_, n_idle_, n_waiting_);
  auto median = [](std::vector<double> ms) {
    if (ms.empty()) return 0.0;
    std::nth_element(ms.begin(), ms.begin() + std::ptrdiff_t(ms.size() / 2), ms.end());
    return ms[ms.size() / 2];
  };
  std::printf("subdiv-view timing: %zu triangles, median frame interactive %.2f ms, refined %.2f ms, idle %.2f ms\n",
              v_.renderer->n_triangles(), median(ms_interactive_), median(ms_refined_), median(ms_idle_));
}

void FrameLoop::run() {
  GlWindow& window = *v_.window;
  events_before_ = input_event_count();
  auto last_tick = std::chrono::steady_clock::now();
  while (!window.should_close()) {
    wait_for_input();
    const auto t0 = std::chrono::steady_clock::now();
    if (v_.player.advance(std::chrono::duration<double>(t0 - last_tick).count())) v_.show_frame();
    last_tick = t0;
    if (input_event_count() != events_before_)
      ui_frames_owed_ = 2, events_before_ = input_event_count();
    else
      ui_frames_owed_ = std::max(0, ui_frames_owed_ - 1);
    int fw = 0, fh = 0;
    window.framebuffer_size(fw, fh);
    RenderSettings& s = v_.settings;  // this frame's size: what a scripted click picks in
    if (fw > 0 && fh > 0) s.width = fw, s.height = fh, s.view_left_px = v_.view_left_px(fw);
    if (next_token_ < o_.script.size()) deliver_script_token(v_, window.handle(), o_.script[next_token_++]);
    v_.rebuild();
    if (fw > 0 && fh > 0 && v_.have_mesh) {
      scene_frame(fw, fh);
    } else {
      v_.last_kind = FrameKind::None;
      glBindFramebuffer(GL_FRAMEBUFFER, 0);
      glClearColor(0.16f, 0.17f, 0.19f, 1.0f);
      glClear(GL_COLOR_BUFFER_BIT);
    }
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    glViewport(0, 0, fw, fh);
    ui_frame();
    const bool last = o_.frames > 0 && frame_ + 1 >= o_.frames;
    if (v_.screenshot && v_.have_mesh && have_image_) take_screenshot(*v_.screenshot, !last);
    v_.screenshot.reset();
    window.swap_buffers();
    const float ms = std::chrono::duration<float, std::milli>(std::chrono::steady_clock::now() - t0).count();
    v_.frame_ms = ms;
    const FrameKind k = v_.last_kind;
    if (k == FrameKind::Interactive || k == FrameKind::Refined) v_.scene_kind = v_.shown_kind, v_.scene_ms = ms;
    if (o_.stats && k != FrameKind::None)
      (k == FrameKind::Interactive ? ms_interactive_ : k == FrameKind::Refined ? ms_refined_ : ms_idle_).push_back(ms);
    if (last) window.request_close();
    ++frame_;
  }
  // The run's screenshot (--screenshot), also when a scripted key quit: the last frame's panel.
  if (o_.final_screenshot && v_.have_mesh && have_image_) take_screenshot(*o_.final_screenshot, false);
  if (o_.stats && !v_.player.empty()) {
    std::printf("subdiv-view run: showing frame %d of %d (%s)\n", v_.player.current() + 1, v_.player.size(),
                v_.player.name().c_str());
    if (v_.settings.shading == Shading::Curvature && v_.settings.field_scale)
      std::printf("subdiv-view run: colour range [%.6g, %.6g] (%s)\n", v_.settings.field_scale->lo,
                  v_.settings.field_scale->hi,
                  !v_.auto_range ? "fixed" : v_.range_per_frame ? "this frame" : "all frames");
  }
  if (o_.stats) print_stats();
}

}  // namespace

void run_frame_loop(Viewer& v, const LoopOptions& o) { FrameLoop(v, o).run(); }

}  // namespace subdiv::viewer
