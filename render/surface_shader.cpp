#include "render/surface_shader.h"

#include "render/env_lighting.h"
#include "render/shadow_map.h"

namespace subdiv::render {

std::string surface_vertex_glsl() {
  return R"(
layout(location = 0) in vec3 a_pos;
layout(location = 1) in vec3 a_normal;
layout(location = 2) in float a_field;
uniform mat4 u_view_proj;
out vec3 v_pos;
out vec3 v_normal;
out float v_field;
void main() {
  v_pos = a_pos;
  v_normal = a_normal;
  v_field = a_field;
  gl_Position = u_view_proj * vec4(a_pos, 1.0);
}
)";
}

static const char* kPrelude = R"(
in vec3 v_pos;
in vec3 v_normal;
in float v_field;
out vec4 frag_color;

struct SurfacePoint { vec3 P; vec3 N; vec3 V; float field; vec3 albedo; float roughness; };
uniform vec3 u_to_light, u_light_radiance;
uniform vec3 u_eye;
uniform vec3 u_albedo;
uniform float u_roughness;
uniform int u_surface_kind;       // 0 object, 1 ground
uniform vec3 u_ground_center;
uniform float u_ground_radius;
uniform vec3 u_ground_albedo;
)";

static const char* kKeyLight = R"(
// Key light: energy-normalised Blinn-Phong with Schlick Fresnel; u_light_radiance is the
// irradiance the light delivers at normal incidence.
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

static const char* kMain = R"(
void main() {
  SurfacePoint s;
  s.P = v_pos;
  s.V = normalize(u_eye - v_pos);
  s.field = v_field;
  s.roughness = u_roughness;
  if (u_surface_kind == 1) {
    s.N = vec3(0.0, 1.0, 0.0);
    s.albedo = u_ground_albedo;
    vec3 E = env_irradiance(s.N) + u_light_radiance * max(u_to_light.y, 0.0) * key_light_visibility(s.P, s.N);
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

std::string surface_fragment_glsl(const ShadingModule& module) {
  return std::string(kPrelude) + ShadowMap::glsl() + EnvLighting::glsl() + kKeyLight + module.glsl() + kMain;
}

std::string specialize_int_uniform(std::string src, const std::string& name, int value) {
  const std::string decl = "uniform int " + name + ";";
  size_t at = src.find(decl);
  if (at != std::string::npos) src.replace(at, decl.size(), "const int " + name + " = " + std::to_string(value) + ";");
  return src;
}

std::string surface_fragment_glsl(const ShadingModule& module, const SurfaceVariant& v) {
  std::string src = surface_fragment_glsl(module);
  src = specialize_int_uniform(std::move(src), "u_surface_kind", v.surface_kind);
  src = specialize_int_uniform(std::move(src), "u_shadow_mode", v.shadow_mode);
  src = specialize_int_uniform(std::move(src), "u_env_loaded", v.env_loaded);
  return src;
}

std::string shadow_probe_fragment_glsl() {
  return std::string(kPrelude) + ShadowMap::glsl() + R"(
void main() {
  if (u_surface_kind == 1) frag_color = vec4(v_pos, key_light_visibility(v_pos, vec3(0.0, 1.0, 0.0)));
  else frag_color = vec4(v_pos, -1.0);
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

std::string background_fragment_glsl() {
  return EnvLighting::glsl() + R"(
in vec2 v_ndc;
out vec4 frag_color;
uniform mat4 u_inv_view_proj;
uniform vec3 u_eye;
uniform int u_show_env;
uniform vec3 u_flat_color;
void main() {
  if (u_show_env == 0) { frag_color = vec4(u_flat_color, 1.0); return; }
  vec4 far = u_inv_view_proj * vec4(v_ndc, 1.0, 1.0);
  vec3 d = normalize(far.xyz / far.w - u_eye);
  frag_color = vec4(env_radiance(d), 1.0);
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

std::string line_fragment_glsl() {
  return R"(
uniform vec3 u_color;
out vec4 frag_color;
void main() { frag_color = vec4(u_color, 1.0); }
)";
}

}  // namespace subdiv::render
