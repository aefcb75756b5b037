#include "render/prt/prt_directions.h"

#include "render/core/env_map.h"

#include <cmath>

namespace subdiv::render {

namespace {

constexpr double kPi = 3.14159265358979323846;

std::uint64_t splitmix64(std::uint64_t& state) {
  std::uint64_t z = (state += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

double uniform01(std::uint64_t& state) { return static_cast<double>(splitmix64(state) >> 11) * 0x1.0p-53; }

}  // namespace

glm::mat3 seeded_rotation(std::uint64_t seed) {
  if (seed == 0) return glm::mat3(1.0f);
  std::uint64_t state = seed;
  // Shoemake's uniform random unit quaternion.
  const double u1 = uniform01(state), u2 = uniform01(state), u3 = uniform01(state);
  const double a = std::sqrt(1 - u1), b = std::sqrt(u1);
  const double x = a * std::sin(2 * kPi * u2), y = a * std::cos(2 * kPi * u2);
  const double z = b * std::sin(2 * kPi * u3), w = b * std::cos(2 * kPi * u3);
  glm::mat3 R;
  R[0] = glm::vec3(1 - 2 * (y * y + z * z), 2 * (x * y + w * z), 2 * (x * z - w * y));
  R[1] = glm::vec3(2 * (x * y - w * z), 1 - 2 * (x * x + z * z), 2 * (y * z + w * x));
  R[2] = glm::vec3(2 * (x * z + w * y), 2 * (y * z - w * x), 1 - 2 * (x * x + y * y));
  return R;
}

DirectionSet spherical_fibonacci(int n, std::uint64_t seed) {
  DirectionSet s;
  s.directions.reserve(n);
  s.weights.assign(n, static_cast<float>(4 * kPi / n));
  const glm::mat3 R = seeded_rotation(seed);
  const double golden = (std::sqrt(5.0) - 1.0) / 2.0;  // 1 / phi
  for (int i = 0; i < n; ++i) {
    const double z = 1.0 - (2.0 * i + 1.0) / n;
    const double r = std::sqrt(std::max(0.0, 1.0 - z * z));
    const double phi = 2 * kPi * (i * golden - std::floor(i * golden));
    s.directions.push_back(R * glm::vec3(r * std::cos(phi), r * std::sin(phi), z));
  }
  return s;
}

DirectionSet cube_stratified(int size, int per_texel, std::uint64_t seed) {
  DirectionSet s;
  const size_t n = 6ull * size * size * per_texel;
  s.directions.reserve(n);
  s.weights.reserve(n);
  s.texel.reserve(n);
  std::uint64_t state = seed;
  const double ox = uniform01(state), oy = uniform01(state);
  // R2: the 2D Kronecker sequence of the plastic number (Roberts 2018).
  const double g = 1.32471795724474602596, a1 = 1.0 / g, a2 = 1.0 / (g * g);
  for (int f = 0; f < 6; ++f)
    for (int j = 0; j < size; ++j)
      for (int i = 0; i < size; ++i)
        for (int k = 0; k < per_texel; ++k) {
          const double jx = std::fmod(ox + (k + 0.5) * a1, 1.0), jy = std::fmod(oy + (k + 0.5) * a2, 1.0);
          const double st = (i + jx) / size, tt = (j + jy) / size;
          const Eigen::Vector3d d = cube_direction(f, st, tt);
          const double sc = 2 * st - 1, tc = 2 * tt - 1;
          // dOmega = dA / r^3 on the face at distance 1 (side 2, texel area (2/size)^2).
          const double r2 = 1 + sc * sc + tc * tc;
          const double w = 4.0 / (static_cast<double>(size) * size) / (r2 * std::sqrt(r2)) / per_texel;
          s.directions.emplace_back(d.x(), d.y(), d.z());
          s.weights.push_back(static_cast<float>(w));
          s.texel.push_back((f * size + j) * size + i);
        }
  return s;
}

}  // namespace subdiv::render
