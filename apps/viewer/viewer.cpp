#include "apps/viewer/viewer.h"

#include "mesh/mesh_io.h"
#include "render/core/cage_tags.h"
#include "render/core/field_distribution.h"
#include "render/core/scene_geometry.h"

#include <GLFW/glfw3.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <iostream>

namespace subdiv::viewer {

using namespace subdiv::render;

namespace {

constexpr int kFieldCount = int(sizeof(kCurvatureFields) / sizeof(kCurvatureFields[0]));
constexpr int kHistogramBins = 64;
// Mark colours (linear, tone-mapped with the scene; the cage itself is orange).
const glm::vec3 kSemiSharpColor(0.05f, 0.75f, 1.0f), kInfinitelySharpColor(1.0f, 0.05f, 0.65f),
    kCornerColor(1.0f, 1.0f, 0.15f), kPickPointColor(1.0f), kDir1Color(1.0f, 0.12f, 0.05f),
    kDir2Color(0.1f, 0.35f, 1.0f);

Vec3 to_file_frame(const ModelFrame& model, const Vec3& p) {
  const glm::dvec3 q = glm::transpose(model.rotation) * glm::dvec3(p[0], p[1], p[2]);
  return {q.x, q.y, q.z};
}

}  // namespace

void Viewer::open(const std::string& path) {
  try {
    mesh = read_mesh(path);
    if (mesh.poly.n_vertices() > 0) model = model_frame(mesh, up), apply_model_frame(mesh, model);
    topology = topology_stats(mesh);
    mesh_path = path;
    have_mesh = true;
    dirty_geometry = true;
    camera_framed = false;
    picker.reset();
    clear_pick();
    status = "opened " + path;
    update_title();
    std::printf("subdiv-view: opened %s\n", path.c_str());
    std::fflush(stdout);
  } catch (const std::exception& e) {
    status = e.what();
    std::cerr << e.what() << "\n";
  }
}

void Viewer::show_frame() {
  const Mesh& m = player.mesh();
  for (auto v : m.poly.vertices()) {
    const Vec3& p = m.poly.point(v);
    const glm::dvec3 q = model.rotation * glm::dvec3(p[0], p[1], p[2]);  // the first frame's display frame
    mesh.poly.set_point(mesh.poly.vertex_handle(v.idx()), Vec3(q.x, q.y, q.z));
  }
  dirty_geometry = true;
  picker.reset();  // the surface moved: a pick is rebuilt for it
  clear_pick();
  status = player.label();  // the title, the panel's path and the slider say the same frame
  mesh_path = (std::filesystem::path(player.dir()) / player.name()).string();
  update_title();
}

void Viewer::update_title() {
  if (!window || !window->handle()) return;
  const std::string shown = player.empty() ? mesh_path : player.label();
  glfwSetWindowTitle(window->handle(), ("subdiv-view: " + shown).c_str());
}

ColorScale Viewer::run_color_scale() {
  const std::vector<float> key = {float(int(field)), float(settings.field_log), float(settings.field_percentile),
                                  float(player.size())};
  if (run_scale && key == run_scale_key) return *run_scale;
  ScaleOptions o;
  o.symmetric = curvature_field_signed(field);
  o.log = settings.field_log;
  o.percentile = settings.field_percentile;
  std::optional<ColorScale> u;
  for (int i = 0; i < player.size(); ++i) {  // curvature does not depend on the frame's rotation
    const ColorScale f = make_area_color_scale(limit_field_distribution(player.mesh_at(i), field), o);
    if (!u) u = f;
    u->lo = std::min(u->lo, f.lo), u->hi = std::max(u->hi, f.hi);
  }
  if (u && u->log && o.symmetric) u->lin = 1e-3 * std::max(std::abs(u->lo), std::abs(u->hi));
  run_scale = u ? *u : renderer->auto_field_scale(settings.field_log, settings.field_percentile);
  run_scale_key = key;
  return *run_scale;
}

SceneKey Viewer::scene_key(const RenderSettings& s) const {
  SceneKey k;
  k.numbers = {float(s.width),
               float(s.height),
               float(s.view_left_px),
               float(geometry_version),
               float(marks_version),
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
               camera.aspect,
               camera.fit_distance,
               float(prt_version)};
  k.text = s.field_label + '\n' + s.caption;
  return k;
}

void Viewer::rebuild() {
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
    if (!player.empty() && settings.shading == Shading::Curvature && auto_range)  // the legend says which range
      settings.field_label += range_per_frame ? " (range: this frame)"
                                              : " (range: all " + std::to_string(player.size()) + " frames)";
    scale_key.clear();  // a new field: a new automatic range
    marks_dirty = true;
  } catch (const std::exception& e) {
    status = e.what();
    geometry_failed = true;
    settings.shading = Shading::Phong;
  }
  if (!camera_framed) frame_view(true), camera_framed = true;
  dirty_geometry = false;
}

int Viewer::view_left_px(int fw) const {
  if (panel_collapsed || !window || fw <= 0) return 0;
  int ww = 0, wh = 0;
  glfwGetWindowSize(window->handle(), &ww, &wh);
  int fbw = 0, fbh = 0;
  window->framebuffer_size(fbw, fbh);
  const float scale = ww > 0 && fbw > 0 ? float(fbw) / float(ww) : 1.0f;  // HiDPI
  const int px = int(std::lround(panel_width * scale));
  // A panel that would leave less than 40% of the frame overlaps the view instead.
  return float(fw - px) >= 0.4f * float(fw) ? px : 0;
}

void Viewer::frame_view(bool reset) {
  int fw = 0, fh = 0;
  if (window) window->framebuffer_size(fw, fh);
  RenderSettings s = settings;  // the part of the frame the view fills: beside the panel and the bar
  s.width = std::max(fw, 1), s.height = std::max(fh, 1), s.view_left_px = view_left_px(fw);
  const float az = reset ? 35.0f : camera.azimuth_deg, el = reset ? 20.0f : camera.elevation_deg;
  const Bounds b = renderer->bounds();
  camera = Camera::framed(b, az, el, 1.0f, fw > 0 && fh > 0 ? view_aspect(s) : 1.0f);
  std::vector<glm::vec3> corners;
  for (int i = 0; i < 8; ++i)
    corners.emplace_back(i & 1 ? b.max.x : b.min.x, i & 2 ? b.max.y : b.min.y, i & 4 ? b.max.z : b.min.z);
  camera.fit_points(corners);
}

void Viewer::key(int k, bool shift) {
  switch (k) {
    case GLFW_KEY_V:
      frame_view(false);
      break;          // fit the view, keep the direction
    case GLFW_KEY_R:  // reset to the front three-quarter view
    case GLFW_KEY_HOME:
      frame_view(true);
      break;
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
    case GLFW_KEY_M:
      set_shading(Shading((int(settings.shading) + 1) % (renderer->has_environment() ? 5 : 2)));
      break;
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
      if (shift) {
        screenshot_popup = true;
      } else {
        screenshot = ScreenshotRequest{next_screenshot_name(), 0, 0, false};
      }
      break;
    case GLFW_KEY_X:
      clear_pick();
      break;
    case GLFW_KEY_TAB:
      toggle_panel = true;
      break;
    case GLFW_KEY_H:
      help_open = !help_open;
      break;
    case GLFW_KEY_SLASH:
      if (shift) help_open = !help_open;  // '?'
      break;
    case GLFW_KEY_Q:
    case GLFW_KEY_ESCAPE:
      window->request_close();
      break;
    default:
      break;
  }
}

void Viewer::set_shading(Shading s) {
  bool was_curv = settings.shading == Shading::Curvature, was_prt = settings.shading == Shading::Prt;
  settings.shading = s;
  settings.tone_map.curve = s == Shading::Curvature ? ToneMapCurve::Linear : ToneMapCurve::Filmic;
  if (was_curv != (s == Shading::Curvature) || was_prt != (s == Shading::Prt)) dirty_geometry = true;
}

bool Viewer::pick_at(double x, double y, const RenderSettings& s) {
  if (!have_mesh) return false;
  try {
    if (!picker) picker = std::make_unique<SurfacePicker>(mesh);
  } catch (const std::exception& e) {
    status = std::string("pick: ") + e.what();
    return false;
  }
  const auto hit = picker->pick(pixel_ray(view_projection(camera, s), s.width, s.height, x, y));
  if (!hit) {
    clear_pick();
    if (print_picks) std::printf("subdiv-view pick: none at %.1f,%.1f\n", x, y), std::fflush(stdout);
    return false;
  }
  picked = hit;
  marks_dirty = true;
  if (print_picks) {
    // Vectors in the file's coordinates (the display frame's rotation undone); curvature is invariant.
    const Differential& d = hit->geometry;
    const Vec3 p = to_file_frame(model, hit->position), n = to_file_frame(model, d.normal),
               d1 = to_file_frame(model, d.dir1), d2 = to_file_frame(model, d.dir2);
    std::printf(
        "subdiv-view pick: face %d u %.17g v %.17g position %.17g %.17g %.17g normal %.17g %.17g %.17g "
        "K %.17g H %.17g k1 %.17g k2 %.17g dir1 %.17g %.17g %.17g dir2 %.17g %.17g %.17g ray_offset %.3g\n",
        hit->face, hit->u, hit->v, p[0], p[1], p[2], n[0], n[1], n[2], d.K, d.H, d.k1, d.k2, d1[0], d1[1], d1[2], d2[0],
        d2[1], d2[2], hit->ray_offset);
    std::fflush(stdout);
  }
  return true;
}

void Viewer::clear_pick() {
  if (picked) marks_dirty = true;
  picked.reset();
}

void Viewer::update_color_scale() {
  if (settings.shading != Shading::Curvature || renderer->surface().field.empty()) return;
  const ColorMap map = renderer->color_map(settings);
  const std::vector<float> key = {float(geometry_version), float(int(map)), float(settings.field_log),
                                  float(auto_range), float(settings.field_percentile), float(range_per_frame)};
  if (key == scale_key) return;
  scale_key = key;
  if (!auto_range && settings.field_scale) return;  // the user's (or --range's) range stays
  // The robust range of color_scale.h, centred at zero for a diverging map, whatever the field:
  // the renderer's own (that of `render` and `curvature`) when the map suits the field's sign.
  const bool diverging = color_map_diverging(map);
  if (!player.empty() && !range_per_frame && diverging == renderer->surface().field_signed) {
    settings.field_scale = run_color_scale();  // the union over the run's frames
    return;
  }
  if (diverging == renderer->surface().field_signed) {
    settings.field_scale = renderer->auto_field_scale(settings.field_log, settings.field_percentile);
    return;
  }
  ScaleOptions o;
  o.symmetric = diverging;
  o.log = settings.field_log;
  o.percentile = settings.field_percentile;
  const SurfaceMesh& m = renderer->surface();
  try {  // by area over the limit surface, as the renderer's own
    settings.field_scale = !m.field_by_area.empty()
                               ? make_area_color_scale(m.field_by_area, o)
                               : make_color_scale(std::vector<double>(m.field.begin(), m.field.end()), o, vertex_areas(m));
  } catch (const std::invalid_argument&) {
    settings.field_scale = renderer->auto_field_scale(settings.field_log, settings.field_percentile);
  }
}

void Viewer::update_marks() {
  if (!marks_dirty || !have_mesh) return;
  marks_dirty = false;
  const Bounds b = renderer->bounds();
  const double size = std::max(double(glm::length(b.max - b.min)), 1e-9);
  const CageTagLines tags = cage_tag_lines(mesh, 0.04 * size);
  std::vector<MarkLines> marks = {{tags.semi_sharp, kSemiSharpColor, true, false},
                                  {tags.infinitely_sharp, kInfinitelySharpColor, true, false},
                                  {tags.corners, kCornerColor, true, false}};
  if (picked) {
    const PickMarker m = pick_marker(*picked, 0.15 * size);
    marks.push_back({m.point, kPickPointColor, false, true});
    marks.push_back({m.dir1, kDir1Color, false, true});
    marks.push_back({m.dir2, kDir2Color, false, true});
  }
  renderer->set_marks(marks);
  ++marks_version;
}

void Viewer::update_derived() {
  update_color_scale();
  update_marks();
  if (settings.shading != Shading::Curvature || renderer->surface().field.empty()) return;
  const ColorScale s = renderer->field_scale(settings);
  const std::vector<float> key = {float(geometry_version), float(s.lo), float(s.hi), float(s.log), float(s.lin)};
  if (key == histogram_key) return;
  histogram_key = key;
  // By area, as the robust range is taken (color_scale.h).
  histogram = field_histogram(renderer->surface().field, s, kHistogramBins, vertex_areas(renderer->surface()));
}

std::string Viewer::next_screenshot_name() {
  for (int i = 1; i < 100000; ++i) {
    char name[64];
    std::snprintf(name, sizeof name, "subdiv-view-%03d.png", i);
    std::error_code ec;
    if (!std::filesystem::exists(name, ec)) return name;
  }
  return "subdiv-view-overflow.png";
}

}  // namespace subdiv::viewer
