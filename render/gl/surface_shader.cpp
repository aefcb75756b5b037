#include "render/gl/surface_shader.h"

#include "render/gl/env_lighting.h"
#include "render/gl/ground_bake.h"
#include "render/gl/shadow_map.h"

namespace subdiv::render {

std::string surface_vertex_glsl() {
  return R"(
layout(location = 0) in vec3 a_pos;
layout(location = 1) in vec3 a_normal;
layout(location = 2) in float a_field;
layout(location = 3) in vec3 a_rgb;
uniform mat4 u_view_proj;
out vec3 v_pos;
out vec3 v_normal;
out float v_field;
out vec3 v_rgb;
void main() {
  v_pos = a_pos;
  v_normal = a_normal;
  v_field = a_field;
  v_rgb = a_rgb;
  gl_Position = u_view_proj * vec4(a_pos, 1.0);
}
)";
}

static const char* kVaryings = R"(
in vec3 v_pos;
in vec3 v_normal;
in float v_field;
in vec3 v_rgb;
)";

static const char* kPrelude = R"(
out vec4 frag_color;

struct SurfacePoint { vec3 P; vec3 N; vec3 V; float field; vec3 albedo; float roughness; vec3 rgb; };
uniform vec3 u_to_light, u_light_radiance;
uniform vec3 u_eye;
uniform vec3 u_albedo;
uniform float u_roughness;
uniform int u_surface_kind;       // 0 object, 1 ground
uniform vec3 u_ground_center;
uniform vec4 u_ground_sky;  // w = 1: the ground's sky irradiance (rgb, times u_env_intensity), else env_irradiance_up()
uniform float u_ground_radius;
uniform vec3 u_ground_albedo;
uniform int u_ground_baked;       // 1: key-light visibility from the ground bake
)";

static const char* kKeyLight = R"(
// Key light: energy-normalised Blinn-Phong with Schlick Fresnel; u_light_radiance is the
// irradiance the light delivers at normal incidence. (Tried: the body as a loop of 0 or 1
// trips so blocks facing away skip it, as pcf() does: slower, 35 against 27 CPU-ms.)
vec3 blinn_phong_key(SurfacePoint s) {
  float ndl = dot(s.N, u_to_light);
  if (ndl <= 0.0) return vec3(0.0);
  float vis = key_light_visibility(s.P, s.N);
  if (vis <= 0.0) return vec3(0.0);
  vec3 H = normalize(u_to_light + s.V);
  float a2 = max(s.roughness * s.roughness * s.roughness * s.roughness, 1e-4);
  float shininess = 2.0 / a2 - 2.0;
  float spec = (shininess + 8.0) / (8.0 * 3.14159265) * pow(max(dot(s.N, H), 0.0), shininess);
  float F = 0.04 + 0.96 * pow(1.0 - max(dot(H, s.V), 0.0), 5.0);
  return u_light_radiance * ndl * vis * (s.albedo / 3.14159265 * (1.0 - F) + F * spec);
}
)";
static const char* kShade = R"(
void shade_main() {
  SurfacePoint s;
  s.P = v_pos;
  s.V = normalize(u_eye - v_pos);
  s.field = v_field;
  s.rgb = v_rgb;
  s.roughness = u_roughness;
  if (u_surface_kind == 1) {
    s.N = vec3(0.0, 1.0, 0.0);
    s.albedo = u_ground_albedo;
    float vis = u_ground_baked == 1 ? baked_ground_visibility(s.P) : key_light_visibility(s.P, s.N);
    vec3 sky = u_ground_sky.w > 0.5 ? u_ground_sky.rgb * u_env_intensity : env_irradiance_up();
    vec3 E = sky + u_light_radiance * max(u_to_light.y, 0.0) * vis;
    float rim = 1.0 - smoothstep(0.55, 1.0, length(v_pos.xz - u_ground_center.xz) / u_ground_radius);
    frag_color = vec4(s.albedo / 3.14159265 * E, rim);
    return;
  }
  vec3 N = normalize(v_normal);
  s.N = dot(N, s.V) < 0.0 ? -N : N;  // two-sided: open meshes show their inside
  s.albedo = u_albedo;
  frag_color = vec4(shade_surface(s), 1.0);
}
)";

static const char* kForwardMain = R"(
void main() {
  shadow_facing = shadow_geometric_facing(v_pos, u_eye);
  shade_main();
}
)";

// Deferred: the surface point comes from the G-buffer at this pixel (gbuffer_fragment_glsl).
static const char* kDeferredGlobals = R"(
uniform sampler2D u_gbuf_pos;     // world position, field
uniform sampler2D u_gbuf_normal;  // interpolated normal
uniform sampler2D u_gbuf_rgb;     // per-vertex RGB, interpolated
vec3 v_pos;
vec3 v_normal;
float v_field;
vec3 v_rgb;
)";
static const char* kDeferredMain = R"(
void main() {
  ivec2 px = ivec2(gl_FragCoord.xy);
  vec4 g = texelFetch(u_gbuf_pos, px, 0);
  v_pos = g.xyz;
  v_field = g.w;
  vec4 n = texelFetch(u_gbuf_normal, px, 0);
  v_normal = n.xyz;
  shadow_facing = n.w;  // gbuffer_fragment_glsl()
  v_rgb = texelFetch(u_gbuf_rgb, px, 0).rgb;
  shade_main();
}
)";

static std::string shading_body(const ShadingModule& module) {
  return std::string(kPrelude) + ShadowMap::glsl() + GroundBake::glsl() + EnvLighting::glsl() + kKeyLight +
         module.glsl() + kShade;
}

std::string surface_fragment_glsl(const ShadingModule& module) {
  return kVaryings + shading_body(module) + kForwardMain;
}

std::string specialize_int_uniform(std::string src, const std::string& name, int value) {
  const std::string decl = "uniform int " + name + ";";
  size_t at = src.find(decl);
  if (at != std::string::npos) src.replace(at, decl.size(), "const int " + name + " = " + std::to_string(value) + ";");
  return src;
}

std::string surface_fragment_glsl(const ShadingModule& module, const SurfaceVariant& v) {
  std::string src =
      v.deferred ? kDeferredGlobals + shading_body(module) + kDeferredMain : surface_fragment_glsl(module);
  src = specialize_int_uniform(std::move(src), "u_surface_kind", v.surface_kind);
  src = specialize_int_uniform(std::move(src), "u_shadow_mode", v.shadow_mode);
  src = specialize_int_uniform(std::move(src), "u_env_loaded", v.env_loaded);
  src = specialize_int_uniform(std::move(src), "u_ground_baked", v.ground_baked);
  return src;
}

std::string gbuffer_fragment_glsl() {
  return std::string(kVaryings) + ShadowMap::facing_glsl() + R"(
layout(location = 0) out vec4 g_pos;
layout(location = 1) out vec4 g_normal;  // w: the triangle's facing towards the light
layout(location = 2) out vec4 g_rgb;
uniform vec3 u_eye;
void main() {
  g_pos = vec4(v_pos, v_field);
  g_normal = vec4(v_normal, shadow_geometric_facing(v_pos, u_eye));
  g_rgb = vec4(v_rgb, 0.0);
}
)";
}

std::string coverage_copy_fragment_glsl() {
  return std::string(kVaryings) + R"(
out vec4 frag_color;
uniform vec3 u_eye;
uniform sampler2D u_gbuf_pos;      // cleared to 1e30 where no object
uniform sampler2D u_object_color;  // shaded once per pixel
// This fragment (one triangle at this pixel, some of its samples covered) takes the
// pixel's own colour when it is the pixel's G-buffer point or lies behind it (hidden, or
// a back face at the rim). Only where it is nearer than that point (a silhouette or crease
// the pixel centre missed) it takes the colour of the 3x3 neighbour whose G-buffer point
// is nearest its own. The search is a loop of 0 or 1 trips: llvmpipe runs both sides of an
// if (masked) but skips a loop no lane enters.
void main() {
  ivec2 c = ivec2(gl_FragCoord.xy);
  vec3 g = texelFetch(u_gbuf_pos, c, 0).xyz;
  float own = length(v_pos - u_eye), centre = length(g - u_eye);
  ivec2 best = c;
  int search = own < centre * (1.0 - 1e-3) ? 1 : 0;
  for (int k = 0; k < search; ++k) {
    ivec2 hi = textureSize(u_gbuf_pos, 0) - 1;
    float best_d = 1e30;
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        ivec2 q = clamp(c + ivec2(dx, dy), ivec2(0), hi);
        vec3 d = texelFetch(u_gbuf_pos, q, 0).xyz - v_pos;
        float d2 = dot(d, d);
        if (d2 < best_d) { best_d = d2; best = q; }
      }
    if (best_d >= 1e30) discard;  // thinner than a pixel all around: nothing was shaded
  }
  frag_color = vec4(texelFetch(u_object_color, best, 0).rgb, 1.0);
}
)";
}

std::string shadow_probe_fragment_glsl() {
  return std::string(kVaryings) + kPrelude + ShadowMap::glsl() + R"(
uniform int u_probe_output;  // 0 ground visibility (object -1), 1 visibility on both, 2 normals
void main() {
  shadow_facing = shadow_geometric_facing(v_pos, u_eye);
  vec3 N = vec3(0.0, 1.0, 0.0);
  if (u_surface_kind == 0) {
    N = normalize(v_normal);
    if (dot(N, u_eye - v_pos) < 0.0) N = -N;  // as shade_main(): two-sided
  }
  if (u_probe_output == 2) frag_color = vec4(N, u_surface_kind == 0 ? 1.0 : 0.0);
  else if (u_surface_kind == 0 && u_probe_output == 0) frag_color = vec4(v_pos, -1.0);
  else frag_color = vec4(v_pos, key_light_visibility(v_pos, N));
}
)";
}

std::string background_vertex_glsl() {
  return R"(
out vec2 v_ndc;
void main() {
  vec2 p = vec2(float((gl_VertexID << 1) & 2), float(gl_VertexID & 2)) * 2.0 - 1.0;
  v_ndc = p;
  gl_Position = vec4(p, 1.0, 1.0);
}
)";
}

// The view ray through a pixel is linear in its NDC position up to scale (far point minus
// eye, times w), so it is interpolated from the vertices and only normalised per pixel.
static const char* kBackgroundVertex = R"(
uniform mat4 u_inv_view_proj;
uniform vec3 u_eye;
noperspective out vec3 v_ray;
void main() {
  vec2 p = vec2(float((gl_VertexID << 1) & 2), float(gl_VertexID & 2)) * 2.0 - 1.0;
  vec4 far = u_inv_view_proj * vec4(p, 1.0, 1.0);
  v_ray = far.xyz - u_eye * far.w;
  gl_Position = vec4(p, 1.0, 1.0);
}
)";

std::string sky_vertex_glsl() { return kBackgroundVertex; }

std::string background_fragment_glsl() {
  return EnvLighting::glsl() + R"(
noperspective in vec3 v_ray;
out vec4 frag_color;
uniform int u_show_env;
uniform vec3 u_flat_color;
void main() {
  if (u_show_env == 0) { frag_color = vec4(u_flat_color, 1.0); return; }
  frag_color = vec4(env_radiance(normalize(v_ray)), 1.0);
}
)";
}

std::string line_vertex_glsl() {
  return R"(
layout(location = 0) in vec3 a_pos;
uniform mat4 u_view_proj;
void main() { gl_Position = u_view_proj * vec4(a_pos, 1.0); }
)";
}

// Wire and cage at any density: each segment's opacity follows its length on screen, so that
// edges a few pixels apart fade instead of covering the surface (a level-3 wire of a dense mesh
// in a small panel was a black patch with moire). Full opacity from u_fade_px pixels up; 0: none.
std::string line_geometry_glsl() {
  return R"(
layout(lines) in;
layout(line_strip, max_vertices = 2) out;
uniform vec2 u_viewport;
uniform float u_fade_px;
out float g_alpha;
void main() {
  vec4 a = gl_in[0].gl_Position, b = gl_in[1].gl_Position;
  float alpha = 1.0;
  if (u_fade_px > 0.0 && a.w > 0.0 && b.w > 0.0) {
    float len = length((b.xy / b.w - a.xy / a.w) * 0.5 * u_viewport);
    // A floor keeps a hint of the finest wire (about 10% darker at 1-2 pixel spacing).
    alpha = max(clamp((len - 1.0) / max(u_fade_px - 1.0, 1e-3), 0.0, 1.0), 0.15);
  }
  g_alpha = alpha;
  gl_Position = a;
  EmitVertex();
  g_alpha = alpha;
  gl_Position = b;
  EmitVertex();
  EndPrimitive();
}
)";
}

std::string line_fragment_glsl() {
  return R"(
uniform vec3 u_color;
in float g_alpha;
out vec4 frag_color;
void main() { frag_color = vec4(u_color, g_alpha); }
)";
}

}  // namespace subdiv::render
