// env_lighting: image-based lighting on the GPU from an HDR equirectangular map.
//
// On load (once per map, never per frame) the CPU side of env_map / env_prefilter /
// sh_irradiance converts the map to a Phong-prefiltered cube-map mip chain and 9 SH
// irradiance coefficients (Ramamoorthi & Hanrahan 2001); this uploads them. The shader side
// (glsl()) offers, in world space with the environment rotated about +y by a uniform:
//   env_radiance(d)          radiance arriving from d (mip 0: background, mirror)
//   env_irradiance(n)        irradiance from the SH coefficients (env_irradiance_up(): n = +y)
//   env_glossy(r, roughness) prefiltered radiance around r (mip level from the exponent)
// Without a map the same functions return a soft sky so every shading mode still works.
#pragma once

#include "render/core/env_prefilter.h"
#include "render/gl/shader_program.h"
#include "render/core/sh_irradiance.h"

#include <glm/glm.hpp>

#include <array>
#include <string>

namespace subdiv::render {

struct EnvLightingOptions {
  int base_size = 256;  // cube face size of mip 0
  int levels = 7;       // prefiltered levels (256 -> 4)
  int supersample = 2;  // equirect -> cube resampling
};

class EnvLighting {
 public:
  EnvLighting() = default;
  ~EnvLighting();
  EnvLighting(const EnvLighting&) = delete;
  EnvLighting& operator=(const EnvLighting&) = delete;

  void load(const EnvMap& map, const EnvLightingOptions& opts = {});
  bool loaded() const { return cube_ != 0; }
  // Binds the cube map to `unit` and sets the uniforms of glsl().
  void bind(ShaderProgram& p, int unit, float rotation_radians, float intensity) const;
  static std::string glsl();

  const PrefilteredEnvMap& prefiltered() const { return prefiltered_; }
  const ShCoefficients& sh() const { return sh_; }
  //! Irradiance on a surface facing +y (intensity 1), as the shader's env_irradiance_up():
  //! the map's 9-term SH irradiance, or the default sky's when no map is loaded.
  glm::vec3 irradiance_up() const;
  int load_count() const { return loads_; }

 private:
  unsigned cube_ = 0;
  PrefilteredEnvMap prefiltered_;
  ShCoefficients sh_;
  std::array<glm::vec3, 9> sh_poly_{};
  int loads_ = 0;
};

}  // namespace subdiv::render
