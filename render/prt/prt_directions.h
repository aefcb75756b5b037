// prt_directions: the low-discrepancy direction sets the PRT precompute integrates over.
//
// Every vertex uses the same set (Sloan et al. 2002 do the same), so the basis functions at the
// directions are tabulated once and a vertex's transfer is a weighted sum of table rows.
//   spherical_fibonacci  n points of the spherical Fibonacci lattice (Marques et al., "Spherical
//                        Fibonacci Point Sets for Illumination Integrals", CGF 2013), equal
//                        weights 4 pi / n, turned by a random rotation drawn from the seed
//   cube_stratified      k points in every texel of a 6 x R x R cube map (GL face order, the
//                        texel layout of env_map.h), placed by the R2 sequence (Roberts 2018)
//                        shifted by a seed-drawn Cranley-Patterson offset, each weighted by the
//                        exact solid-angle density of the cube, so the weights of a texel sum
//                        to its solid angle up to the quadrature error (Haar: samples bin into
//                        texels exactly)
#pragma once

#include <glm/glm.hpp>

#include <cstdint>
#include <vector>

namespace subdiv::render {

struct DirectionSet {
  std::vector<glm::vec3> directions;  // unit vectors
  std::vector<float> weights;         // solid angle each direction stands for (sum ~ 4 pi)
  std::vector<int> texel;             // cube_stratified: face * R * R + row * R + column; else empty
};

//! \pre n >= 1.
DirectionSet spherical_fibonacci(int n, std::uint64_t seed);
//! \pre size >= 1, per_texel >= 1.
DirectionSet cube_stratified(int size, int per_texel, std::uint64_t seed);

//! A rotation drawn uniformly from SO(3) by a SplitMix64 stream started at `seed` (seed 0: the
//! identity, for tests that want the unturned lattice).
glm::mat3 seeded_rotation(std::uint64_t seed);

}  // namespace subdiv::render
