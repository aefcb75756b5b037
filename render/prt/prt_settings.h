// prt_settings: what a precomputed-radiance-transfer run computes (basis, transport, sampling)
// and the spellings the CLI and the viewer use for it.
//
// Bases (the lighting is expanded in the basis, each vertex stores the transfer vector that
// maps lighting coefficients to its irradiance):
//   sh:N       real spherical harmonics of order N (bands 0..N-1, N^2 terms), Sloan, Kautz &
//              Snyder, "Precomputed Radiance Transfer for Real-Time Rendering in Dynamic,
//              Low-Frequency Lighting Environments", SIGGRAPH 2002
//   haar:K     Haar wavelets on a 6 x R x R cube map (R = haar_size), the lighting kept to its K
//              largest area-weighted terms each frame, Ng, Ramamoorthi & Hanrahan, "All-Frequency
//              Shadows Using Non-linear Wavelet Lighting Approximation", SIGGRAPH 2003
//   lights:N   N directional lights (spherical Fibonacci directions or given ones), one transfer
//              value per light, mixed linearly at run time with per-light intensity and colour
// Transports: unshadowed (cosine only), shadowed (cosine times Embree visibility),
// interreflected (shadowed plus `bounces` diffuse bounces of albedo `albedo`).
#pragma once

#include <glm/glm.hpp>

#include <cstdint>
#include <string>
#include <vector>

namespace subdiv::render {

enum class PrtBasis { SphericalHarmonics, Haar, Lights };
enum class PrtTransport { Unshadowed, Shadowed, Interreflected };

struct PrtSettings {
  PrtBasis basis = PrtBasis::SphericalHarmonics;
  int sh_order = 5;                   // SH: bands 0..order-1 (2..12)
  int haar_size = 32;                 // Haar: cube face size R (a power of two, 4..64)
  int haar_terms = 200;               // Haar: lighting terms kept at run time (not part of the transfer)
  int n_lights = 20;                  // lights: their number when `light_dirs` is empty
  std::vector<glm::vec3> light_dirs;  // lights: unit directions towards each light (optional)
  PrtTransport transport = PrtTransport::Shadowed;
  int samples = 1024;  // directions over the sphere a vertex integrates (SH, lights' bounces);
                       // Haar: at least one per cube texel, rounded up to whole texels
  std::uint64_t seed = 1;
  int bounces = 2;      // interreflected only (1..16)
  double albedo = 0.7;  // interreflected only: grey diffuse albedo of the bounces, in [0, 1)
  // Haar transfer storage (Ng 2003 section 5): per-vertex coefficients below `haar_threshold`
  // of that vertex's largest are dropped, the rest quantised to `haar_bits` bits (8, 16; 32: float).
  // Defaults chosen so that a 100k-vertex transfer (OpenSubdiv's 1,575-face car at level 2) stays
  // under 50 MB: 1.5e-2 and 8 bits keep 420 bytes a vertex on Spot (was 5.6 KB at 1e-3 and 16
  // bits), transfer truncation error 0.11 and quantisation error 0.006 (relative L2), relit image
  // 1.4 of 255 mean from the 1e-3 / 16-bit one (docs/PRT.md).
  double haar_threshold = 1.5e-2;
  int haar_bits = 8;

  int n_coefficients() const;  // K: terms of the transfer vector
};

//! \brief Parses "sh:N", "haar:K" or "lights:N" into `s` (other fields unchanged).
//! \throw std::invalid_argument with one line naming the accepted forms and ranges.
void parse_prt_basis(const std::string& text, PrtSettings& s);
//! \throw std::invalid_argument naming unshadowed | shadowed | interreflected.
PrtTransport parse_prt_transport(const std::string& text);
std::string prt_basis_name(const PrtSettings& s);  // "sh:5", "haar:200 (32x32 cube)", "lights:20"
std::string prt_transport_name(PrtTransport t);
//! \brief Throws std::invalid_argument naming the first field out of its range.
void check_prt_settings(const PrtSettings& s);

}  // namespace subdiv::render
