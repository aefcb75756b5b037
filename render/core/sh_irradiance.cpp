#include "render/core/sh_irradiance.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_reduce.h>

#include <cmath>

namespace subdiv::render {

namespace {
constexpr double kPi = 3.14159265358979323846;
// R&H 2001, eq. 13.
constexpr double c1 = 0.429043, c2 = 0.511664, c3 = 0.743125, c4 = 0.886227, c5 = 0.247708;
}  // namespace

std::array<double, 9> sh9_basis(const Eigen::Vector3d& w) {
  const double x = w.x(), y = w.y(), z = w.z();
  return {0.282095,
          0.488603 * y,
          0.488603 * z,
          0.488603 * x,
          1.092548 * x * y,
          1.092548 * y * z,
          0.315392 * (3.0 * z * z - 1.0),
          1.092548 * x * z,
          0.546274 * (x * x - y * y)};
}

ShCoefficients project_sh9(const EnvMap& map) {
  using Sums = std::array<Eigen::Vector3d, 9>;
  Sums zero;
  zero.fill(Eigen::Vector3d::Zero());
  // Rows in parallel; a deterministic reduction order is not needed at this precision (double).
  const Sums sums = tbb::parallel_reduce(
      tbb::blocked_range<int>(0, map.height), zero,
      [&](const tbb::blocked_range<int>& rows, Sums acc) {
        for (int j = rows.begin(); j != rows.end(); ++j) {
          const double omega = equirect_texel_solid_angle(map.width, map.height, j);
          for (int i = 0; i < map.width; ++i) {
            const auto y = sh9_basis(equirect_texel_direction(map.width, map.height, i, j));
            const Eigen::Vector3d L = map.texel(i, j).cast<double>() * omega;
            for (int k = 0; k < 9; ++k) acc[k] += y[k] * L;
          }
        }
        return acc;
      },
      [](Sums a, const Sums& b) {
        for (int k = 0; k < 9; ++k) a[k] += b[k];
        return a;
      });
  ShCoefficients sh;
  sh.c = sums;
  return sh;
}

Eigen::Vector3d sh9_irradiance(const ShCoefficients& sh, const Eigen::Vector3d& n) {
  const double x = n.x(), y = n.y(), z = n.z();
  const auto& L = sh.c;  // L[0]=L00, 1=L1-1, 2=L10, 3=L11, 4=L2-2, 5=L2-1, 6=L20, 7=L21, 8=L22
  return c1 * L[8] * (x * x - y * y) + c3 * L[6] * z * z + c4 * L[0] - c5 * L[6] +
         2.0 * c1 * (L[4] * x * y + L[7] * x * z + L[5] * y * z) + 2.0 * c2 * (L[3] * x + L[1] * y + L[2] * z);
}

std::vector<float> pack_irradiance_matrices(const ShCoefficients& sh) {
  std::vector<float> out;
  out.reserve(48);
  const auto& L = sh.c;
  for (int ch = 0; ch < 3; ++ch) {
    // R&H eq. 12; symmetric, so column-major and row-major storage coincide.
    const double m[16] = {c1 * L[8][ch], c1 * L[4][ch],  c1 * L[7][ch], c2 * L[3][ch],
                          c1 * L[4][ch], -c1 * L[8][ch], c1 * L[5][ch], c2 * L[1][ch],
                          c1 * L[7][ch], c1 * L[5][ch],  c3 * L[6][ch], c2 * L[2][ch],
                          c2 * L[3][ch], c2 * L[1][ch],  c2 * L[2][ch], c4 * L[0][ch] - c5 * L[6][ch]};
    for (double v : m) out.push_back(static_cast<float>(v));
  }
  return out;
}

std::vector<float> pack_convolved_sh9(const ShCoefficients& sh) {
  // Cosine-lobe convolution factors A_l (R&H eq. 8): pi, 2 pi / 3, pi / 4.
  const double A[9] = {kPi, 2 * kPi / 3, 2 * kPi / 3, 2 * kPi / 3, kPi / 4, kPi / 4, kPi / 4, kPi / 4, kPi / 4};
  std::vector<float> out;
  out.reserve(36);
  for (int k = 0; k < 9; ++k) {
    for (int ch = 0; ch < 3; ++ch) out.push_back(static_cast<float>(A[k] * sh.c[k][ch]));
    out.push_back(0.0f);
  }
  return out;
}

}  // namespace subdiv::render
