// viewer: the state of `subdiv-view` and what changes it (keys, picks, the panel). The frame
// loop (frame_loop.cpp) decides when the scene is rendered; the panel (viewer_panel.cpp) draws
// the ImGui widgets; input (viewer_input.cpp) turns GLFW callbacks and scripted tokens into
// calls here.
#pragma once

#include "apps/viewer/frame_player.h"
#include "apps/viewer/prt_mode.h"
#include "mesh/mesh.h"
#include "mesh/topology_stats.h"
#include "render/core/field_histogram.h"
#include "render/core/model_frame.h"
#include "render/core/surface_pick.h"
#include "render/gl/gl_window.h"
#include "render/gl/renderer.h"
#include "subdiv/tessellate/curvature_field.h"

#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace subdiv::viewer {

//! The full-MSAA refine starts only after this long without a change of the picture (or a
//! mouse button held over the view): a slow drag stays at one sample a pixel.
inline constexpr double kRefineIdleSeconds = 0.15;
//! Scripted runs (--keys, --quit-after) never wait: each frame counts as this long, so the idle
//! delay is kRefineIdleSeconds / kScriptedFrameSeconds = 3 still frames.
inline constexpr double kScriptedFrameSeconds = 0.05;
//! The panel's initial width (window pixels); it is docked at the left edge, full height.
inline constexpr float kPanelWidth = 330.0f;

//! What kind of work a frame did for the scene image.
enum class FrameKind { None, Interactive, Refined, Waiting, Idle };

//! Everything the scene image depends on (the UI panel aside); two equal keys give the same
//! picture, so a frame whose key equals the last rendered one need not render.
struct SceneKey {
  std::vector<float> numbers;
  std::string text;
  bool operator==(const SceneKey& o) const { return numbers == o.numbers && text == o.text; }
  bool operator!=(const SceneKey& o) const { return !(*this == o); }
};

//! A screenshot to take at the end of this frame.
struct ScreenshotRequest {
  std::string path;
  int width = 0, height = 0;  // 0: the window's framebuffer size
  bool with_ui = false;       // composite the ImGui panel (at its on-screen size, top left)
};

struct Viewer {
  // The model.
  std::string mesh_path, status;
  Mesh mesh;
  bool have_mesh = false;
  TopologyStats topology;                    // of the control mesh (mesh/topology_stats.h)
  render::UpAxis up = render::UpAxis::Auto;  // --up
  render::ModelFrame model;                  // the frame `mesh` was rotated by (model_frame.h)
  int level = 2;
  CurvatureField field = CurvatureField::Mean;
  bool dirty_geometry = true, geometry_failed = false;
  unsigned geometry_version = 0;  // bumped by every rebuild that replaced the geometry

  // Drawing.
  render::Renderer* renderer = nullptr;
  render::GlWindow* window = nullptr;
  render::Camera camera;
  bool camera_framed = false;
  render::RenderSettings settings;
  bool auto_range = true;
  // Playing a run's frames: the automatic range is the union of every frame's own (its
  // [P, 100 - P] percentiles by area), so no frame saturates, unless range_per_frame; the legend
  // says which. Cached per field, scale and percentile (run_scale_key).
  bool range_per_frame = false;
  std::optional<render::ColorScale> run_scale;
  std::vector<float> run_scale_key;
  render::ColorScale run_color_scale();
  // The window title: the file shown (the current frame's while playing).
  void update_title();

  // Colour legend: the scale follows the map's kind (diverging: centred at zero), the histogram
  // the scale (cached per geometry and scale).
  render::FieldHistogram histogram;
  std::vector<float> histogram_key;
  std::vector<float> scale_key;

  // Picking (lazy: the picker is built on the first pick of each mesh).
  std::unique_ptr<render::SurfacePicker> picker;
  std::optional<render::SurfacePick> picked;
  bool marks_dirty = true;
  unsigned marks_version = 0;
  bool print_picks = true;  // one line on stdout per pick

  // Panel and popups.
  float panel_width = kPanelWidth;  // window pixels, as the user left it
  bool panel_collapsed = false, toggle_panel = false;
  float panel_x1 = 0, panel_y1 = 0;  // the panel's bottom-right corner (window pixels)
  bool open_popup = false, screenshot_popup = false, help_open = false;
  bool text_popup_visible = false;  // a popup with a text field is up: shortcuts are off
  bool close_text_popups = false;   // Esc while one is up
  char open_path[1024] = "";
  char shot_path[1024] = "";
  int shot_size[2] = {0, 0};
  bool shot_with_ui = false;
  std::string shot_error;
  std::optional<ScreenshotRequest> screenshot;

  // Fairing runs and PRT.
  FramePlayer player;            // iterates of a fairing run (--frames DIR)
  std::unique_ptr<PrtMode> prt;  // PRT shading (prt_mode.h)
  unsigned prt_version = 0;      // changes with every relit upload

  // The frame loop's bookkeeping (progressive anti-aliasing), shown in the panel.
  FrameKind last_kind = FrameKind::None;   // what the last frame did
  FrameKind shown_kind = FrameKind::None;  // how the image on screen was rendered
  FrameKind scene_kind = FrameKind::None;  // the last completed frame that rendered the scene
  float scene_ms = 0.0f, frame_ms = 0.0f;
  double waiting_for_s = 0.0;  // Waiting: how long the picture has been still

  // viewer.cpp
  void open(const std::string& path);
  void show_frame();
  void rebuild();
  void frame_view(bool reset);
  void key(int key, bool shift);
  void set_shading(render::Shading s);
  //! The key of the image `s` (its size and view inset included) would show.
  SceneKey scene_key(const render::RenderSettings& s) const;
  //! Pixels the 3D view leaves free at the left for the panel, in a frame fw pixels wide
  //! (0 when the panel is collapsed or the rest would be too narrow to be worth it).
  int view_left_px(int fw) const;
  //! Picks the limit surface at framebuffer point (x, y) (continuous, top-left origin) as drawn
  //! with `s`; clears the pick on a miss. Returns whether it hit.
  bool pick_at(double x, double y, const render::RenderSettings& s);
  void clear_pick();
  //! Before a frame: the colour scale (auto range), the marks (tags, pick) and the histogram.
  void update_derived();
  //! The next subdiv-view-NNN.png in the current folder that does not exist yet.
  static std::string next_screenshot_name();

  // viewer_panel.cpp
  void panel();

 private:
  void panel_view_section();
  void panel_color_section();
  void panel_light_section();
  void panel_statistics_section();
  void panel_pick_section();
  void popups();
  void open_popup_window();
  void screenshot_popup_window();
  void update_color_scale();
  void update_marks();
};

}  // namespace subdiv::viewer
