// renderer: draws a scene (object surface, optional cage and wireframe overlays, a ground
// disc that receives the key light's shadows, a background) with one shading module into
// offscreen framebuffers: multisampled linear HDR -> resolve -> exposure + tone map + sRGB
// into 8-bit -> 2D overlays (colour bar, labels). The same code serves the headless EGL
// front end (read_image) and GLFW windows (blit_to). Needs a current OpenGL 4.5 context.
//
// Work is only redone when its inputs change: the shadow map when light, geometry or map
// size change; the ground's shadow visibility (GroundBake) with the shadow map or its
// settings; the environment's cube map, prefiltering and SH only in set_environment().
//
// The object is shaded deferred by default: a cheap pass writes the interpolated surface
// point into a single-sample G-buffer, then the shading module runs once per pixel. Under
// llvmpipe the forward shader ran for every 4x4 block a small triangle touched and, with
// MSAA (no early depth test there), for hidden fragments too. With MSAA the object is then
// rasterised again into the multisampled target with a shader that only copies the pixel's
// colour, so edges keep their sample coverage (shading is per pixel, not per sample).
#pragma once

#include "render/core/camera.h"
#include "render/core/color_scale.h"
#include "render/core/colormap.h"
#include "render/gl/env_lighting.h"
#include "render/gl/ground_bake.h"
#include "render/core/image.h"
#include "render/gl/shadow_map.h"
#include "render/core/surface_mesh.h"
#include "render/gl/surface_shader.h"
#include "render/gl/tone_map.h"

#include <glm/glm.hpp>

#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace subdiv::render {

class ShadingModule;
class Overlay;
class CurvatureShading;

enum class Shading { Phong, Curvature, Env, Mirror, Prt };

//! Screen length in pixels from which a wire (cage) segment is drawn fully opaque.
inline constexpr float kWireFadePixels = 8.0f;
inline constexpr float kCageFadePixels = 5.0f;

struct RenderSettings {
  int width = 512, height = 512;
  int samples = 4;  // MSAA samples (clamped to what the driver offers; 1 = off)
  Shading shading = Shading::Phong;
  ShadowSettings shadows;
  bool show_cage = false, show_wire = false, show_ground = true;
  // Wire and cage segments shorter on screen than kWireFadePixels / kCageFadePixels fade out
  // (opacity linear in their length from 1 pixel), so dense levels stay readable; false: opaque.
  bool line_fade = true;
  bool show_background_env = true;  // env background when a map is loaded (not for curvature)
  // false: shade the object forward at every fragment (the pre-deferred path, slower).
  bool deferred_shading = true;
  // Ground shadows from a size x size baked visibility texture; 0: filter per pixel.
  int ground_bake_size = 1024;
  // Key light: direction from azimuth / elevation (degrees, same convention as Camera).
  float light_azimuth_deg = -35.0f, light_elevation_deg = 55.0f;
  float light_intensity = 2.5f;  // irradiance at normal incidence (linear)
  float env_rotation_deg = 0.0f, env_intensity = 1.0f;
  glm::vec3 albedo{0.60f, 0.50f, 0.40f};  // linear
  float roughness = 0.45f;
  glm::vec3 ground_albedo{0.35f, 0.35f, 0.35f};
  ToneMapSettings tone_map;  // tone_map.exposure multiplies the automatic exposure
  // Automatic exposure (Renderer::exposure_factor): the image is exposed for the light a
  // horizontal surface receives, so that bright and dim maps give like images.
  bool auto_exposure = true;
  // Curvature shading: the colour map (unset: CoolWarm for a signed field, Viridis for a
  // magnitude) and the scale (unset: auto_field_scale(field_log, field_percentile), the robust
  // range of the field: its [P, 100 - P] percentiles by area, `--percentile P`).
  std::optional<ColorMap> color_map;
  std::optional<ColorScale> field_scale;
  bool field_log = false;
  double field_percentile = 1;  // 0 <= P < 50 (check_color_percentile)
  // PRT whose lighting is not the environment (the lights basis): the irradiance its lights give
  // a surface facing +y, unshadowed (intensity 1). The ground is lit by it (plus the key light)
  // and the automatic exposure measures it. Unset: the environment's, as in the other modes.
  std::optional<glm::vec3> prt_irradiance_up;
  bool show_color_bar = true;
  std::string field_label = "field";  // the colour bar's title (curvature_field_title)
  std::string caption;  // optional text at the top left
  // Pixels at the frame's left edge the 3D view leaves free (the viewer's panel): the view is
  // projected off-axis into the rest, as it is for the colour bar's margin on the right.
  int view_left_px = 0;

  glm::vec3 to_light() const;
};

//! \brief Width / height of the part of the frame the 3D view fills: the whole frame, or with the
//! curvature colour bar the part left of its margin band (color_bar_margin), which the renderer
//! projects the view into off-axis. Cameras framed to this aspect fill that part; framed to a
//! wider one, the view is shrunk to keep the object out of the band.
float view_aspect(const RenderSettings& s);
//! \brief The matrix the scene is drawn with (clip = it * world): the camera's projection, off-axis
//! into the view's part of the frame (view_aspect), times its view. What picking inverts.
glm::mat4 view_projection(const Camera& camera, const RenderSettings& s);

//! \brief Segments in one colour drawn over the scene after the cage and wireframe (the viewer's
//! crease and corner tags, its pick marker).
struct MarkLines {
  LineSet lines;
  glm::vec3 color{1.0f};   // linear, like the cage's
  bool with_cage = false;  // drawn only while the cage is shown
  bool on_top = false;     // not hidden by the surface (no depth test)
};

// Per-pixel result of the shadow probe pass (see Renderer::probe_ground_shadows).
struct ShadowProbe {
  int width = 0, height = 0;
  std::vector<glm::vec4> pixels;                                // row 0 = top; xyz world position, w as below
  static constexpr float kObject = -1.0f, kBackground = -2.0f;  // else w = visibility in [0,1]
  //! Only with_object: xyz the normal the shading uses (object: turned towards the eye), w 1
  //! on the object, 0 on the ground, kBackground elsewhere; `pixels` then hold the
  //! visibility on the object too.
  std::vector<glm::vec4> normals;
};

class Renderer {
 public:
  Renderer();
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  void set_surface(const SurfaceMesh& surface);  // also places the ground under it
  void set_cage(const LineSet& cage);
  void set_wire(const LineSet& wire);
  //! Replaces the mark line sets (an empty list: none).
  void set_marks(const std::vector<MarkLines>& marks);
  void set_environment(const EnvMap& map, const EnvLightingOptions& opts = {});
  // Per-vertex RGB of the surface (PRT irradiance, Shading::Prt), rewritten without
  // re-uploading the geometry; a cheap per-frame call.
  void set_vertex_rgb(const std::vector<glm::vec3>& rgb);
  bool has_environment() const { return env_.loaded(); }
  const EnvLighting& environment() const { return env_; }

  void render(const Camera& camera, const RenderSettings& s);
  Image read_image() const;     // last frame, 8-bit sRGB
  FloatImage read_hdr() const;  // last frame, linear HDR before exposure and tone map
  // Copies the last frame into framebuffer `fbo` (0 = window) of size w x h.
  void blit_to(unsigned fbo, int w, int h) const;

  // One sample a pixel, no MSAA: where the ground is seen, its world position and the key
  // light's visibility by the shadow map (s.shadows.mode decides the filter). with_object:
  // on the object too (its self-shadows), plus the normals (see ShadowProbe).
  ShadowProbe probe_ground_shadows(const Camera& camera, const RenderSettings& s, bool with_object = false);

  // What the camera should frame: the surface and, once set, the cage.
  const Bounds& bounds() const { return frame_bounds_; }
  const Bounds& surface_bounds() const { return bounds_; }
  const SurfaceMesh& surface() const { return surface_; }
  // The surface field's robust scale: the rule of color_scale.h ([P, 100 - P] percentiles by
  // area, symmetric for a signed field, the same as `curvature`'s), logarithmic when asked. The
  // distribution is the surface's field_by_area (the field over the limit surface,
  // field_distribution.h) where build_scene filled it, else the drawn vertices weighted by
  // vertex_areas. Computed once per surface, scale and percentile.
  ColorScale auto_field_scale(bool log = false, double percentile = 1) const;
  // The automatic exposure factor of s (1 for curvature shading, whose colours are exact, and
  // without auto_exposure): E_default / E, E the luminance of the irradiance on a surface facing
  // +y (the environment's, times env_intensity, plus the key light's light_intensity * sin of its
  // elevation) and E_default that of the default lighting (default sky, default key light), so
  // that the default scene keeps exposure 1 (PRT: the transferred lighting's irradiance,
  // RenderSettings::prt_irradiance_up where set, in place of the environment's).
  // Clamped to [1e-3, 1e3]; 1 when E is 0.
  float exposure_factor(const RenderSettings& s) const;
  ColorScale field_scale(const RenderSettings& s) const {
    return s.field_scale ? *s.field_scale : auto_field_scale(s.field_log, s.field_percentile);
  }
  ColorMap color_map(const RenderSettings& s) const;
  int shadow_map_redraws() const { return shadow_.redraw_count(); }
  int ground_bakes() const { return ground_bake_.redraw_count(); }
  int environment_loads() const { return env_.load_count(); }
  size_t n_triangles() const { return surface_.n_triangles(); }

 private:
  struct Targets;
  ShadingModule& module_for(Shading s);
  // Surface program specialised for one draw (see SurfaceVariant in surface_shader.h).
  ShaderProgram& program_for(Shading s, const SurfaceVariant& v);
  void ensure_targets(int w, int h, int samples);
  void update_shadow_map(const RenderSettings& s);
  // Re-bakes the ground's visibility if needed; false: filter per pixel this frame.
  bool update_ground_bake(const RenderSettings& s, bool map_redrawn);
  void set_common(ShaderProgram& p, const Camera& camera, const RenderSettings& s, float aspect);
  // Shades the object into the HDR target (forward or deferred, see the header comment).
  void draw_object(ShaderProgram& surf, const Camera& camera, const RenderSettings& s, float aspect, bool offset);
  Bounds ground_bounds() const;
  void place_ground(const Bounds& b);

  SurfaceMesh surface_;
  mutable std::map<std::pair<bool, double>, ColorScale> auto_scale_;  // auto_field_scale(log, percentile)
  Bounds bounds_, frame_bounds_;
  GpuMesh surface_gpu_, ground_gpu_, cage_gpu_, wire_gpu_;
  struct Mark {
    std::unique_ptr<GpuMesh> gpu;
    glm::vec3 color{1.0f};
    bool with_cage = false, on_top = false;
  };
  std::vector<Mark> marks_;
  unsigned surface_version_ = 0;
  int closed_ = 0;
  bool map_redrawn_last_frame_ = false;  // closed_orientation(surface_): back faces may be culled
  glm::vec3 ground_center_{0.0f};
  float ground_radius_ = 1.0f;
  size_t ground_inner_indices_ = 0;  // ground_gpu_: opaque inner disc first, then the fading ring
  ShadowMap shadow_;
  GroundBake ground_bake_;
  EnvLighting env_;
  ToneMapPass tone_map_;
  std::unique_ptr<Overlay> overlay_;
  std::map<Shading, std::unique_ptr<ShadingModule>> modules_;
  std::map<int, ShaderProgram> programs_;  // key: see program_for
  ShaderProgram background_, lines_, probe_, gbuffer_, coverage_copy_;
  unsigned empty_vao_ = 0;
  std::unique_ptr<Targets> targets_;
};

}  // namespace subdiv::render
