#include "render/gl/tone_map.h"

#include "render/gl/surface_shader.h"

#include <epoxy/gl.h>

#include <algorithm>
#include <cmath>

namespace subdiv::render {

float aces_narkowicz(float x) {
  x = std::max(x, 0.0f);
  return std::clamp(x * (2.51f * x + 0.03f) / (x * (2.43f * x + 0.59f) + 0.14f), 0.0f, 1.0f);
}

float linear_to_srgb(float x) {
  x = std::clamp(x, 0.0f, 1.0f);
  return x <= 0.0031308f ? 12.92f * x : 1.055f * std::pow(x, 1.0f / 2.4f) - 0.055f;
}

static const char* kToneMapFragment = R"(
in vec2 v_ndc;
out vec4 frag_color;
uniform sampler2D u_hdr;
uniform float u_exposure;
uniform int u_curve;  // 0 filmic, 1 linear
vec3 aces(vec3 x) { return clamp(x * (2.51 * x + 0.03) / (x * (2.43 * x + 0.59) + 0.14), 0.0, 1.0); }
void main() {
  vec3 c = max(texelFetch(u_hdr, ivec2(gl_FragCoord.xy), 0).rgb, vec3(0.0)) * u_exposure;
  frag_color = vec4(clamp(u_curve == 0 ? aces(c) : c, 0.0, 1.0), 1.0);  // sRGB-encoded by the target
}
)";

ToneMapPass::ToneMapPass() : program_("tone map", background_vertex_glsl(), kToneMapFragment) {
  glCreateVertexArrays(1, &vao_);
}

ToneMapPass::~ToneMapPass() { glDeleteVertexArrays(1, &vao_); }

void ToneMapPass::draw(unsigned hdr_texture, const ToneMapSettings& s) {
  glDisable(GL_DEPTH_TEST);
  glDisable(GL_BLEND);
  program_.use();
  glBindTextureUnit(0, hdr_texture);
  glBindSampler(0, 0);
  program_.set("u_hdr", 0);
  program_.set("u_exposure", s.exposure);
  program_.set("u_curve", s.curve == ToneMapCurve::Filmic ? 0 : 1);
  // The target is GL_SRGB8_ALPHA8: the driver encodes (cheaper than pow() per pixel under
  // llvmpipe: 7 against 10.5 CPU-ms at 1024^2). Off again afterwards, so overlays, reads
  // and blits see the stored bytes.
  glEnable(GL_FRAMEBUFFER_SRGB);
  glBindVertexArray(vao_);
  glDrawArrays(GL_TRIANGLES, 0, 3);
  glBindVertexArray(0);
  glDisable(GL_FRAMEBUFFER_SRGB);
}

}  // namespace subdiv::render
