// The viewer's ImGui panel: docked at the left edge, full height, resizable and collapsible
// (title bar or Tab); the 3D view is framed in what it leaves free (Viewer::view_left_px). Its
// sections: view, shading with the colour legend and histogram, lighting, control-mesh
// statistics, the pick; then the open and screenshot popups, whose text fields take the
// keyboard (shortcuts are off while they are up).
#include "apps/viewer/key_help.h"
#include "apps/viewer/screenshot.h"
#include "apps/viewer/viewer.h"

#include <imgui.h>

#include <algorithm>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

namespace subdiv::viewer {

using namespace subdiv::render;

namespace {

const char* kShadingNames[] = {"phong", "curvature", "env", "mirror", "prt"};
const char* kShadowNames[] = {"none", "hard", "pcf", "pcss"};
constexpr int kFieldCount = int(sizeof(kCurvatureFields) / sizeof(kCurvatureFields[0]));
// The colour-map choice: auto (diverging for signed fields, sequential for magnitudes) or one map.
const char* kMapNames[] = {"auto", "coolwarm (diverging, 0 at the centre)", "viridis (sequential)",
                           "magma (sequential)"};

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

ImU32 map_color(ColorMap map, double t) {
  const auto c = color_map_color(map, t);
  return ImGui::ColorConvertFloat4ToU32(ImVec4(c[0], c[1], c[2], 1.0f));
}

// The colour ramp of the legend, the histogram of the field right under it (same width: bin i
// lies under the colours of scale positions [i / n, (i + 1) / n)), and the range's ends.
void legend_with_histogram(ColorMap map, const ColorScale& scale, const FieldHistogram& h) {
  const float w = ImGui::GetContentRegionAvail().x, ramp_h = 14.0f;
  const ImVec2 p = ImGui::GetCursorScreenPos();
  ImDrawList* dl = ImGui::GetWindowDrawList();
  constexpr int kSteps = 64;
  for (int i = 0; i < kSteps; ++i) {
    const float x0 = p.x + w * float(i) / kSteps, x1 = p.x + w * float(i + 1) / kSteps;
    dl->AddRectFilled(ImVec2(x0, p.y), ImVec2(x1 + 1.0f, p.y + ramp_h), map_color(map, (i + 0.5) / kSteps));
  }
  ImGui::Dummy(ImVec2(w, ramp_h));
  if (!h.counts.empty())
    ImGui::PlotHistogram("##histogram", h.counts.data(), int(h.counts.size()), 0, nullptr, 0.0f,
                         std::max(h.max_count, 1.0f), ImVec2(w, 56.0f));
  ImGui::Text("%.4g", scale.lo);
  if (scale.lo < 0 && scale.hi > 0) {
    const float zero_x = w * float(scale_to_unit(scale, 0.0));
    ImGui::SameLine(std::max(0.0f, zero_x - 4.0f) + ImGui::GetStyle().WindowPadding.x);
    ImGui::TextUnformatted("0");
  }
  char hi[32];
  std::snprintf(hi, sizeof hi, "%.4g", scale.hi);
  ImGui::SameLine(ImGui::GetStyle().WindowPadding.x + w - ImGui::CalcTextSize(hi).x);
  ImGui::TextUnformatted(hi);
  const double n = double(std::max<size_t>(h.total, 1));
  ImGui::PushStyleColor(ImGuiCol_Text, ImGui::GetStyleColorVec4(ImGuiCol_TextDisabled));
  ImGui::TextWrapped("%zu vertices: %.1f%% below, %.1f%% above the range, %zu undefined", h.total,
                     100.0 * double(h.below) / n, 100.0 * double(h.above) / n, h.undefined);
  ImGui::PopStyleColor();
}

// A text field that has the keyboard from the frame its popup appears. ImGui activates it a frame
// later and ignores the characters of its activation frame (then selects its text); characters
// typed before it is ready are held back and handed to it, in order, in its first active frame.
// The appearing frame's characters are those of the key that opened the popup: dropped.
bool focused_text_field(const char* label, char* buf, size_t size) {
  static std::map<std::string, std::vector<ImWchar>> held;  // per field label
  std::vector<ImWchar>& pending = held[label];
  ImGuiIO& io = ImGui::GetIO();
  const bool appearing = ImGui::IsWindowAppearing();
  if (appearing) ImGui::SetKeyboardFocusHere(), pending.clear();
  if (!pending.empty()) {
    ImVector<ImWchar> queue;
    for (ImWchar c : pending) queue.push_back(c);
    for (ImWchar c : io.InputQueueCharacters) queue.push_back(c);
    io.InputQueueCharacters.swap(queue);
  }
  const std::vector<ImWchar> queued(io.InputQueueCharacters.begin(), io.InputQueueCharacters.end());
  const bool enter = ImGui::InputText(label, buf, size, ImGuiInputTextFlags_EnterReturnsTrue);
  pending.clear();
  if (!appearing && (!ImGui::IsItemActive() || ImGui::IsItemActivated())) pending = queued;  // not taken
  return enter;
}

void count_map(const char* title, const std::map<int, int>& counts) {
  std::string s;
  for (const auto& [k, n] : counts) s += (s.empty() ? "" : "  ") + std::to_string(k) + ":" + std::to_string(n);
  ImGui::Text("%s %s", title, s.c_str());
}

}  // namespace

void Viewer::panel() {
  const ImGuiViewport* vp = ImGui::GetMainViewport();
  ImGui::SetNextWindowPos(vp->Pos, ImGuiCond_Always);
  ImGui::SetNextWindowSize(ImVec2(kPanelWidth, vp->Size.y), ImGuiCond_FirstUseEver);
  ImGui::SetNextWindowSizeConstraints(ImVec2(220.0f, vp->Size.y),
                                      ImVec2(std::max(220.0f, 0.7f * vp->Size.x), vp->Size.y));
  if (toggle_panel) ImGui::SetNextWindowCollapsed(!panel_collapsed), toggle_panel = false;
  const bool expanded = ImGui::Begin("subdiv-view (Tab: collapse, h: help)", nullptr, ImGuiWindowFlags_NoMove);
  panel_collapsed = ImGui::IsWindowCollapsed();
  panel_width = ImGui::GetWindowWidth();
  panel_x1 = ImGui::GetWindowPos().x + ImGui::GetWindowWidth() - vp->Pos.x;
  panel_y1 = ImGui::GetWindowPos().y + ImGui::GetWindowHeight() - vp->Pos.y;
  if (expanded) {
    ImGui::TextWrapped("%s", mesh_path.c_str());
    ImGui::Text("%zu triangles", renderer->n_triangles());
    // Progressive anti-aliasing: how the image on screen was made, and what that frame cost.
    const bool refined = scene_kind == FrameKind::Refined;
    ImGui::Text("%s %dx: %.2f ms / frame (%.0f fps)", refined ? "refined" : "interactive",
                refined ? settings.samples : 1, double(scene_ms), scene_ms > 0 ? 1000.0 / scene_ms : 0.0);
    if (last_kind == FrameKind::Idle) ImGui::Text("idle: image kept, %.2f ms to present", double(frame_ms));
    if (last_kind == FrameKind::Waiting)
      ImGui::Text("still for %.0f ms: refines after %.0f ms", 1000.0 * waiting_for_s, 1000.0 * kRefineIdleSeconds);
    panel_view_section();
    panel_color_section();
    panel_light_section();
    panel_statistics_section();
    panel_pick_section();
    if (ImGui::Button("open (o)")) open_popup = true;
    ImGui::SameLine();
    if (ImGui::Button("screenshot... (P)")) screenshot_popup = true;
    ImGui::SameLine();
    if (ImGui::Button("help (h)")) help_open = !help_open;
    if (!status.empty()) ImGui::TextWrapped("%s", status.c_str());
  }
  ImGui::End();
  draw_help_window(help_open);
  popups();
}

void Viewer::panel_view_section() {
  if (!ImGui::CollapsingHeader("view", ImGuiTreeNodeFlags_DefaultOpen)) return;
  if (ImGui::SliderInt("level", &level, 0, 6)) dirty_geometry = true;
  if (!player.empty()) {
    int f = player.current() + 1;  // 1-based, as the title and the status count frames
    if (ImGui::SliderInt("frame", &f, 1, player.size()) && player.seek(f - 1)) show_frame();
    if (ImGui::Button(player.playing ? "pause (a)" : "play (a)")) player.playing = !player.playing;
    ImGui::SameLine();
    ImGui::SliderFloat("fps", &player.fps, 1.0f, 60.0f, "%.0f");
    if (ImGui::Checkbox("colour range per frame", &range_per_frame))  // default: the union of all frames
      dirty_geometry = true;  // the legend's title says which
  }
  ImGui::Checkbox("cage", &settings.show_cage);
  ImGui::SameLine();
  ImGui::Checkbox("wire", &settings.show_wire);
  ImGui::SameLine();
  ImGui::Checkbox("ground", &settings.show_ground);
  if (ImGui::Button("fit view (v)")) frame_view(false);
  ImGui::SameLine();
  if (ImGui::Button("reset view (r)")) frame_view(true);
  ImGui::PushStyleColor(ImGuiCol_Text, ImGui::GetStyleColorVec4(ImGuiCol_TextDisabled));
  ImGui::TextWrapped("%s", model.describe().c_str());
  ImGui::PopStyleColor();
}

void Viewer::panel_color_section() {
  if (!ImGui::CollapsingHeader("shading", ImGuiTreeNodeFlags_DefaultOpen)) return;
  int shading = int(settings.shading);
  if (ImGui::Combo("shading", &shading, kShadingNames, renderer->has_environment() ? 5 : 2))
    set_shading(Shading(shading));
  if (settings.shading == Shading::Prt && prt) prt->panel();
  if (settings.shading != Shading::Curvature) return;
  int f = int(field);
  if (ImGui::Combo("field", &f, field_name_getter, nullptr, kFieldCount))
    field = CurvatureField(f), dirty_geometry = true;
  int map = settings.color_map ? int(*settings.color_map) + 1 : 0;
  if (ImGui::Combo("colour map", &map, kMapNames, 4))
    settings.color_map = map == 0 ? std::nullopt : std::optional<ColorMap>(ColorMap(map - 1));
  const ColorMap shown = renderer->color_map(settings);
  ImGui::Checkbox("auto range", &auto_range);
  ImGui::SameLine();
  ImGui::Checkbox(color_map_diverging(shown) ? "log (symmetric)" : "log", &settings.field_log);
  float pct = float(settings.field_percentile);  // the auto range's [P, 100 - P] (--percentile)
  if (ImGui::SliderFloat("percentile", &pct, 0.0f, 25.0f, "%.2f") && pct >= 0.0f && pct < 50.0f)
    settings.field_percentile = double(pct), auto_range = true;
  ColorScale scale = renderer->field_scale(settings);
  float lo = float(scale.lo), hi = float(scale.hi);
  if (ImGui::DragFloatRange2("range", &lo, &hi, 0.01f * std::max(std::abs(hi - lo), 1e-6f))) {
    ScaleOptions o;  // the dragged range, under the same rules as --range (color_scale.h)
    o.range = std::make_pair(double(lo), double(hi));
    o.log = settings.field_log;
    o.symmetric = color_map_diverging(shown);
    try {
      settings.field_scale = make_color_scale({}, o);
      auto_range = false;
    } catch (const std::invalid_argument&) {  // an empty range, or a log one not above 0: ignored
    }
  }
  legend_with_histogram(shown, renderer->field_scale(settings), histogram);
}

void Viewer::panel_light_section() {
  if (!ImGui::CollapsingHeader("lighting")) return;
  int shadows = int(settings.shadows.mode);
  if (ImGui::Combo("shadows", &shadows, kShadowNames, 4)) settings.shadows.mode = ShadowMode(shadows);
  if (settings.shadows.mode == ShadowMode::Pcss)
    ImGui::SliderFloat("light size", &settings.shadows.light_size, 0.0f, 0.2f);
  ImGui::SliderFloat("light azimuth", &settings.light_azimuth_deg, -180.0f, 180.0f);
  ImGui::SliderFloat("light elevation", &settings.light_elevation_deg, 5.0f, 89.0f);
  ImGui::SliderFloat("light intensity", &settings.light_intensity, 0.0f, 10.0f);
  if (renderer->has_environment()) ImGui::SliderFloat("env rotation", &settings.env_rotation_deg, -180.0f, 180.0f);
  ImGui::SliderFloat("exposure", &settings.tone_map.exposure, 0.05f, 8.0f, "%.2f", ImGuiSliderFlags_Logarithmic);
}

void Viewer::panel_statistics_section() {
  if (!ImGui::CollapsingHeader("control mesh")) return;
  const TopologyStats& t = topology;
  ImGui::Text("V %d  E %d  F %d  (isolated vertices %d)", t.vertices, t.edges, t.faces, t.isolated_vertices);
  count_map("face sizes", t.face_degrees);
  count_map("valences", t.vertex_valences);
  ImGui::Text("extraordinary: %d interior, %d boundary", t.extraordinary_interior, t.extraordinary_boundary);
  ImGui::Text("boundary: %d edges, %d loops", t.boundary_edges, t.boundary_loops);
  ImGui::Text("Euler characteristic %d, %zu component%s", t.euler(), t.components.size(),
              t.components.size() == 1 ? "" : "s");
  for (size_t i = 0; i < t.components.size() && i < 8; ++i) {
    const ComponentStats& c = t.components[i];
    ImGui::Text("  %zu: chi %d, genus %d, %s", i, c.euler(), c.genus(), c.closed() ? "closed" : "open");
  }
  ImGui::Text("creases %d (", t.crease_edges);
  ImGui::SameLine(0, 0);
  ImGui::TextColored(ImVec4(0.3f, 0.85f, 1.0f, 1), "%d semi-sharp", t.crease_edges - t.infinitely_sharp_edges);
  ImGui::SameLine(0, 0);
  ImGui::Text(", ");
  ImGui::SameLine(0, 0);
  ImGui::TextColored(ImVec4(1.0f, 0.3f, 0.8f, 1), "%d infinitely sharp", t.infinitely_sharp_edges);
  ImGui::SameLine(0, 0);
  ImGui::Text(")");
  ImGui::TextColored(ImVec4(1.0f, 1.0f, 0.3f, 1), "corners %d", t.corners);
  ImGui::SameLine();
  ImGui::Text("holes %d", t.holes);
  ImGui::TextDisabled("tags are drawn on the cage (c)");
}

void Viewer::panel_pick_section() {
  if (!ImGui::CollapsingHeader("pick", ImGuiTreeNodeFlags_DefaultOpen)) return;
  if (!picked) {
    ImGui::TextDisabled("click the surface to read its exact values");
    return;
  }
  const SurfacePick& p = *picked;
  const Differential& d = p.geometry;
  const glm::dmat3 back = glm::transpose(model.rotation);  // the file's coordinates
  auto vec = [&](const Vec3& a) { return back * glm::dvec3(a[0], a[1], a[2]); };
  const glm::dvec3 x = vec(p.position), n = vec(d.normal), d1 = vec(d.dir1), d2 = vec(d.dir2);
  ImGui::Text("face %d  (u, v) = (%.6f, %.6f)%s", p.face, p.u, p.v, p.exact ? "" : "  approximate");
  ImGui::Text("position  %.6g %.6g %.6g", x.x, x.y, x.z);
  ImGui::Text("normal    %.4f %.4f %.4f", n.x, n.y, n.z);
  if (d.undefined_at_ev) {
    ImGui::TextDisabled("extraordinary vertex: curvature undefined");
  } else {
    ImGui::Text("K %.6g  H %.6g", d.K, d.H);
    ImGui::Text("k1 %.6g  k2 %.6g", d.k1, d.k2);
    ImGui::TextColored(ImVec4(1.0f, 0.35f, 0.3f, 1), "dir1 (k1) %.3f %.3f %.3f", d1.x, d1.y, d1.z);
    ImGui::TextColored(ImVec4(0.4f, 0.6f, 1.0f, 1), "dir2 (k2) %.3f %.3f %.3f", d2.x, d2.y, d2.z);
  }
  if (ImGui::SmallButton("clear (x)")) clear_pick();
}

void Viewer::popups() {
  text_popup_visible = false;
  open_popup_window();
  screenshot_popup_window();
}

void Viewer::open_popup_window() {
  if (open_popup) ImGui::OpenPopup("open mesh"), open_popup = false;
  if (!ImGui::BeginPopup("open mesh")) return;
  text_popup_visible = true;
  if (close_text_popups) close_text_popups = false, ImGui::CloseCurrentPopup();
  // The field takes the keyboard as the popup opens: typed keys go to the path, not to the
  // viewer's shortcuts (on_key ignores keys while a text popup is up or ImGui wants them).
  const bool enter = focused_text_field("path", open_path, sizeof open_path);
  if (enter || ImGui::Button("open")) open(open_path), ImGui::CloseCurrentPopup();
  ImGui::SameLine();
  if (ImGui::Button("cancel")) ImGui::CloseCurrentPopup();
  ImGui::EndPopup();
}

void Viewer::screenshot_popup_window() {
  if (screenshot_popup) {
    ImGui::OpenPopup("screenshot");
    screenshot_popup = false;
    const std::string name = next_screenshot_name();
    std::snprintf(shot_path, sizeof shot_path, "%s", name.c_str());
    shot_size[0] = settings.width, shot_size[1] = settings.height;
    shot_error.clear();
  }
  if (!ImGui::BeginPopup("screenshot")) return;
  text_popup_visible = true;
  if (close_text_popups) close_text_popups = false, ImGui::CloseCurrentPopup();
  bool save = focused_text_field("file", shot_path, sizeof shot_path);
  ImGui::InputInt2("size", shot_size);
  ImGui::Checkbox("with the panel", &shot_with_ui);
  save = ImGui::Button("save") || save;
  ImGui::SameLine();
  if (ImGui::Button("cancel")) ImGui::CloseCurrentPopup();
  if (save) {
    const std::string why = screenshot_name_problem(shot_path);
    if (!why.empty()) {
      shot_error = why;
    } else if (!screenshot_size_ok(shot_size[0], shot_size[1])) {
      shot_error = "size: 16..16384 pixels a side";
    } else {
      screenshot = ScreenshotRequest{shot_path, shot_size[0], shot_size[1], shot_with_ui};
      ImGui::CloseCurrentPopup();
    }
  }
  if (!shot_error.empty()) ImGui::TextColored(ImVec4(1, 0.4f, 0.3f, 1), "%s", shot_error.c_str());
  ImGui::EndPopup();
}

}  // namespace subdiv::viewer
