// Real spherical harmonics of any order up to 12, for precomputed radiance transfer (PRT):
// basis evaluation, projection of environment maps, the cosine-lobe (irradiance) convolution
// and rotation of coefficient vectors.
// Sloan, Kautz & Snyder 2002, "Precomputed Radiance Transfer for Real-Time Rendering in
// Dynamic, Low-Frequency Lighting Environments".
//
// Conventions:
//  * Order n means bands l = 0 .. n-1 and n^2 coefficients; coefficient (l, m), m = -l .. l, is
//    at index k = l^2 + l + m (sh_index).
//  * The basis is written in the world coordinates (x, y, z) of a unit direction with z as the
//    polar axis, exactly as render/core/sh_irradiance.h does for l <= 2 (Y1-1 = c y, Y10 = c z,
//    Y11 = c x, Y2-2 = c' xy, ...). All normalisation constants are positive: real SH without the
//    Condon-Shortley phase (Sloan 2008, "Stupid Spherical Harmonics (SH) Tricks", with its
//    (-1)^m dropped). With r^m cos(m phi) = Re (x + i y)^m, r^m sin(m phi) = Im (x + i y)^m:
//      Y_l0  = K_l0 P_l^0(z),
//      Y_lm  = sqrt(2) K_lm Ptilde_l^m(z) Re (x + i y)^m,        m > 0,
//      Y_l-m = sqrt(2) K_lm Ptilde_l^m(z) Im (x + i y)^m,        m > 0,
//    K_lm = sqrt((2l+1)/(4 pi) (l-m)!/(l+m)!), Ptilde_l^m = P_l^m / sin^m theta (a polynomial).
//    The basis is orthonormal over the sphere. The +Y-up frame of env_map.h needs no axis swap:
//    every band is closed under rotation.
//  * Rotation (ShRotation): for a rotation matrix R and a function f with coefficients c, the
//    rotated function g(w) = f(R^T w) (what arrived from direction d now arrives from R d; the
//    convention of rotate_about_up in env_map.h, whose R is R_y(angle)) has coefficients D(R) c.
//    D is block diagonal, one orthogonal (2l+1) x (2l+1) block per band, and D(R1 R2) =
//    D(R1) D(R2).
#pragma once

#include "render/core/env_map.h"

#include <Eigen/Core>

#include <vector>

namespace subdiv::render {

//! Largest supported order (bands l = 0 .. 11, 144 coefficients).
inline constexpr int kMaxShOrder = 12;

//! \brief Index of coefficient (l, m) in a coefficient array: l^2 + l + m.
//! \pre 0 <= l, -l <= m <= l (not checked).
constexpr int sh_index(int l, int m) { return l * l + l + m; }

//! \brief Number of coefficients of order \p order: order^2.
//! \throw std::invalid_argument if order is not in 1 .. kMaxShOrder.
int sh_terms(int order);

//! \brief All order^2 basis functions Y_k(w), in index order (conventions above).
//!
//! Evaluated in Cartesian coordinates by the associated Legendre recurrence in z with the
//! normalisation folded in, and the recurrence for Re/Im (x + i y)^m: no trigonometric calls and
//! no tabulated polynomials. Called per sample in PRT precomputation, so no allocation.
//! \param order 1 .. kMaxShOrder.
//! \param w unit direction (not normalised here; a non-unit w gives the polynomials' values).
//! \param out order^2 values.
//! \throw std::invalid_argument if order is out of range.
void sh_basis(int order, const Eigen::Vector3d& w, double* out);
//! \brief The same in single precision (within 1e-5 of the double values up to order 12).
void sh_basis(int order, const Eigen::Vector3f& w, float* out);

//! \brief Projection coefficients of a radiance map, L_k = sum over texels of L(w) Y_k(w) dOmega,
//! with w the texel centre and dOmega the exact texel solid angle (as project_sh9 does).
//!
//! TBB-parallel over rows; each row is summed alone and the rows are added in a fixed order,
//! so the result does not depend on the number of threads.
//! \param map equirectangular map (env_map.h conventions).
//! \param order 1 .. kMaxShOrder.
//! \return order^2 RGB coefficients in index order.
//! \throw std::invalid_argument if order is out of range or the map is empty or inconsistent
//! (rgb.size() != width * height * 3).
std::vector<Eigen::Vector3d> project_sh(const EnvMap& map, int order);

//! \brief Cosine-lobe convolution constant of band l (Ramamoorthi & Hanrahan 2001, "An
//! Efficient Representation for Irradiance Environment Maps", eq. 8-9: their A-hat_l, which
//! already includes the factor sqrt(4 pi / (2l + 1))).
//!
//! Irradiance E(n) = integral of max(n.w, 0) L(w) dw = sum_lm A_l L_lm Y_lm(n) for band-limited L.
//! A_0 = pi, A_1 = 2 pi / 3, A_l = 0 for odd l > 1, and for even l
//!   A_l = 2 pi (-1)^(l/2 - 1) / ((l + 2)(l - 1)) * l! / (2^l ((l/2)!)^2)   (A_2 = pi / 4).
//! \throw std::invalid_argument if l < 0.
double sh_cosine_lobe(int l);

//! Rotation matrices for real-SH coefficient vectors (conventions above), built by the
//! recurrence of Ivanic & Ruedenberg, "Rotation Matrices for Real Spherical Harmonics. Direct
//! Determination by Recursion", J. Phys. Chem. 100 (1996) 6342, with the corrections of their
//! erratum, J. Phys. Chem. A 102 (1998) 9099. Band 1 is R with rows and columns permuted into
//! the (y, z, x) order of the basis; band l is built from band l-1 and band 1.
class ShRotation {
 public:
  //! \brief D(R) for bands 0 .. order-1.
  //! \param rotation proper rotation matrix (R^T R = I and det R = 1, to 1e-6).
  //! \param order 1 .. kMaxShOrder.
  //! \throw std::invalid_argument if order is out of range or rotation is not a rotation.
  ShRotation(const Eigen::Matrix3d& rotation, int order);

  //! The order given at construction.
  int order() const { return order_; }

  //! \brief Band l's (2l+1) x (2l+1) block; row and column i stand for m = i - l.
  //! \throw std::out_of_range if l is not in 0 .. order-1.
  const Eigen::MatrixXd& band(int l) const;

  //! \brief The whole block-diagonal order^2 x order^2 matrix D(R).
  Eigen::MatrixXd matrix() const;

  //! \brief out = D(R) in for \p channels interleaved channels: coefficient k of channel c is at
  //! [k * channels + c] (RGB triples for channels = 3). order^2 * channels values each.
  //! \p in and \p out may be the same array. Per-frame cost for order 8, RGB: about 2000
  //! multiply-adds, one small allocation.
  //! \throw std::invalid_argument if channels < 1.
  void apply(const float* in, float* out, int channels) const;
  //! \brief The same in double precision.
  void apply(const double* in, double* out, int channels) const;
  //! \brief RGB coefficients, as returned by project_sh.
  //! \throw std::invalid_argument if coefficients.size() != order^2.
  std::vector<Eigen::Vector3d> apply(const std::vector<Eigen::Vector3d>& coefficients) const;

 private:
  template <class T>
  void apply_impl(const T* in, T* out, int channels) const;

  int order_;
  std::vector<Eigen::MatrixXd> bands_;  // bands_[l] is (2l+1) x (2l+1)
};

}  // namespace subdiv::render
