// relight: the run-time half of PRT. Projects the lighting into the transfer's basis, turns it,
// and forms every vertex's irradiance E_v = sum_k T_vk L_k (RGB) on the CPU each frame; the
// shading module (render/gl/prt_shading.h) turns it into radiance albedo / pi * E_v.
//
//   sh       the environment projected once (project_sh); a rotation R of the lighting is the
//            block-diagonal SH rotation D(R) (Ivanic & Ruedenberg 1996) applied to the
//            coefficients, then one dense product transfer (V x K) times lighting (K x 3)
//   haar     the environment resampled onto the cube with the rotation applied (re-projection:
//            wavelets have no cheap rotation), transformed, and cut to its K largest
//            area-weighted terms (Ng et al. 2003, section 4); then the sparse rows of those
//            terms are accumulated (haar_cube.h)
//   lights   per-light RGB intensities (irradiance at normal incidence), one dense product
// Rotations follow env_map.h: radiance that came from direction d comes from R d afterwards.
#pragma once

#include "render/core/env_map.h"
#include "render/prt/transfer.h"

#include <glm/glm.hpp>

#include <vector>

namespace subdiv::render {

//! \brief Lights basis: the RGB intensity (irradiance at normal incidence) of each light in
//! `dirs` that stands for the lighting `map`: the map's radiance integrated over the light's
//! cell, the directions nearer to it than to any other light (texels of the map, downsampled to
//! at most 256 wide). So lights:N shows the map discretised, and without a map (`map` empty)
//! the renderer's default sky (default_sky_map), lit and exposed as the other modes are.
std::vector<glm::vec3> light_intensities_from(const std::vector<glm::vec3>& dirs, const EnvMap& map);

//! \brief The irradiance lights (dirs, rgb) give a surface facing +y, unshadowed:
//! sum of rgb_k max(dir_k.y, 0).
glm::vec3 lights_irradiance_up(const std::vector<glm::vec3>& dirs, const std::vector<glm::vec3>& rgb);

class PrtRelighter {
 public:
  //! \brief Keeps a reference to `transfer`, which must outlive the relighter.
  explicit PrtRelighter(const PrtTransfer& transfer);

  //! \brief The environment lighting (sh and haar bases). Projects it once (sh) or keeps it
  //! for re-projection (haar). \throw std::invalid_argument for the lights basis.
  void set_environment(const EnvMap& map);
  //! Rotation of the environment (identity by default).
  void set_rotation(const glm::mat3& rotation);
  //! Haar: lighting terms kept (1 .. 6 R^2; clamped).
  void set_terms(int terms);
  //! Lights: RGB intensity of each light (size = number of lights; missing ones are off).
  void set_light_intensities(const std::vector<glm::vec3>& rgb);

  //! \brief Per-vertex irradiance into `out` (resized to the vertex count).
  void relight(std::vector<glm::vec3>& out);

  //! The lighting coefficients in use (sh, lights: K x RGB; haar: the kept terms' values).
  const std::vector<glm::vec3>& lighting() const { return lighting_; }
  //! Haar: indices of the kept terms, in order of decreasing weight.
  const std::vector<int>& kept_terms() const { return kept_; }
  //! Relative L2 error of the kept lighting against all its terms (haar; 0 for the others).
  double lighting_truncation_error() const { return truncation_error_; }

 private:
  void update_lighting();
  const PrtTransfer& t_;
  EnvMap env_;
  bool has_env_ = false;
  std::vector<Eigen::Vector3d> sh_env_;  // unrotated SH projection
  glm::mat3 rotation_{1.0f};
  int terms_ = 200;
  std::vector<glm::vec3> intensities_;
  std::vector<glm::vec3> lighting_;
  std::vector<int> kept_;
  double truncation_error_ = 0.0;
  bool dirty_ = true;
};

//! \brief The environment resampled onto a 6 x size x size cube after rotating it by R: each
//! texel is the solid-angle weighted mean of k x k bilinear lookups of the equirect map in
//! directions R^T d, k = clamp(map width / (4 size), 2, 16) (about one lookup a map texel).
CubeMap rotated_cube_map(const EnvMap& map, const glm::mat3& rotation, int size);

}  // namespace subdiv::render
