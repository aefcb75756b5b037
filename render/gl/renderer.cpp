#include "render/gl/renderer.h"

#include "render/gl/blinn_phong.h"
#include "render/core/color_bar.h"
#include "render/gl/curvature_shading.h"
#include "render/gl/env_shading.h"
#include "render/gl/gl_context.h"
#include "render/gl/overlay.h"
#include "render/gl/prt_shading.h"
#include "render/gl/surface_shader.h"

#include <epoxy/gl.h>
#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace subdiv::render {

glm::vec3 RenderSettings::to_light() const {
  float az = glm::radians(light_azimuth_deg), el = glm::radians(light_elevation_deg);
  return glm::vec3(std::cos(el) * std::sin(az), std::sin(el), std::cos(el) * std::cos(az));
}

// Offscreen framebuffers, reallocated when the size or sample count changes.
struct Renderer::Targets {
  int width = 0, height = 0, samples = 0;
  GLuint msaa_fbo = 0, msaa_color = 0, msaa_depth = 0;
  GLuint resolve_fbo = 0, resolve_tex = 0;
  GLuint ldr_fbo = 0, ldr_tex = 0;
  GLuint probe_fbo = 0, probe_tex = 0, probe_depth = 0;
  // Deferred object shading, single-sample: G-buffer (position + field, normal) and, with
  // MSAA, its own depth and the per-pixel object colour the coverage pass copies.
  GLuint gbuf_fbo = 0, gbuf_pos = 0, gbuf_normal = 0, gbuf_rgb = 0, gbuf_depth = 0;
  GLuint object_fbo = 0, object_tex = 0;
  ~Targets() {
    GLuint fbos[] = {msaa_fbo, resolve_fbo, ldr_fbo, probe_fbo, gbuf_fbo, object_fbo};
    GLuint rbs[] = {msaa_color, msaa_depth, probe_depth, gbuf_depth};
    GLuint texs[] = {resolve_tex, ldr_tex, probe_tex, gbuf_pos, gbuf_normal, gbuf_rgb, object_tex};
    glDeleteFramebuffers(6, fbos);
    glDeleteRenderbuffers(4, rbs);
    glDeleteTextures(7, texs);
  }
};

static void require_complete(GLuint fbo, const char* what) {
  if (glCheckNamedFramebufferStatus(fbo, GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
    throw std::runtime_error(std::string("framebuffer incomplete: ") + what);
}

Renderer::Renderer()
    : overlay_(std::make_unique<Overlay>()),
      background_("background", sky_vertex_glsl(), background_fragment_glsl()),
      lines_("lines", line_vertex_glsl(), line_geometry_glsl(), line_fragment_glsl()),
      probe_("shadow probe", surface_vertex_glsl(), shadow_probe_fragment_glsl()),
      gbuffer_("G-buffer", surface_vertex_glsl(), gbuffer_fragment_glsl()),
      coverage_copy_("MSAA coverage copy", surface_vertex_glsl(), coverage_copy_fragment_glsl()) {
  glCreateVertexArrays(1, &empty_vao_);
}

Renderer::~Renderer() { glDeleteVertexArrays(1, &empty_vao_); }

void Renderer::set_surface(const SurfaceMesh& surface) {
  surface_ = surface;
  auto_scale_.clear();
  if (surface_.normals.size() != surface_.positions.size()) compute_vertex_normals(surface_);
  bounds_ = surface_.bounds();
  surface_gpu_.upload(surface_);
  closed_ = closed_orientation(surface_);
  ++surface_version_;
  place_ground(bounds_);
}

void Renderer::set_vertex_rgb(const std::vector<glm::vec3>& rgb) {
  surface_.vertex_rgb = rgb;
  surface_gpu_.update_rgb(surface_.vertex_rgb);
}

void Renderer::place_ground(const Bounds& b) {
  frame_bounds_ = b;
  float r = std::max(b.radius(), 1e-6f);
  ground_center_ = glm::vec3(b.center().x, b.min.y - 1e-3f * r, b.center().z);
  ground_radius_ = 4.0f * r;
  // The disc in two parts: a polygon inside radius 0.55 R, where the rim fade has not
  // begun (opaque: drawn before the background, which then skips it), and the ring from
  // there to a polygon around radius R, where the fade reaches 0 (blended over it).
  const int n = 48;
  float inner = 0.55f * ground_radius_, outer = ground_radius_ / std::cos(float(M_PI) / n);
  SurfaceMesh g;
  g.positions.push_back(ground_center_);
  for (int i = 0; i < n; ++i) {
    float a = 2.0f * float(M_PI) * float(i) / float(n);
    glm::vec3 d(std::cos(a), 0.0f, std::sin(a));
    g.positions.push_back(ground_center_ + inner * d);
    g.positions.push_back(ground_center_ + outer * d);
  }
  g.normals.assign(g.positions.size(), glm::vec3(0, 1, 0));
  auto in = [&](int i) { return std::uint32_t(1 + 2 * (i % n)); };
  for (int i = 0; i < n; ++i) g.triangles.insert(g.triangles.end(), {0u, in(i), in(i + 1)});
  for (int i = 0; i < n; ++i)
    g.triangles.insert(g.triangles.end(), {in(i), in(i) + 1, in(i + 1) + 1, in(i), in(i + 1) + 1, in(i + 1)});
  ground_inner_indices_ = 3 * n;
  ground_gpu_.upload(g);
}

void Renderer::set_cage(const LineSet& cage) {
  cage_gpu_.upload(cage);
  // Frame and ground the union of surface and cage: the cage may reach further out.
  Bounds b = bounds_;
  for (const auto& p : cage.positions) b.min = glm::min(b.min, p), b.max = glm::max(b.max, p);
  if (!cage.positions.empty()) place_ground(b);
}
void Renderer::set_wire(const LineSet& wire) { wire_gpu_.upload(wire); }
void Renderer::set_marks(const std::vector<MarkLines>& marks) {
  marks_.resize(marks.size());
  for (size_t i = 0; i < marks.size(); ++i) {
    if (!marks_[i].gpu) marks_[i].gpu = std::make_unique<GpuMesh>();
    marks_[i].gpu->upload(marks[i].lines);
    marks_[i].color = marks[i].color, marks_[i].with_cage = marks[i].with_cage, marks_[i].on_top = marks[i].on_top;
  }
}
void Renderer::set_environment(const EnvMap& map, const EnvLightingOptions& opts) { env_.load(map, opts); }

Bounds Renderer::ground_bounds() const {
  Bounds b;
  b.min = ground_center_ - glm::vec3(ground_radius_, 0.0f, ground_radius_);
  b.max = ground_center_ + glm::vec3(ground_radius_, 0.0f, ground_radius_);
  return b;
}

float Renderer::exposure_factor(const RenderSettings& s) const {
  if (!s.auto_exposure || s.shading == Shading::Curvature) return 1.0f;
  auto luminance = [](const glm::vec3& c) { return 0.2126f * c.r + 0.7152f * c.g + 0.0722f * c.b; };
  const RenderSettings defaults;
  const EnvLighting none;  // the default sky
  const float e_default =
      luminance(none.irradiance_up()) + defaults.light_intensity * std::max(defaults.to_light().y, 0.0f);
  // PRT: the transferred lighting's own irradiance where it is not the environment's (lights).
  const glm::vec3 sky = s.shading == Shading::Prt && s.prt_irradiance_up ? *s.prt_irradiance_up : env_.irradiance_up();
  const float e = luminance(sky) * s.env_intensity + s.light_intensity * std::max(s.to_light().y, 0.0f);
  if (!(e > 0.0f) || !std::isfinite(e)) return 1.0f;
  return std::clamp(e_default / e, 1e-3f, 1e3f);
}

ColorScale Renderer::auto_field_scale(bool log, double percentile) const {
  const auto key = std::make_pair(log, percentile);
  auto found = auto_scale_.find(key);
  if (found != auto_scale_.end()) return found->second;
  ScaleOptions o;
  o.symmetric = surface_.field_signed;
  o.log = log;
  o.percentile = percentile;  // by area, as in `curvature`
  const ColorScale scale =
      !surface_.field_by_area.empty()
          ? make_area_color_scale(surface_.field_by_area, o)
          : make_color_scale(std::vector<double>(surface_.field.begin(), surface_.field.end()), o,
                             vertex_areas(surface_));
  return auto_scale_.emplace(key, scale).first->second;
}

ColorMap Renderer::color_map(const RenderSettings& s) const {
  return s.color_map ? *s.color_map : surface_.field_signed ? ColorMap::CoolWarm : ColorMap::Viridis;
}

ShadingModule& Renderer::module_for(Shading s) {
  auto found = modules_.find(s);
  if (found != modules_.end()) return *found->second;
  std::unique_ptr<ShadingModule> m;
  switch (s) {
    case Shading::Phong:
      m = std::make_unique<BlinnPhongShading>();
      break;
    case Shading::Curvature:
      m = std::make_unique<CurvatureShading>();
      break;
    case Shading::Env:
      m = std::make_unique<EnvShading>();
      break;
    case Shading::Mirror:
      m = std::make_unique<MirrorShading>();
      break;
    case Shading::Prt:
      m = std::make_unique<PrtShading>();
      break;
  }
  return *(modules_[s] = std::move(m));
}

ShaderProgram& Renderer::program_for(Shading s, const SurfaceVariant& v) {
  int key =
      ((((int(s) * 2 + v.surface_kind) * 4 + v.shadow_mode) * 2 + v.env_loaded) * 2 + v.ground_baked) * 2 + v.deferred;
  auto it = programs_.find(key);
  if (it != programs_.end()) return it->second;
  ShadingModule& m = module_for(s);
  // The deferred pass draws a full-screen triangle (depth 1: passes where the object is).
  ShaderProgram p(m.name() + (v.surface_kind == 1 ? " (ground)"
                              : v.deferred        ? " (deferred)"
                                                  : ""),
                  v.deferred ? background_vertex_glsl() : surface_vertex_glsl(), surface_fragment_glsl(m, v));
  return programs_.emplace(key, std::move(p)).first->second;
}

void Renderer::ensure_targets(int w, int h, int samples) {
  if (w <= 0 || h <= 0) throw std::runtime_error("image size must be positive");
  GLint max_samples = 1;
  glGetIntegerv(GL_MAX_SAMPLES, &max_samples);
  samples = std::clamp(samples, 1, std::max(1, int(max_samples)));
  if (targets_ && targets_->width == w && targets_->height == h && targets_->samples == samples) return;
  targets_ = std::make_unique<Targets>();
  Targets& t = *targets_;
  t.width = w, t.height = h, t.samples = samples;
  int ms = samples > 1 ? samples : 0;
  glCreateRenderbuffers(1, &t.msaa_color);
  glNamedRenderbufferStorageMultisample(t.msaa_color, ms, GL_RGBA16F, w, h);
  glCreateRenderbuffers(1, &t.msaa_depth);
  glNamedRenderbufferStorageMultisample(t.msaa_depth, ms, GL_DEPTH_COMPONENT24, w, h);
  glCreateFramebuffers(1, &t.msaa_fbo);
  glNamedFramebufferRenderbuffer(t.msaa_fbo, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, t.msaa_color);
  glNamedFramebufferRenderbuffer(t.msaa_fbo, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, t.msaa_depth);
  require_complete(t.msaa_fbo, "multisampled HDR");

  auto color_target = [&](GLuint& fbo, GLuint& tex, GLenum format) {
    glCreateTextures(GL_TEXTURE_2D, 1, &tex);
    glTextureStorage2D(tex, 1, format, w, h);
    glTextureParameteri(tex, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glTextureParameteri(tex, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    glCreateFramebuffers(1, &fbo);
    glNamedFramebufferTexture(fbo, GL_COLOR_ATTACHMENT0, tex, 0);
  };
  color_target(t.resolve_fbo, t.resolve_tex, GL_RGBA16F);
  require_complete(t.resolve_fbo, "HDR resolve");
  color_target(t.ldr_fbo, t.ldr_tex, GL_SRGB8_ALPHA8);  // 8-bit sRGB (tone_map.h)
  require_complete(t.ldr_fbo, "8-bit output");
  color_target(t.probe_fbo, t.probe_tex, GL_RGBA32F);
  glCreateRenderbuffers(1, &t.probe_depth);
  glNamedRenderbufferStorage(t.probe_depth, GL_DEPTH_COMPONENT24, w, h);
  glNamedFramebufferRenderbuffer(t.probe_fbo, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, t.probe_depth);
  require_complete(t.probe_fbo, "shadow probe");

  auto texture = [&](GLuint& tex, GLenum format) {
    glCreateTextures(GL_TEXTURE_2D, 1, &tex);
    glTextureStorage2D(tex, 1, format, w, h);
    glTextureParameteri(tex, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glTextureParameteri(tex, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  };
  texture(t.gbuf_pos, GL_RGBA32F);
  texture(t.gbuf_normal, GL_RGBA16F);
  texture(t.gbuf_rgb, GL_RGBA16F);
  glCreateFramebuffers(1, &t.gbuf_fbo);
  glNamedFramebufferTexture(t.gbuf_fbo, GL_COLOR_ATTACHMENT0, t.gbuf_pos, 0);
  glNamedFramebufferTexture(t.gbuf_fbo, GL_COLOR_ATTACHMENT1, t.gbuf_normal, 0);
  glNamedFramebufferTexture(t.gbuf_fbo, GL_COLOR_ATTACHMENT2, t.gbuf_rgb, 0);
  const GLenum all3[3] = {GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1, GL_COLOR_ATTACHMENT2};
  glNamedFramebufferDrawBuffers(t.gbuf_fbo, 3, all3);
  GLuint depth = t.msaa_depth;  // single-sample: the HDR pass tests against the G-buffer's depth
  if (samples > 1) {
    glCreateRenderbuffers(1, &t.gbuf_depth);
    glNamedRenderbufferStorage(t.gbuf_depth, GL_DEPTH_COMPONENT24, w, h);
    depth = t.gbuf_depth;
    texture(t.object_tex, GL_RGBA16F);
    glCreateFramebuffers(1, &t.object_fbo);
    glNamedFramebufferTexture(t.object_fbo, GL_COLOR_ATTACHMENT0, t.object_tex, 0);
    glNamedFramebufferRenderbuffer(t.object_fbo, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth);
    require_complete(t.object_fbo, "object colour");
  }
  glNamedFramebufferRenderbuffer(t.gbuf_fbo, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth);
  require_complete(t.gbuf_fbo, "G-buffer");
}

void Renderer::update_shadow_map(const RenderSettings& s) {
  // Before any pass is set up: drawing the map changes the bound framebuffer and program.
  if (s.shadows.mode != ShadowMode::None && !surface_gpu_.empty())
    shadow_.update(surface_gpu_, surface_version_, bounds_, ground_bounds(), s.to_light(), s.shadows, closed_);
}

bool Renderer::update_ground_bake(const RenderSettings& s, bool map_redrawn) {
  bool moving = map_redrawn && map_redrawn_last_frame_;
  map_redrawn_last_frame_ = map_redrawn;
  if (s.shadows.mode == ShadowMode::None || surface_gpu_.empty() || !s.show_ground || s.ground_bake_size <= 0)
    return false;
  // While the light moves frame after frame, filtering the visible ground per pixel costs
  // less than re-baking the whole texture every frame; the first still frame bakes.
  if (moving) return false;
  ground_bake_.update(shadow_, s.shadows, bounds_, s.to_light(), ground_center_, ground_radius_, s.ground_bake_size);
  return true;
}

float view_aspect(const RenderSettings& s) {
  const bool bar = s.shading == Shading::Curvature && s.show_color_bar;
  const int margin = bar ? color_bar_margin(s.width, s.height, s.field_label) : 0;
  return float(std::max(s.width - margin - std::max(s.view_left_px, 0), 1)) / float(s.height);
}

// The frame's projection (aspect: the frame's). With the curvature colour bar the view fills
// the part of the frame left of the bar's margin band: the camera's projection for that part's
// aspect, mapped off-axis into it (clip x' = f x + (f - 1) w, f its share of the width), and
// shrunk about its centre where the camera was fitted to a wider aspect than the part's, so
// that what the camera framed stays out of the band.
static glm::mat4 frame_projection(const Camera& camera, const RenderSettings& s, float aspect) {
  const float view = view_aspect(s);
  if (view >= aspect) return camera.projection(aspect);
  const float f = view / aspect, shrink = std::min(1.0f, view / std::max(camera.aspect, 1e-3f));
  const float left = 2.0f * float(std::max(s.view_left_px, 0)) / float(std::max(s.width, 1));  // in NDC
  glm::mat4 to_part(1.0f);
  to_part[0][0] = f * shrink, to_part[1][1] = shrink, to_part[3][0] = f - 1.0f + left;
  return to_part * camera.projection(view);
}

glm::mat4 view_projection(const Camera& camera, const RenderSettings& s) {
  return frame_projection(camera, s, float(s.width) / float(std::max(s.height, 1))) * camera.view();
}

void Renderer::set_common(ShaderProgram& p, const Camera& camera, const RenderSettings& s, float aspect) {
  p.set("u_view_proj", frame_projection(camera, s, aspect) * camera.view());
  p.set("u_eye", camera.eye());
  p.set("u_to_light", s.to_light());
  p.set("u_light_radiance", glm::vec3(s.light_intensity));
  p.set("u_albedo", s.albedo);
  p.set("u_roughness", std::clamp(s.roughness, 0.02f, 1.0f));
  p.set("u_ground_center", ground_center_);
  p.set("u_ground_sky", s.shading == Shading::Prt && s.prt_irradiance_up ? glm::vec4(*s.prt_irradiance_up, 1.0f)
                                                                         : glm::vec4(0.0f));
  p.set("u_ground_radius", ground_radius_);
  p.set("u_ground_albedo", s.ground_albedo);
  if (s.shadows.mode != ShadowMode::None && !surface_gpu_.empty()) {
    shadow_.bind(p, 0, s.shadows);
  } else {
    p.set("u_shadow_mode", 0);
  }
  // Samplers of different types must never share a unit, even when unused.
  p.set("u_shadow_cmp", 0);
  p.set("u_shadow_raw", 1);
  p.set("u_shadow_noise", ShadowMap::kNoiseUnit);
}

void Renderer::draw_object(ShaderProgram& surf, const Camera& camera, const RenderSettings& s, float aspect,
                           bool offset) {
  Targets& t = *targets_;
  auto polygon_offset = [&](bool on) {
    if (!on) return glDisable(GL_POLYGON_OFFSET_FILL);
    glEnable(GL_POLYGON_OFFSET_FILL);  // keeps wireframe and cage lines on top
    glPolygonOffset(1.0f, 1.0f);
  };
  auto shade_uniforms = [&]() {
    surf.use();
    set_common(surf, camera, s, aspect);
    env_.bind(surf, 2, glm::radians(s.env_rotation_deg), s.env_intensity);
    modules_[s.shading]->set_uniforms(surf);
  };
  // A closed mesh seen from outside its box: back faces are hidden, skip them (llvmpipe
  // rasterises and, with MSAA, shades every fragment of them otherwise).
  glm::vec3 e = camera.eye(), pad = 1e-3f * (bounds_.max - bounds_.min);
  bool outside = glm::any(glm::lessThan(e, bounds_.min - pad)) || glm::any(glm::greaterThan(e, bounds_.max + pad));
  auto draw_surface = [&]() {
    if (closed_ != 0 && outside) {
      glEnable(GL_CULL_FACE);
      glCullFace(closed_ > 0 ? GL_BACK : GL_FRONT);
    }
    polygon_offset(offset);
    surface_gpu_.draw();
    polygon_offset(false);
    glDisable(GL_CULL_FACE);
  };
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LEQUAL);
  glDepthMask(GL_TRUE);
  if (!s.deferred_shading) {
    shade_uniforms();
    draw_surface();
    return;
  }
  // 1. G-buffer, single-sample. Only the MSAA coverage copy reads it where the object is
  // not: there it must say so (a far-away point); the shading pass reads object pixels only.
  glBindFramebuffer(GL_FRAMEBUFFER, t.gbuf_fbo);
  if (t.samples > 1) {
    const float far_point[4] = {1e30f, 1e30f, 1e30f, 0.0f};
    glClearBufferfv(GL_COLOR, 0, far_point);
    glClear(GL_DEPTH_BUFFER_BIT);  // else shared with the HDR target, cleared
  }
  gbuffer_.use();
  gbuffer_.set("u_view_proj", frame_projection(camera, s, aspect) * camera.view());
  gbuffer_.set("u_eye", camera.eye());  // with u_shadow_light: the triangle's facing (shadow_map.h)
  gbuffer_.set("u_shadow_light", glm::normalize(s.to_light()));
  draw_surface();
  // 2. Shade once per pixel where the G-buffer has the object (depth < 1).
  glBindFramebuffer(GL_FRAMEBUFFER, t.samples > 1 ? t.object_fbo : t.msaa_fbo);
  glDepthFunc(GL_GREATER);
  glDepthMask(GL_FALSE);
  shade_uniforms();
  glBindTextureUnit(3, t.gbuf_pos);
  glBindSampler(3, 0);
  glBindTextureUnit(4, t.gbuf_normal);
  glBindSampler(4, 0);
  glBindTextureUnit(8, t.gbuf_rgb);
  glBindSampler(8, 0);
  surf.set("u_gbuf_pos", 3);
  surf.set("u_gbuf_normal", 4);
  surf.set("u_gbuf_rgb", 8);
  glBindVertexArray(empty_vao_);
  glDrawArrays(GL_TRIANGLES, 0, 3);
  glBindVertexArray(0);
  glDepthFunc(GL_LEQUAL);
  glDepthMask(GL_TRUE);
  if (t.samples == 1) return;
  // 3. MSAA: rasterise the object again for its sample coverage, copying per-pixel colours.
  glBindFramebuffer(GL_FRAMEBUFFER, t.msaa_fbo);
  coverage_copy_.use();
  coverage_copy_.set("u_view_proj", frame_projection(camera, s, aspect) * camera.view());
  coverage_copy_.set("u_eye", camera.eye());
  glBindTextureUnit(7, t.object_tex);
  glBindSampler(7, 0);
  coverage_copy_.set("u_gbuf_pos", 3);
  coverage_copy_.set("u_object_color", 7);
  draw_surface();
}

void Renderer::render(const Camera& camera, const RenderSettings& s) {
  ensure_targets(s.width, s.height, s.samples);
  Targets& t = *targets_;
  float aspect = float(s.width) / float(s.height);
  glm::mat4 view_proj = frame_projection(camera, s, aspect) * camera.view();
  float env_rot = glm::radians(s.env_rotation_deg);

  // Before binding: may compile. Shadow mode as set_common() binds it.
  int shadow_mode = s.shadows.mode != ShadowMode::None && !surface_gpu_.empty() ? int(s.shadows.mode) : 0;
  SurfaceVariant ov;
  ov.shadow_mode = shadow_mode, ov.env_loaded = env_.loaded() ? 1 : 0, ov.deferred = s.deferred_shading ? 1 : 0;
  int redraws = shadow_.redraw_count();
  update_shadow_map(s);
  SurfaceVariant gv = ov;
  gv.surface_kind = 1, gv.deferred = 0, gv.ground_baked = update_ground_bake(s, shadow_.redraw_count() != redraws);
  ShaderProgram& surf = program_for(s.shading, ov);
  ShaderProgram* ground = s.show_ground ? &program_for(s.shading, gv) : nullptr;
  glBindFramebuffer(GL_FRAMEBUFFER, t.msaa_fbo);
  glViewport(0, 0, s.width, s.height);
  glDepthMask(GL_TRUE);
  glClearDepth(1.0);
  glClear(GL_DEPTH_BUFFER_BIT);
  glDisable(GL_CULL_FACE);
  if (t.samples > 1) glEnable(GL_MULTISAMPLE);

  // Object, the ground's opaque middle, the background where neither is (at 1 sample a
  // pixel the depth test skips its shading there), the ground's fading ring, overlay lines.
  if (s.shading == Shading::Curvature) {
    auto* c = static_cast<CurvatureShading*>(&module_for(s.shading));
    if (c->map() != color_map(s)) c->set_map(color_map(s));
    c->scale = field_scale(s);
  }
  bool lines = (s.show_wire && !wire_gpu_.empty()) || (s.show_cage && !cage_gpu_.empty());
  for (const Mark& m : marks_) lines = lines || (!m.gpu->empty() && (s.show_cage || !m.with_cage));
  draw_object(surf, camera, s, aspect, lines);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LEQUAL);
  glDepthMask(GL_TRUE);
  if (lines) {
    glEnable(GL_POLYGON_OFFSET_FILL);
    glPolygonOffset(1.0f, 1.0f);
  }
  if (ground) {
    ground->use();
    set_common(*ground, camera, s, aspect);
    env_.bind(*ground, 2, env_rot, s.env_intensity);
    modules_[s.shading]->set_uniforms(*ground);
    if (gv.ground_baked) ground_bake_.bind(*ground, 5);
    ground_gpu_.draw_range(0, ground_inner_indices_);
  }
  glDisable(GL_POLYGON_OFFSET_FILL);
  glDepthMask(GL_FALSE);
  background_.use();
  bool show_env = env_.loaded() && s.show_background_env && s.shading != Shading::Curvature;
  background_.set("u_show_env", show_env ? 1 : 0);
  // One background for every shading: curvature frames are tone-mapped linearly, so they get the
  // filmic image of the same colour (the sheet's panels then share one background).
  const glm::vec3 flat(0.16f, 0.17f, 0.19f);
  background_.set("u_flat_color", s.tone_map.curve == ToneMapCurve::Linear
                                      ? glm::vec3(aces_narkowicz(flat.x), aces_narkowicz(flat.y), aces_narkowicz(flat.z))
                                      : flat);
  background_.set("u_inv_view_proj", glm::inverse(view_proj));
  background_.set("u_eye", camera.eye());
  env_.bind(background_, 2, env_rot, s.env_intensity);
  glBindVertexArray(empty_vao_);
  glDrawArrays(GL_TRIANGLES, 0, 3);  // at depth 1: only where nothing was drawn
  glBindVertexArray(0);
  glDepthMask(GL_TRUE);
  if (ground) {
    ground->use();
    if (lines) glEnable(GL_POLYGON_OFFSET_FILL);
    glEnable(GL_BLEND);
    glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
    ground_gpu_.draw_range(ground_inner_indices_, ground_gpu_.index_count());
    glDisable(GL_BLEND);
  }
  glDisable(GL_POLYGON_OFFSET_FILL);
  if (lines) {
    lines_.use();
    lines_.set("u_view_proj", view_proj);
    lines_.set("u_viewport", glm::vec2(float(s.width), float(s.height)));
    glEnable(GL_BLEND);
    glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
    if (s.show_wire) {  // fades below kWireFadePixels on screen (docs/RENDERING.md, Levels and cage)
      lines_.set("u_fade_px", s.line_fade ? kWireFadePixels : 0.0f);
      lines_.set("u_color", glm::vec3(0.02f, 0.02f, 0.025f));
      wire_gpu_.draw();
    }
    if (s.show_cage) {
      lines_.set("u_fade_px", s.line_fade ? kCageFadePixels : 0.0f);
      lines_.set("u_color", glm::vec3(1.0f, 0.35f, 0.05f));
      cage_gpu_.draw();
    }
    for (const Mark& m : marks_) {  // tags and pick marker: full opacity, after the cage
      if (m.gpu->empty() || (m.with_cage && !s.show_cage)) continue;
      if (m.on_top) glDisable(GL_DEPTH_TEST);
      lines_.set("u_fade_px", 0.0f);
      lines_.set("u_color", m.color);
      m.gpu->draw();
      if (m.on_top) glEnable(GL_DEPTH_TEST);
    }
    glDisable(GL_BLEND);
  }
  glDepthMask(GL_TRUE);

  // Resolve MSAA, tone map to 8 bits, then 2D overlays.
  glBlitNamedFramebuffer(t.msaa_fbo, t.resolve_fbo, 0, 0, s.width, s.height, 0, 0, s.width, s.height,
                         GL_COLOR_BUFFER_BIT, GL_NEAREST);
  glBindFramebuffer(GL_FRAMEBUFFER, t.ldr_fbo);
  ToneMapSettings tm = s.tone_map;
  tm.exposure *= exposure_factor(s);
  tone_map_.draw(t.resolve_tex, tm);
  if (s.shading == Shading::Curvature && s.show_color_bar) {
    overlay_->draw(color_bar_on_image(s.width, s.height, color_map(s), field_scale(s), s.field_label));
  }
  if (!s.caption.empty()) {
    // Fitted to the view's width (left of a colour bar's margin): smaller, then cut with an ellipsis.
    const float px0 = label_text_size(s.width, s.height), pad = std::round(0.4f * px0);
    const float room = view_aspect(s) * float(s.height) - 2.0f * pad;
    const FittedText cap = fit_text(s.caption, px0, std::max(room, 1.0f));
    overlay_->rect(0, 0, Overlay::text_width(cap.text, cap.px) + 2.0f * pad, Overlay::text_height(cap.px) + 2.0f * pad,
                   glm::vec4(1, 1, 1, 0.7f));
    overlay_->text(pad, pad, cap.text, cap.px, glm::vec4(0.05f, 0.05f, 0.05f, 1));
  }
  overlay_->flush(s.width, s.height);
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  check_gl("Renderer::render");
}

// glReadPixels, not glGetTextureImage: on Mesa 22 llvmpipe the latter can return a render
// target's tiles before pending rendering has landed in them.
static void read_pixels(GLuint fbo, int w, int h, GLenum format, GLenum type, void* out) {
  GLint prev = 0;
  glGetIntegerv(GL_READ_FRAMEBUFFER_BINDING, &prev);
  glBindFramebuffer(GL_READ_FRAMEBUFFER, fbo);
  glReadBuffer(GL_COLOR_ATTACHMENT0);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, w, h, format, type, out);
  glBindFramebuffer(GL_READ_FRAMEBUFFER, GLuint(prev));
}

Image Renderer::read_image() const {
  if (!targets_) throw std::runtime_error("read_image before render");
  const Targets& t = *targets_;
  Image img(t.width, t.height);
  std::vector<std::uint8_t> rows(img.rgba.size());
  read_pixels(t.ldr_fbo, t.width, t.height, GL_RGBA, GL_UNSIGNED_BYTE, rows.data());
  size_t stride = size_t(t.width) * 4;
  for (int y = 0; y < t.height; ++y)
    std::copy_n(&rows[size_t(t.height - 1 - y) * stride], stride, &img.rgba[size_t(y) * stride]);
  return img;
}

FloatImage Renderer::read_hdr() const {
  if (!targets_) throw std::runtime_error("read_hdr before render");
  const Targets& t = *targets_;
  FloatImage img;
  img.width = t.width, img.height = t.height;
  std::vector<float> rows(size_t(t.width) * t.height * 3);
  read_pixels(t.resolve_fbo, t.width, t.height, GL_RGB, GL_FLOAT, rows.data());
  img.rgb.resize(rows.size());
  size_t stride = size_t(t.width) * 3;
  for (int y = 0; y < t.height; ++y)
    std::copy_n(&rows[size_t(t.height - 1 - y) * stride], stride, &img.rgb[size_t(y) * stride]);
  return img;
}

void Renderer::blit_to(unsigned fbo, int w, int h) const {
  if (!targets_) return;
  glBlitNamedFramebuffer(targets_->ldr_fbo, fbo, 0, 0, targets_->width, targets_->height, 0, 0, w, h,
                         GL_COLOR_BUFFER_BIT, GL_LINEAR);
}

ShadowProbe Renderer::probe_ground_shadows(const Camera& camera, const RenderSettings& s, bool with_object) {
  ensure_targets(s.width, s.height, s.samples);
  Targets& t = *targets_;
  float aspect = float(s.width) / float(s.height);
  update_shadow_map(s);
  ShadowProbe out;
  out.width = s.width, out.height = s.height;
  // Output 0: ground visibility; 1: visibility on object and ground; 2: normals.
  auto pass = [&](int output, std::vector<glm::vec4>& dst) {
    glBindFramebuffer(GL_FRAMEBUFFER, t.probe_fbo);
    glViewport(0, 0, s.width, s.height);
    const float clear[4] = {0, 0, 0, ShadowProbe::kBackground};
    glClearBufferfv(GL_COLOR, 0, clear);
    glDepthMask(GL_TRUE);
    glClear(GL_DEPTH_BUFFER_BIT);
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LEQUAL);
    glDisable(GL_BLEND);
    probe_.use();
    set_common(probe_, camera, s, aspect);
    probe_.set("u_probe_output", output);
    probe_.set("u_surface_kind", 0);
    surface_gpu_.draw();
    probe_.set("u_surface_kind", 1);
    ground_gpu_.draw();
    std::vector<glm::vec4> rows(size_t(s.width) * s.height);
    read_pixels(t.probe_fbo, s.width, s.height, GL_RGBA, GL_FLOAT, rows.data());
    dst.resize(rows.size());
    for (int y = 0; y < s.height; ++y)
      std::copy_n(&rows[size_t(s.height - 1 - y) * s.width], s.width, &dst[size_t(y) * s.width]);
  };
  pass(with_object ? 1 : 0, out.pixels);
  if (with_object) pass(2, out.normals);
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  check_gl("Renderer::probe_ground_shadows");
  return out;
}

}  // namespace subdiv::render
