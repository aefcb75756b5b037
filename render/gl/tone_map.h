// tone_map: HDR linear radiance -> display pixels. Exposure (a factor, 2^stops), then
// either the filmic ACES curve fitted by Narkowicz (2015, "ACES Filmic Tone Mapping Curve")
// or a linear clamp, then the sRGB transfer function (IEC 61966-2-1). The pass draws into an
// sRGB-encoded target (GL_SRGB8_ALPHA8) and lets the driver apply the transfer function.
#pragma once

#include "render/gl/shader_program.h"

namespace subdiv::render {

enum class ToneMapCurve { Filmic, Linear };

struct ToneMapSettings {
  float exposure = 1.0f;
  ToneMapCurve curve = ToneMapCurve::Filmic;
};

// CPU versions of the same curves (tests, colour bar).
float aces_narkowicz(float x);
float linear_to_srgb(float x);

// Full-screen pass reading a linear HDR texture into the bound 8-bit framebuffer.
class ToneMapPass {
 public:
  ToneMapPass();
  ~ToneMapPass();
  ToneMapPass(const ToneMapPass&) = delete;
  ToneMapPass& operator=(const ToneMapPass&) = delete;
  void draw(unsigned hdr_texture, const ToneMapSettings& s);

 private:
  ShaderProgram program_;
  unsigned vao_ = 0;
};

}  // namespace subdiv::render
