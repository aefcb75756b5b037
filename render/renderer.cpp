#include "render/renderer.h"

#include "render/blinn_phong.h"
#include "render/color_bar.h"
#include "render/curvature_shading.h"
#include "render/env_shading.h"
#include "render/gl_context.h"
#include "render/overlay.h"
#include "render/surface_shader.h"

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
  ~Targets() {
    GLuint fbos[] = {msaa_fbo, resolve_fbo, ldr_fbo, probe_fbo};
    GLuint rbs[] = {msaa_color, msaa_depth, probe_depth};
    GLuint texs[] = {resolve_tex, ldr_tex, probe_tex};
    glDeleteFramebuffers(4, fbos);
    glDeleteRenderbuffers(3, rbs);
    glDeleteTextures(3, texs);
  }
};

static void require_complete(GLuint fbo, const char* what) {
  if (glCheckNamedFramebufferStatus(fbo, GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
    throw std::runtime_error(std::string("framebuffer incomplete: ") + what);
}

Renderer::Renderer()
    : overlay_(std::make_unique<Overlay>()),
      background_("background", background_vertex_glsl(), background_fragment_glsl()),
      lines_("lines", line_vertex_glsl(), line_fragment_glsl()),
      probe_("shadow probe", surface_vertex_glsl(), shadow_probe_fragment_glsl()) {
  glCreateVertexArrays(1, &empty_vao_);
}

Renderer::~Renderer() { glDeleteVertexArrays(1, &empty_vao_); }

void Renderer::set_surface(const SurfaceMesh& surface) {
  surface_ = surface;
  if (surface_.normals.size() != surface_.positions.size()) compute_vertex_normals(surface_);
  bounds_ = surface_.bounds();
  surface_gpu_.upload(surface_);
  ++surface_version_;
  place_ground(bounds_);
}

void Renderer::place_ground(const Bounds& b) {
  frame_bounds_ = b;
  float r = std::max(b.radius(), 1e-6f);
  ground_center_ = glm::vec3(b.center().x, b.min.y - 1e-3f * r, b.center().z);
  ground_radius_ = 4.0f * r;
  SurfaceMesh g;
  for (int i = 0; i < 4; ++i)
    g.positions.push_back(ground_center_ + glm::vec3((i & 1) ? ground_radius_ : -ground_radius_, 0.0f,
                                                     (i & 2) ? ground_radius_ : -ground_radius_));
  g.normals.assign(4, glm::vec3(0, 1, 0));
  g.triangles = {0, 2, 3, 0, 3, 1};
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
void Renderer::set_environment(const EnvMap& map, const EnvLightingOptions& opts) { env_.load(map, opts); }

Bounds Renderer::ground_bounds() const {
  Bounds b;
  b.min = ground_center_ - glm::vec3(ground_radius_, 0.0f, ground_radius_);
  b.max = ground_center_ + glm::vec3(ground_radius_, 0.0f, ground_radius_);
  return b;
}

FieldRange Renderer::auto_field_range() const { return robust_range(surface_.field, 0.05f, true); }

ShadingModule& Renderer::module_for(Shading s) {
  auto found = modules_.find(s);
  if (found != modules_.end()) return *found->second;
  std::unique_ptr<ShadingModule> m;
  switch (s) {
    case Shading::Phong: m = std::make_unique<BlinnPhongShading>(); break;
    case Shading::Curvature: m = std::make_unique<CurvatureShading>(); break;
    case Shading::Env: m = std::make_unique<EnvShading>(); break;
    case Shading::Mirror: m = std::make_unique<MirrorShading>(); break;
  }
  return *(modules_[s] = std::move(m));
}

ShaderProgram& Renderer::program_for(Shading s, int surface_kind, int shadow_mode, int env_loaded) {
  int key = ((int(s) * 2 + surface_kind) * 4 + shadow_mode) * 2 + env_loaded;
  auto it = programs_.find(key);
  if (it != programs_.end()) return it->second;
  ShadingModule& m = module_for(s);
  SurfaceVariant v;
  v.surface_kind = surface_kind, v.shadow_mode = shadow_mode, v.env_loaded = env_loaded;
  ShaderProgram p(m.name() + (surface_kind == 1 ? " (ground)" : ""), surface_vertex_glsl(),
                  surface_fragment_glsl(m, v));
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
  color_target(t.ldr_fbo, t.ldr_tex, GL_RGBA8);
  require_complete(t.ldr_fbo, "8-bit output");
  color_target(t.probe_fbo, t.probe_tex, GL_RGBA32F);
  glCreateRenderbuffers(1, &t.probe_depth);
  glNamedRenderbufferStorage(t.probe_depth, GL_DEPTH_COMPONENT24, w, h);
  glNamedFramebufferRenderbuffer(t.probe_fbo, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, t.probe_depth);
  require_complete(t.probe_fbo, "shadow probe");
}

void Renderer::update_shadow_map(const RenderSettings& s) {
  // Before any pass is set up: drawing the map changes the bound framebuffer and program.
  if (s.shadows.mode != ShadowMode::None && !surface_gpu_.empty())
    shadow_.update(surface_gpu_, surface_version_, bounds_, ground_bounds(), s.to_light(), s.shadows);
}

void Renderer::set_common(ShaderProgram& p, const Camera& camera, const RenderSettings& s, float aspect) {
  p.set("u_view_proj", camera.projection(aspect) * camera.view());
  p.set("u_eye", camera.eye());
  p.set("u_to_light", s.to_light());
  p.set("u_light_radiance", glm::vec3(s.light_intensity));
  p.set("u_albedo", s.albedo);
  p.set("u_roughness", std::clamp(s.roughness, 0.02f, 1.0f));
  p.set("u_ground_center", ground_center_);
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
}

void Renderer::render(const Camera& camera, const RenderSettings& s) {
  ensure_targets(s.width, s.height, s.samples);
  Targets& t = *targets_;
  float aspect = float(s.width) / float(s.height);
  glm::mat4 view_proj = camera.projection(aspect) * camera.view();
  float env_rot = glm::radians(s.env_rotation_deg);

  // Before binding: may compile. Shadow mode as set_common() binds it.
  int shadow_mode = s.shadows.mode != ShadowMode::None && !surface_gpu_.empty() ? int(s.shadows.mode) : 0;
  int env_loaded = env_.loaded() ? 1 : 0;
  ShaderProgram& surf = program_for(s.shading, 0, shadow_mode, env_loaded);
  ShaderProgram* ground = s.show_ground ? &program_for(s.shading, 1, shadow_mode, env_loaded) : nullptr;
  update_shadow_map(s);
  glBindFramebuffer(GL_FRAMEBUFFER, t.msaa_fbo);
  glViewport(0, 0, s.width, s.height);
  glDepthMask(GL_TRUE);
  glClearDepth(1.0);
  glClear(GL_DEPTH_BUFFER_BIT);
  glDisable(GL_CULL_FACE);
  if (t.samples > 1) glEnable(GL_MULTISAMPLE);

  // Background.
  glDisable(GL_DEPTH_TEST);
  glDepthMask(GL_FALSE);
  background_.use();
  bool show_env = env_.loaded() && s.show_background_env && s.shading != Shading::Curvature;
  background_.set("u_show_env", show_env ? 1 : 0);
  background_.set("u_flat_color", s.shading == Shading::Curvature ? glm::vec3(0.45f) : glm::vec3(0.16f, 0.17f, 0.19f));
  background_.set("u_inv_view_proj", glm::inverse(view_proj));
  background_.set("u_eye", camera.eye());
  env_.bind(background_, 2, env_rot, s.env_intensity);
  glBindVertexArray(empty_vao_);
  glDrawArrays(GL_TRIANGLES, 0, 3);
  glBindVertexArray(0);

  // Object, then the ground (blended rim), then overlay lines.
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LEQUAL);
  glDepthMask(GL_TRUE);
  surf.use();
  set_common(surf, camera, s, aspect);
  env_.bind(surf, 2, env_rot, s.env_intensity);
  if (s.shading == Shading::Curvature) {
    auto* c = static_cast<CurvatureShading*>(modules_[s.shading].get());
    if (c->map() != s.color_map) c->set_map(s.color_map);
    c->range = s.field_range.min == s.field_range.max ? auto_field_range() : s.field_range;
  }
  modules_[s.shading]->set_uniforms(surf);
  surf.set("u_surface_kind", 0);
  bool lines = (s.show_wire && !wire_gpu_.empty()) || (s.show_cage && !cage_gpu_.empty());
  if (lines) {
    glEnable(GL_POLYGON_OFFSET_FILL);
    glPolygonOffset(1.0f, 1.0f);
  }
  surface_gpu_.draw();
  if (ground) {
    ground->use();
    set_common(*ground, camera, s, aspect);
    env_.bind(*ground, 2, env_rot, s.env_intensity);
    modules_[s.shading]->set_uniforms(*ground);
    ground->set("u_surface_kind", 1);
    glEnable(GL_BLEND);
    glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
    ground_gpu_.draw();
    glDisable(GL_BLEND);
  }
  glDisable(GL_POLYGON_OFFSET_FILL);
  if (lines) {
    lines_.use();
    lines_.set("u_view_proj", view_proj);
    if (s.show_wire) {
      lines_.set("u_color", glm::vec3(0.02f, 0.02f, 0.025f));
      wire_gpu_.draw();
    }
    if (s.show_cage) {
      lines_.set("u_color", glm::vec3(1.0f, 0.35f, 0.05f));
      cage_gpu_.draw();
    }
  }
  glDepthMask(GL_TRUE);

  // Resolve MSAA, tone map to 8 bits, then 2D overlays.
  glBlitNamedFramebuffer(t.msaa_fbo, t.resolve_fbo, 0, 0, s.width, s.height, 0, 0, s.width, s.height,
                         GL_COLOR_BUFFER_BIT, GL_NEAREST);
  glBindFramebuffer(GL_FRAMEBUFFER, t.ldr_fbo);
  ToneMapSettings tm = s.tone_map;
  tone_map_.draw(t.resolve_tex, tm);
  if (s.shading == Shading::Curvature && s.show_color_bar) {
    FieldRange r = s.field_range.min == s.field_range.max ? auto_field_range() : s.field_range;
    draw_color_bar(*overlay_, s.width, s.height, s.color_map, r, s.field_label);
  }
  if (!s.caption.empty()) {
    float scale = std::max(1.0f, std::floor(float(std::min(s.width, s.height)) / 200.0f));
    overlay_->rect(0, 0, Overlay::text_width(s.caption, scale) + 8.0f * scale, Overlay::text_height(scale) + 8.0f * scale,
                   glm::vec4(1, 1, 1, 0.7f));
    overlay_->text(4.0f * scale, 4.0f * scale, s.caption, scale, glm::vec4(0.05f, 0.05f, 0.05f, 1));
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

ShadowProbe Renderer::probe_ground_shadows(const Camera& camera, const RenderSettings& s) {
  ensure_targets(s.width, s.height, s.samples);
  Targets& t = *targets_;
  float aspect = float(s.width) / float(s.height);
  update_shadow_map(s);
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
  probe_.set("u_surface_kind", 0);
  surface_gpu_.draw();
  probe_.set("u_surface_kind", 1);
  ground_gpu_.draw();
  ShadowProbe out;
  out.width = s.width, out.height = s.height;
  std::vector<glm::vec4> rows(size_t(s.width) * s.height);
  read_pixels(t.probe_fbo, s.width, s.height, GL_RGBA, GL_FLOAT, rows.data());
  out.pixels.resize(rows.size());
  for (int y = 0; y < s.height; ++y)
    std::copy_n(&rows[size_t(s.height - 1 - y) * s.width], s.width, &out.pixels[size_t(y) * s.width]);
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  check_gl("Renderer::probe_ground_shadows");
  return out;
}

}  // namespace subdiv::render
