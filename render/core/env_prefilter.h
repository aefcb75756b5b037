// Phong-prefiltered cube-map mip chain for glossy environment reflections.
//
// Level i of a chain with `levels` levels has face size base_size >> i and stores the
// environment convolved with the normalised Phong lobe around the lookup direction r
//     K_s(r, w) = (s + 1) / (2 pi) * max(r.w, 0)^s        (integrates to 1 over the sphere)
// of exponent s_i (Phong 1975; prefiltered environment maps as in Heidrich & Seidel 1999 /
// Kautz et al. 2000). The discrete weights are renormalised to sum to 1 per output texel, so a
// constant environment stays exactly constant.
//
// Mapping exponent <-> mip level <-> roughness (use the same formulas in the shader):
//   level 0:            s = infinity: the unfiltered cube map (mirror reflection).
//   level i >= 1:       s_i = 4^(levels - 1 - i); the last level has s = 1. The lobe's half
//                       width at half maximum, about 1.18 / sqrt(s) radians, halves from one
//                       level to the next finer one, like the texel size: with a 4x4 last level
//                       (base_size = 2^(levels + 1): 128 / 6, 256 / 7) every level's lobe is
//                       about 3 of its own texels wide. Level i >= 2 is filtered from the
//                       unfiltered level-0 map box-downsampled to 4x its resolution, level 1
//                       from level 0 itself (2x).
//   continuous lod(s) = clamp((levels - 1) - 0.5 * log2(s), 0, levels - 1)  (exact at s_i).
//   roughness r in [0,1] (perceptual, alpha = r^2): Blinn-Phong exponent 2 / alpha^2 - 2
//                       (Walter et al. 2007, Karis 2013), divided by 4 for a lobe around the
//                       reflection vector instead of the half vector:
//                       s(r) = 0.5 / r^4 - 0.5.
// GLSL:
//   float s   = max(0.5 / max(r * r * r * r, 1e-8) - 0.5, 1e-6);
//   float lod = clamp(float(LEVELS - 1) - 0.5 * log2(s), 0.0, float(LEVELS - 1));
//   vec3 spec = textureLod(u_prefiltered, reflect(-v, n), lod).rgb;
// Upload level i of every face with glTexImage2D(GL_TEXTURE_CUBE_MAP_POSITIVE_X + f, i, ...),
// GL_TEXTURE_MAX_LEVEL = levels - 1, GL_LINEAR_MIPMAP_LINEAR and GL_TEXTURE_CUBE_MAP_SEAMLESS.
// Face layout and orientation as in env_map.h.
#pragma once

#include "render/core/env_map.h"

#include <vector>

namespace subdiv::render {

struct PrefilterOptions {
  int base_size = 128;  // face size of level 0 (a power of two >= 2^(levels - 1))
  int levels = 6;       // mip levels, 128 -> 4 by default
  int supersample = 2;  // equirect -> cube resampling of level 0, see CubeMapOptions
};

struct PrefilteredEnvMap {
  std::vector<CubeMap> levels;   // levels[i].size == base_size >> i
  std::vector<float> exponents;  // Phong exponent of each level; exponents[0] = +infinity
};

// Phong exponent of level i (infinity for level 0) and the continuous lod of an exponent.
float phong_exponent_for_level(int level, int levels);
float lod_for_phong_exponent(float exponent, int levels);
// Roughness mapping documented above.
float phong_exponent_for_roughness(float roughness);
float lod_for_roughness(float roughness, int levels);

// One convolution: out(r) = sum_w K_s(r, w) L(w) dOmega(w) / sum_w K_s(r, w) dOmega(w) over the
// source texels, for every texel r of an out_size cube: brute force restricted to the lobe's
// support (source texels where max(r.w, 0)^s < 1e-3 are skipped, culled per 8x8 tile),
// TBB-parallel. The source must resolve the lobe (a few texels across its half width, as in
// the chain below); a texel whose support holds no source texel centre comes out black.
CubeMap convolve_phong(const CubeMap& source, int out_size, float exponent);

// The whole chain from a level-0 cube map (its size is the base size).
PrefilteredEnvMap prefilter_phong(const CubeMap& base, int levels);
// Equirect -> level-0 cube map -> chain. CPU time measured for a 1k map (summed over threads):
// 0.5 s with the defaults (128, 6 levels), 2.2 s for base 256 with 7 levels; the cost grows
// about 16x per doubling of base_size, most of it in levels 1 and 2.
PrefilteredEnvMap prefilter_phong(const EnvMap& map, const PrefilterOptions& options = {});

}  // namespace subdiv::render
