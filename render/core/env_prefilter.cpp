#include "render/core/env_prefilter.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace subdiv::render {

float phong_exponent_for_level(int level, int levels) {
  if (level <= 0) return std::numeric_limits<float>::infinity();
  return std::pow(4.0f, static_cast<float>(levels - 1 - level));
}

float lod_for_phong_exponent(float exponent, int levels) {
  const float top = static_cast<float>(levels - 1);
  if (!(exponent > 0.0f)) return top;
  if (std::isinf(exponent)) return 0.0f;
  return std::clamp(top - 0.5f * std::log2(exponent), 0.0f, top);
}

float phong_exponent_for_roughness(float roughness) {
  const float r4 = std::max(roughness * roughness * roughness * roughness, 1e-8f);
  return std::max(0.5f / r4 - 0.5f, 1e-6f);
}

float lod_for_roughness(float roughness, int levels) {
  return lod_for_phong_exponent(phong_exponent_for_roughness(roughness), levels);
}

namespace {

// Lobe support: texels where max(r.w, 0)^s < kLobeCutoff are skipped (the renormalisation
// below absorbs the dropped tail, about kLobeCutoff of the lobe's mass).
constexpr float kLobeCutoff = 1e-3f;
constexpr int kTile = 8;
// log2 of the source / output resolution ratio used by prefilter_phong.
constexpr int kSourceOversampling = 2;

// Texels of one cube map regrouped in square tiles of a face, each with the bounding cone of
// its texel centres (axis, half-angle), for culling against a lobe's support cone.
struct Tiles {
  std::vector<float> dir;     // 3 per texel, tile-major
  std::vector<float> omega;   // solid angle per texel
  std::vector<float> rgb;     // 3 per texel (source only)
  std::vector<int> texel;     // face * size^2 + j * size + i per texel
  std::vector<int> begin;     // tile t owns texels [begin[t], begin[t + 1])
  std::vector<float> axis;    // 3 per tile, unit
  std::vector<float> radius;  // half-angle per tile, radians
  int count() const { return static_cast<int>(radius.size()); }
};

Tiles make_tiles(const CubeMap& cube, bool with_rgb) {
  const int n = cube.size, tile = std::min(kTile, n), tiles = (n + tile - 1) / tile;
  Tiles ts;
  ts.begin.push_back(0);
  for (int face = 0; face < 6; ++face)
    for (int ty = 0; ty < tiles; ++ty)
      for (int tx = 0; tx < tiles; ++tx) {
        const size_t first = ts.omega.size();
        Eigen::Vector3d mean = Eigen::Vector3d::Zero();
        for (int j = ty * tile; j < std::min(n, (ty + 1) * tile); ++j)
          for (int i = tx * tile; i < std::min(n, (tx + 1) * tile); ++i) {
            const Eigen::Vector3d d = cube_texel_direction(face, n, i, j);
            for (int k = 0; k < 3; ++k) ts.dir.push_back(static_cast<float>(d[k]));
            if (with_rgb)
              for (int k = 0; k < 3; ++k) ts.rgb.push_back(cube.texel(face, i, j)[k]);
            ts.omega.push_back(static_cast<float>(cube_texel_solid_angle(n, i, j)));
            ts.texel.push_back((face * n + j) * n + i);
            mean += d;
          }
        mean.normalize();
        double min_cos = 1.0;
        for (size_t t = first; t < ts.omega.size(); ++t)
          min_cos =
              std::min(min_cos, mean.x() * ts.dir[3 * t] + mean.y() * ts.dir[3 * t + 1] + mean.z() * ts.dir[3 * t + 2]);
        for (int k = 0; k < 3; ++k) ts.axis.push_back(static_cast<float>(mean[k]));
        // Pad a little for the float directions.
        ts.radius.push_back(static_cast<float>(std::acos(std::clamp(min_cos, -1.0, 1.0)) + 1e-4));
        ts.begin.push_back(static_cast<int>(ts.omega.size()));
      }
  return ts;
}

// cos of an angle sum, or -2 (below any cosine) when the sum reaches pi: "never cull".
float cos_of_sum(double a, double b) { return a + b >= 3.14159265358979 ? -2.0f : static_cast<float>(std::cos(a + b)); }

}  // namespace

CubeMap convolve_phong(const CubeMap& source, int out_size, float exponent) {
  if (!(exponent >= 0.0f) || std::isinf(exponent))
    throw std::invalid_argument("convolve_phong: exponent must be finite and >= 0");
  const Tiles src = make_tiles(source, true);
  const Tiles dst = make_tiles(make_cube_map(out_size), false);
  const float cos_cut = std::exp(std::log(kLobeCutoff) / std::max(exponent, 1e-6f));
  const double cut = std::acos(static_cast<double>(cos_cut));
  // d^s on [cos_cut, 1] from a table (linear interpolation, relative error ~1e-7): powf per
  // texel pair would dominate the run time.
  constexpr int kTable = 4096;
  std::vector<float> lobe(kTable + 2);
  for (int k = 0; k <= kTable + 1; ++k)
    lobe[k] = static_cast<float>(std::pow(cos_cut + (1.0 - cos_cut) * std::min(k, kTable) / kTable, double(exponent)));
  const float to_table = kTable / (1.0f - cos_cut);
  // A source texel w can weigh on r only if angle(r, w) <= cut; a source tile only if
  // angle(r, axis) <= cut + radius; for a whole output tile, add its own radius too.
  std::vector<float> cos_texel_limit(src.count());
  for (int t = 0; t < src.count(); ++t) cos_texel_limit[t] = cos_of_sum(cut, src.radius[t]);
  CubeMap out = make_cube_map(out_size);
  float* out_rgb[6];
  for (int f = 0; f < 6; ++f) out_rgb[f] = out.faces[f].data();
  const int face_texels = out_size * out_size;

  tbb::parallel_for(0, dst.count(), [&](int ot) {
    const float* oa = &dst.axis[3 * ot];
    std::vector<int> candidates;
    for (int t = 0; t < src.count(); ++t) {
      const float c = oa[0] * src.axis[3 * t] + oa[1] * src.axis[3 * t + 1] + oa[2] * src.axis[3 * t + 2];
      if (c >= cos_of_sum(cut + dst.radius[ot], src.radius[t])) candidates.push_back(t);
    }
    for (int o = dst.begin[ot]; o < dst.begin[ot + 1]; ++o) {
      const float rx = dst.dir[3 * o], ry = dst.dir[3 * o + 1], rz = dst.dir[3 * o + 2];
      double sum[3] = {0, 0, 0}, weight = 0;
      for (int t : candidates) {
        const float c = rx * src.axis[3 * t] + ry * src.axis[3 * t + 1] + rz * src.axis[3 * t + 2];
        if (c < cos_texel_limit[t]) continue;
        for (int k = src.begin[t]; k < src.begin[t + 1]; ++k) {
          const float d = rx * src.dir[3 * k] + ry * src.dir[3 * k + 1] + rz * src.dir[3 * k + 2];
          if (d <= cos_cut || d <= 0.0f) continue;
          const float x = (d - cos_cut) * to_table;
          const int x0 = std::min(static_cast<int>(x), kTable);
          const float w = src.omega[k] * (lobe[x0] + (x - x0) * (lobe[x0 + 1] - lobe[x0]));
          sum[0] += w * src.rgb[3 * k];
          sum[1] += w * src.rgb[3 * k + 1];
          sum[2] += w * src.rgb[3 * k + 2];
          weight += w;
        }
      }
      // Renormalising by the discrete weight keeps a constant map exactly constant. The weight
      // is positive: the chain's lobes are several source texels wide.
      const double inv = weight > 0 ? 1.0 / weight : 0.0;
      const int id = dst.texel[o], face = id / face_texels, pix = id % face_texels;
      for (int k = 0; k < 3; ++k) out_rgb[face][3 * pix + k] = static_cast<float>(sum[k] * inv);
    }
  });
  return out;
}

PrefilteredEnvMap prefilter_phong(const CubeMap& base, int levels) {
  if (levels < 1 || (base.size >> (levels - 1)) < 1 || base.size % (1 << (levels - 1)))
    throw std::invalid_argument("prefilter_phong: base size must be divisible by 2^(levels - 1)");
  PrefilteredEnvMap chain;
  chain.levels.push_back(base);
  chain.exponents.push_back(phong_exponent_for_level(0, levels));
  // Unfiltered box pyramid of the base; level i is filtered from the pyramid level with 4x its
  // resolution (2x for level 1, whose 4x would need more than the base).
  std::vector<CubeMap> pyramid{base};
  for (int level = 1; level < levels; ++level) {
    const int k = std::max(0, level - kSourceOversampling);
    while (static_cast<int>(pyramid.size()) <= k) pyramid.push_back(downsample(pyramid.back()));
    const float s = phong_exponent_for_level(level, levels);
    chain.levels.push_back(convolve_phong(pyramid[k], base.size >> level, s));
    chain.exponents.push_back(s);
  }
  return chain;
}

PrefilteredEnvMap prefilter_phong(const EnvMap& map, const PrefilterOptions& options) {
  return prefilter_phong(to_cube_map(map, {options.base_size, options.supersample}), options.levels);
}

}  // namespace subdiv::render
