// Phong-prefiltered cube-map chain: exponent mapping, lobe shape, energy.
#include "render/core/env_prefilter.h"
#include "test_paths.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

using namespace subdiv::render;

namespace {
constexpr double kPi = 3.14159265358979323846;

Eigen::Vector3d mean_radiance(const CubeMap& c) {
  Eigen::Vector3d s = Eigen::Vector3d::Zero();
  for (int f = 0; f < 6; ++f)
    for (int j = 0; j < c.size; ++j)
      for (int i = 0; i < c.size; ++i) s += cube_texel_solid_angle(c.size, i, j) * c.texel(f, i, j).cast<double>();
  return s / (4 * kPi);
}
}  // namespace

TEST(EnvPrefilter, ExponentLevelRoughnessMapping) {
  const int L = 6;
  EXPECT_TRUE(std::isinf(phong_exponent_for_level(0, L)));
  for (int i = 1; i < L; ++i) {
    EXPECT_FLOAT_EQ(phong_exponent_for_level(i, L), std::pow(4.0f, float(L - 1 - i)));
    EXPECT_NEAR(lod_for_phong_exponent(phong_exponent_for_level(i, L), L), i, 1e-5);
  }
  EXPECT_FLOAT_EQ(phong_exponent_for_level(L - 1, L), 1.0f);
  EXPECT_EQ(lod_for_phong_exponent(std::numeric_limits<float>::infinity(), L), 0.0f);
  // Roughness: Blinn-Phong 2/alpha^2 - 2 with alpha = r^2, quartered for the reflection vector.
  EXPECT_NEAR(phong_exponent_for_roughness(0.5f), (2 / std::pow(0.25, 2) - 2) / 4, 1e-3);
  EXPECT_EQ(lod_for_roughness(0.0f, L), 0.0f);
  EXPECT_EQ(lod_for_roughness(1.0f, L), float(L - 1));
  float previous = -1;
  for (float r = 0.05f; r <= 1.0f; r += 0.05f) {
    const float lod = lod_for_roughness(r, L);
    EXPECT_GE(lod, previous) << r;
    previous = lod;
  }
}

TEST(EnvPrefilter, ConstantEnvironmentStaysConstant) {
  CubeMap c = make_cube_map(16);
  for (auto& f : c.faces)
    for (size_t k = 0; k < f.size(); k += 3) f[k] = 1.0f, f[k + 1] = 2.0f, f[k + 2] = 3.0f;
  const PrefilteredEnvMap chain = prefilter_phong(c, 4);
  ASSERT_EQ(chain.levels.size(), 4u);
  for (int i = 0; i < 4; ++i) {
    ASSERT_EQ(chain.levels[i].size, 16 >> i);
    for (const auto& f : chain.levels[i].faces)
      for (size_t k = 0; k < f.size(); k += 3) {
        ASSERT_NEAR(f[k], 1.0f, 1e-5f);
        ASSERT_NEAR(f[k + 2], 3.0f, 1e-5f);
      }
  }
}

// A single bright texel of power P = L * dOmega must come out as the normalised lobe
// P (s + 1) / (2 pi) cos^s(angle to the texel) at every level, with that level's exponent.
TEST(EnvPrefilter, SingleTexelGivesACosPowerLobe) {
  const int base = 64, levels = 5;
  CubeMap c = make_cube_map(base);
  const int face = 4, i0 = 40, j0 = 24;  // +Z face, off centre; 2x2 aligned (even indices)
  const float L = 1000.0f;
  c.set_texel(face, i0, j0, Eigen::Vector3f::Constant(L));
  const double power = L * cube_texel_solid_angle(base, i0, j0);
  const PrefilteredEnvMap chain = prefilter_phong(c, levels);
  for (int level = 1; level < levels; ++level) {
    const CubeMap& out = chain.levels[level];
    const double s = chain.exponents[level];
    // The source of level i is the base downsampled max(0, i - 2) times (env_prefilter.h): the
    // bright texel is then the one containing (i0, j0), and its centre is the lobe axis.
    const int shift = std::max(0, level - 2), src_size = base >> shift;
    const Eigen::Vector3d axis = cube_texel_direction(face, src_size, i0 >> shift, j0 >> shift);
    double worst = 0, peak = 0;
    int compared = 0;
    for (int f = 0; f < 6; ++f)
      for (int j = 0; j < out.size; ++j)
        for (int i = 0; i < out.size; ++i) {
          const double c_angle = cube_texel_direction(f, out.size, i, j).dot(axis);
          const double lobe = c_angle > 0 ? std::pow(c_angle, s) : 0.0;
          const double expected = power * (s + 1) / (2 * kPi) * lobe;
          const double got = out.texel(f, i, j).x();
          peak = std::max(peak, expected);
          if (lobe < 0.05) {
            // Outside the lobe's core: only a small absolute error is allowed (and zero where
            // the lobe is zero: behind the texel's hemisphere).
            EXPECT_LE(std::abs(got - expected), 0.05 * power * (s + 1) / (2 * kPi)) << level;
            if (c_angle <= 0) {
              EXPECT_EQ(got, 0.0) << level;
            }
            continue;
          }
          worst = std::max(worst, std::abs(got - expected) / expected);
          ++compared;
        }
    EXPECT_GT(compared, 3) << "level " << level;
    EXPECT_LT(worst, 0.01) << "level " << level << " s=" << s << " (" << compared << " texels)";
  }
}

TEST(EnvPrefilter, MeanRadianceIsPreservedAcrossLevels) {
  // A synthetic map with a small hot spot (a sun of 2000x the sky) and a gradient.
  EnvMap m;
  m.width = 256, m.height = 128;
  m.rgb.assign(size_t(256) * 128 * 3, 0.0f);
  const Eigen::Vector3d sun = Eigen::Vector3d(0.3, 0.6, -0.5).normalized();
  for (int j = 0; j < m.height; ++j)
    for (int i = 0; i < m.width; ++i) {
      const Eigen::Vector3d w = equirect_texel_direction(m.width, m.height, i, j);
      const float sky = 0.5f + 0.4f * float(w.y());
      const float hot = w.dot(sun) > std::cos(0.05) ? 2000.0f : 0.0f;
      m.set_texel(i, j, Eigen::Vector3f(sky + hot, sky, 0.2f));
    }
  const PrefilteredEnvMap chain = prefilter_phong(m, {64, 5, 2});
  const Eigen::Vector3d mean0 = mean_radiance(chain.levels[0]);
  for (size_t i = 1; i < chain.levels.size(); ++i) {
    const Eigen::Vector3d mean = mean_radiance(chain.levels[i]);
    for (int ch = 0; ch < 3; ++ch)
      EXPECT_NEAR(mean[ch], mean0[ch], 0.005 * mean0[ch]) << "level " << i << " channel " << ch;
  }
}

// The default chain of a shared map (what the renderer uploads):
//  * its mean radiance is the same at every level;
//  * levels 2 to 5 match the Phong convolution summed directly over all texels of the full
//    1024x512 equirect map (no cube map, no culling, no renormalisation) at a few texel
//    directions. The full resolution matters: the sun's position is quantised to a texel in
//    any coarser reference. Measured worst relative error per level: 0.6, 1.1, 0.9, 0.7 %.
TEST(EnvPrefilter, SharedMapChainMatchesDirectConvolution) {
  SUBDIV_REQUIRE_SHARED();
  const EnvMap m = load_env_map(subdiv::test::shared_dir() + "/envmaps/venice_sunset_1k.hdr");
  const PrefilteredEnvMap chain = prefilter_phong(m);
  ASSERT_EQ(chain.levels.size(), 6u);
  ASSERT_EQ(chain.levels[5].size, 4);
  const Eigen::Vector3d mean0 = mean_radiance(chain.levels[0]);
  for (size_t i = 1; i < chain.levels.size(); ++i) {
    const Eigen::Vector3d mean = mean_radiance(chain.levels[i]);
    for (int ch = 0; ch < 3; ++ch) EXPECT_NEAR(mean[ch], mean0[ch], 0.005 * mean0[ch]) << "level " << i;
  }

  std::vector<Eigen::Vector3d> dir, power;
  for (int j = 0; j < m.height; ++j)
    for (int i = 0; i < m.width; ++i) {
      dir.push_back(equirect_texel_direction(m.width, m.height, i, j));
      power.push_back(equirect_texel_solid_angle(m.width, m.height, j) * m.texel(i, j).cast<double>());
    }
  for (int level = 2; level < 6; ++level) {
    const CubeMap& c = chain.levels[level];
    const double s = chain.exponents[level];
    const int squarings = static_cast<int>(std::lround(std::log2(s)));
    ASSERT_EQ(std::exp2(squarings), s);  // s = 4^k: d^s by repeated squaring, exactly
    double worst = 0;
    for (int face = 0; face < 6; ++face)
      for (int k = 0; k < 2; ++k) {
        const int i = (k * 5 + face) % c.size, j = (k * 3 + 2 * face) % c.size;
        const Eigen::Vector3d r = cube_texel_direction(face, c.size, i, j);
        Eigen::Vector3d ref = Eigen::Vector3d::Zero();
        for (size_t t = 0; t < dir.size(); ++t) {
          double lobe = r.dot(dir[t]);
          if (lobe <= 0) continue;
          for (int q = 0; q < squarings; ++q) lobe *= lobe;
          ref += (s + 1) / (2 * kPi) * lobe * power[t];
        }
        const Eigen::Vector3d got = c.texel(face, i, j).cast<double>();
        worst = std::max(worst, (got - ref).cwiseAbs().maxCoeff() / ref.maxCoeff());
      }
    EXPECT_LT(worst, 0.02) << "level " << level << " s=" << s;
  }
}
