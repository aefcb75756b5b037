// Irradiance environment maps from 9 spherical-harmonic coefficients.
// Ramamoorthi & Hanrahan 2001, "An Efficient Representation for Irradiance Environment Maps".
//
// Conventions: world frame +Y up (see env_map.h). The 9 real SH basis functions are written in
// the world coordinates (x, y, z) of a unit direction, in this order (R&H eq. 3):
//   0: Y00  = 0.282095                 1: Y1-1 = 0.488603 y     2: Y10 = 0.488603 z
//   3: Y11  = 0.488603 x               4: Y2-2 = 1.092548 x y   5: Y2-1 = 1.092548 y z
//   6: Y20  = 0.315392 (3 z^2 - 1)     7: Y21  = 1.092548 x z   8: Y22 = 0.546274 (x^2 - y^2)
// The order-2 SH space is closed under rotation, so the irradiance formula (R&H eq. 13) holds in
// this frame although the paper draws z up: no axis swap is applied anywhere.
//
// GLSL use of pack_irradiance_matrices() (R&H eq. 12, E(n) = n^T M n with n = (x, y, z, 1)):
//   uniform mat4 u_sh_irradiance[3];   // glUniformMatrix4fv(loc, 3, GL_FALSE, packed.data())
//   vec4 n4 = vec4(n, 1.0);
//   vec3 E = vec3(dot(n4, u_sh_irradiance[0] * n4), dot(n4, u_sh_irradiance[1] * n4),
//                 dot(n4, u_sh_irradiance[2] * n4));
//   vec3 diffuse = albedo / PI * E;   // irradiance -> outgoing Lambertian radiance
#pragma once

#include "render/core/env_map.h"

#include <Eigen/Core>

#include <array>
#include <vector>

namespace subdiv::render {

// Projection coefficients L_lm (RGB) of a radiance map, in the basis order above.
struct ShCoefficients {
  std::array<Eigen::Vector3d, 9> c{};
};

// The 9 basis functions at unit direction w.
std::array<double, 9> sh9_basis(const Eigen::Vector3d& w);

// L_lm = sum over texels of L(w) Y_lm(w) dOmega, with the exact per-row texel solid angle and w
// the texel centre (R&H eq. 10, discretised).
ShCoefficients project_sh9(const EnvMap& map);

// Irradiance E(n) = integral of max(n.w, 0) L(w) dw from the coefficients (R&H eq. 13,
// constants c1..c5). Units: radiance * sr; a constant map L gives E = pi L.
Eigen::Vector3d sh9_irradiance(const ShCoefficients& sh, const Eigen::Vector3d& n);

// R&H eq. 12 matrices for R, G, B: 3 column-major 4x4 matrices, 48 floats, ready for
// glUniformMatrix4fv(location, 3, GL_FALSE, data) on `uniform mat4 u_sh_irradiance[3]`.
std::vector<float> pack_irradiance_matrices(const ShCoefficients& sh);

// Alternative packing: the 9 coefficients already multiplied by the cosine-lobe factors
// A_l (pi, 2pi/3, pi/4) as 9 vec4 (rgb, 0): 36 floats for `uniform vec4 u_sh[9]` (std140 safe).
// E(n) = sum_i u_sh[i].rgb * Y_i(n) with the basis above.
std::vector<float> pack_convolved_sh9(const ShCoefficients& sh);

}  // namespace subdiv::render
