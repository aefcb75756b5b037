// haar_cube: all-frequency precomputed radiance transfer (PRT) on cube maps with Haar wavelets.
// Ng, Ramamoorthi & Hanrahan 2003, "All-Frequency Shadows Using Non-linear Wavelet Lighting
// Approximation" (SIGGRAPH 2003), referred to as [Ng03] below.
//
// Lighting and per-vertex transfer are functions on a cube map of 6 faces of N x N texels
// (N a power of two in [2, 256]; 16, 32 and 64 are the sizes used). In the "texel basis" the
// lighting value of texel p is its radiance L_p and the transfer T_p of a vertex already carries
// the texel solid angle (and visibility, cosine, BRDF), so the outgoing radiance of a vertex is
//   B = sum_p L_p T_p.
// An orthonormal wavelet transform W keeps dot products, so B = sum_i (W L)_i (W T)_i: lighting
// is approximated by its k most important wavelet terms [Ng03 sec. 4] and relighting touches only
// the k matching rows of a sparse, quantised transfer matrix stored by wavelet index [Ng03 sec. 5]
// (sparse_transfer.h).
//
// Layout of the coefficients (the "index" everywhere below):
//  * Texel domain: index = face * N*N + row * N + col, faces in GL order (+X, -X, +Y, -Y, +Z, -Z)
//    and texel (i, j) of a render::CubeMap at row j, column i, exactly as env_map.h stores them.
//  * Wavelet domain: each face is transformed on its own with the orthonormal 2D non-standard
//    Haar decomposition (Stollnitz, DeRose & Salesin 1995, "Wavelets for Computer Graphics: A
//    Primer", part 1, sec. 3.2: per level one step on every row, then one step on every column
//    of the h x h top-left block, h = N, N/2, .., 2). The result is in Mallat (quadrant) layout
//    with the same face-major index: (0, 0) is the face's scaling coefficient (the face sum / N);
//    a detail at (row, col) != (0, 0) with h = 2^level <= max(row, col) < 2h lies in band
//    row < h, col >= h (horizontal: left - right), row >= h, col < h (vertical: top - bottom) or
//    both >= h (diagonal), and is supported on the side N/h square of texels at block
//    (row mod h, col mod h). The scaling coefficient and the three level-0 details cover the
//    whole face. Basis functions take the values +-1/side on their support (unit L2 norm in the
//    texel count: the transform is an orthogonal matrix).
//  * RGB data are 3 values per index, interleaved (Eigen::Vector3d per index, or stride 3).
#pragma once

#include "render/core/env_map.h"

#include <Eigen/Core>

#include <cstddef>
#include <cstdint>
#include <iosfwd>
#include <memory>
#include <vector>

namespace subdiv::render {

inline constexpr int kHaarMinSize = 2;
inline constexpr int kHaarMaxSize = 256;

//! \brief Refuses face sizes the transforms do not take.
//! \param size face size N
//! \throw std::invalid_argument naming N unless N is a power of two in [2, 256]
void check_haar_size(int size);

//! \brief Number of coefficients of a cube of face size N: 6 N^2.
//! \throw std::invalid_argument for a bad N (check_haar_size)
int haar_cube_coefficients(int size);

// ---------------------------------------------------------------------------------------------
// Transforms (in place, no allocation, O(N^2), about 2 ns a value; arithmetic in double, float
// only as storage: a float face is rounded to float after each 1D step).
// Element (row, col) of a face is at data[(row * N + col) * stride]; a cube's face f starts at
// data + f * N*N * stride. stride 3 transforms one channel of interleaved RGB.

//! \brief Forward orthonormal non-standard 2D Haar transform of one N x N face, in place.
//! \param data N*N values (stride apart); the result in the Mallat layout of the file comment
//! \pre stride >= 1 and data holds (N*N - 1) * stride + 1 values
//! \throw std::invalid_argument for a bad N
void haar_forward_face(double* data, int size, int stride = 1);
void haar_forward_face(float* data, int size, int stride = 1);
//! \brief Inverse of haar_forward_face (also orthonormal: the transpose).
//! \throw std::invalid_argument for a bad N
void haar_inverse_face(double* data, int size, int stride = 1);
void haar_inverse_face(float* data, int size, int stride = 1);
//! \brief haar_forward_face on each of the 6 faces of a cube (6 N^2 values).
//! \throw std::invalid_argument for a bad N
void haar_forward_cube(double* data, int size, int stride = 1);
void haar_forward_cube(float* data, int size, int stride = 1);
//! \brief haar_inverse_face on each of the 6 faces of a cube.
//! \throw std::invalid_argument for a bad N
void haar_inverse_cube(double* data, int size, int stride = 1);
void haar_inverse_cube(float* data, int size, int stride = 1);

// ---------------------------------------------------------------------------------------------
// Supports and area weights.

//! The texels a wavelet-domain coefficient's basis function covers: rows [row, row + side),
//! columns [col, col + side) of face `face`. Level 0: the scaling coefficient and the three
//! coarsest details (side N); level l: side N / 2^l, l = 0 .. log2(N) - 1.
struct HaarSupport {
  int face = 0, level = 0, row = 0, col = 0, side = 0;
  bool scaling = false;  // the face's scaling coefficient (index face * N*N)
};

//! \brief Support of coefficient `index` (Mallat layout, face-major).
//! \throw std::invalid_argument for a bad N or an index outside [0, 6 N^2)
HaarSupport haar_support(int size, int index);

//! \brief Area weight of every coefficient: the exact solid angle (sr) of its support, i.e. of
//! one texel of a cube of face size N / side (cube_texel_solid_angle), so 2 pi / 3 for level 0.
//! The solid angle rather than the texel count, as the lighting integral is over the sphere:
//! face-corner supports, which subtend less, weigh less. [Ng03 sec. 4, "area-weighted selection"]
//! \throw std::invalid_argument for a bad N
std::vector<double> haar_area_weights(int size);

// ---------------------------------------------------------------------------------------------
// Lighting: texel basis, transform and non-linear approximation [Ng03 sec. 4].

//! \brief The texel-basis lighting of a cube map: L_p = the radiance of texel p (no solid angle;
//! the transfer carries it), face-major index order.
//! \throw std::invalid_argument for a bad N or faces of the wrong length
std::vector<Eigen::Vector3d> cube_texel_radiance(const CubeMap& cube);

//! \brief Wavelet coefficients of a cube map's radiance: haar_forward_cube of cube_texel_radiance.
//! \throw std::invalid_argument as cube_texel_radiance
std::vector<Eigen::Vector3d> cube_to_haar(const CubeMap& cube);

//! \brief The cube map (face size N) whose wavelet coefficients are `coefficients` (6 N^2 RGB).
//! \throw std::invalid_argument for a bad N or a wrong number of coefficients
CubeMap haar_to_cube(const std::vector<Eigen::Vector3d>& coefficients, int size);

//! A kept lighting term: wavelet index and RGB coefficient.
struct LightingTerm {
  int index = 0;
  Eigen::Vector3d rgb = Eigen::Vector3d::Zero();
};

//! Selection weights. Magnitude keeps the k terms of least L2 error (the basis is orthonormal);
//! AreaWeighted favours coarse terms, which light large regions, as [Ng03 sec. 4] prefers for
//! images (at a larger L2 error of the lighting itself).
enum class HaarSelection {
  Magnitude,     // weight m_i
  AreaWeighted,  // weight m_i * area_i (haar_area_weights)
};

//! \brief Magnitude m of an RGB coefficient used for selection: luminance of the absolute values,
//! 0.2126 |R| + 0.7152 |G| + 0.0722 |B| (no cancellation between channels of opposite sign;
//! equals |c| for grey lighting).
double haar_term_magnitude(const Eigen::Vector3d& rgb);

//! \brief Non-linear approximation: the k coefficients of largest selection weight (ties: lower
//! index first), found with nth_element (O(6 N^2 + k log k)), sorted by increasing index.
//! \param coefficients 6 N^2 RGB wavelet coefficients (cube_to_haar)
//! \param k terms to keep; k > 6 N^2 keeps all
//! \throw std::invalid_argument for a bad N, a wrong number of coefficients or k < 0
std::vector<LightingTerm> select_lighting_terms(const std::vector<Eigen::Vector3d>& coefficients, int size, int k,
                                                HaarSelection mode = HaarSelection::AreaWeighted);

//! \brief The dense 6 N^2 wavelet coefficients of a term list (others zero): haar_to_cube of it is
//! the approximated lighting.
//! \throw std::invalid_argument for a bad N or an index out of range
std::vector<Eigen::Vector3d> expand_lighting_terms(const std::vector<LightingTerm>& terms, int size);

}  // namespace subdiv::render
