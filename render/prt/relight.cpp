#include "render/prt/relight.h"

#include "render/prt/haar_cube.h"
#include "render/prt/internal/cpu_features.h"
#include "render/prt/sh_basis.h"

#include <Eigen/Dense>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>

#if defined(__x86_64__)
#include <immintrin.h>
#endif

namespace subdiv::render {

std::vector<glm::vec3> light_intensities_from(const std::vector<glm::vec3>& dirs, const EnvMap& given) {
  std::vector<glm::vec3> out(dirs.size(), glm::vec3(0.0f));
  if (dirs.empty()) return out;
  EnvMap m = given.width > 0 ? given : default_sky_map();
  while (m.width > 256 && m.width % 2 == 0 && m.height % 2 == 0) m = downsample(m, 2);
  std::vector<std::vector<glm::vec3>> rows(size_t(m.height), std::vector<glm::vec3>(dirs.size(), glm::vec3(0.0f)));
  tbb::parallel_for(0, m.height, [&](int j) {
    const float dw = float(equirect_texel_solid_angle(m.width, m.height, j));
    for (int i = 0; i < m.width; ++i) {
      const Eigen::Vector3d w = equirect_texel_direction(m.width, m.height, i, j);
      const glm::vec3 d(float(w.x()), float(w.y()), float(w.z()));
      size_t best = 0;
      float best_dot = -2.0f;
      for (size_t k = 0; k < dirs.size(); ++k)
        if (const float c = glm::dot(d, dirs[k]); c > best_dot) best_dot = c, best = k;
      const Eigen::Vector3f L = m.texel(i, j);
      rows[size_t(j)][best] += glm::vec3(L.x(), L.y(), L.z()) * dw;
    }
  });
  for (const auto& row : rows)
    for (size_t k = 0; k < out.size(); ++k) out[k] += row[k];
  return out;
}

glm::vec3 lights_irradiance_up(const std::vector<glm::vec3>& dirs, const std::vector<glm::vec3>& rgb) {
  glm::vec3 E(0.0f);
  for (size_t k = 0; k < dirs.size() && k < rgb.size(); ++k) E += rgb[k] * std::max(dirs[k].y, 0.0f);
  return E;
}


namespace {

// out[3v + c] = sum_k T[v K + k] L[c Kp + k] for v in [first, last): one row of T against the
// three channels of the lighting (L channel-major, zero-padded to Kp). Measured 3x faster than
// Eigen's product of the same blocks at K = 25 (docs/BENCHMARKS.md, PRT).
using DenseRelight = void (*)(const float*, size_t, size_t, int, const float*, int, float*);

void dense_relight(const float* T, size_t first, size_t last, int K, const float* L, int Kp, float* out) {
  for (size_t v = first; v < last; ++v) {
    const float* t = T + v * K;
    float r = 0.0f, g = 0.0f, b = 0.0f;
    for (int k = 0; k < K; ++k) r += t[k] * L[k], g += t[k] * L[Kp + k], b += t[k] * L[2 * Kp + k];
    out[3 * v] = r, out[3 * v + 1] = g, out[3 * v + 2] = b;
  }
}

#if (defined(__GNUC__) || defined(__clang__)) && defined(__x86_64__)
#define SUBDIV_PRT_AVX2 1
// The same with AVX2 + FMA, 8 coefficients a step, chosen at run time where the CPU has them
// (internal/cpu_features.h).
__attribute__((target("avx2,fma"))) void dense_relight_avx2(const float* T, size_t first, size_t last, int K,
                                                            const float* L, int Kp, float* out) {
  const int full = K / 8 * 8, rest = K - full;
  alignas(32) std::int32_t lanes[8];
  for (int i = 0; i < 8; ++i) lanes[i] = i < rest ? -1 : 0;
  const __m256i mask = _mm256_load_si256(reinterpret_cast<const __m256i*>(lanes));
  for (size_t v = first; v < last; ++v) {
    const float* t = T + v * K;
    __m256 r = _mm256_setzero_ps(), g = _mm256_setzero_ps(), b = _mm256_setzero_ps();
    for (int k = 0; k < full; k += 8) {
      const __m256 x = _mm256_loadu_ps(t + k);
      r = _mm256_fmadd_ps(x, _mm256_loadu_ps(L + k), r);
      g = _mm256_fmadd_ps(x, _mm256_loadu_ps(L + Kp + k), g);
      b = _mm256_fmadd_ps(x, _mm256_loadu_ps(L + 2 * Kp + k), b);
    }
    if (rest) {  // masked: never reads past the row (nor past the array at the last vertex)
      const __m256 x = _mm256_maskload_ps(t + full, mask);
      r = _mm256_fmadd_ps(x, _mm256_loadu_ps(L + full), r);
      g = _mm256_fmadd_ps(x, _mm256_loadu_ps(L + Kp + full), g);
      b = _mm256_fmadd_ps(x, _mm256_loadu_ps(L + 2 * Kp + full), b);
    }
    // [r g b b] from the three 8-lane sums.
    const __m256 s = _mm256_hadd_ps(_mm256_hadd_ps(r, g), _mm256_hadd_ps(b, b));
    const __m128 sum = _mm_add_ps(_mm256_castps256_ps128(s), _mm256_extractf128_ps(s, 1));
    alignas(16) float rgb[4];
    _mm_store_ps(rgb, sum);
    out[3 * v] = rgb[0], out[3 * v + 1] = rgb[1], out[3 * v + 2] = rgb[2];
  }
}
#endif

DenseRelight dense_relight_kernel() {
#ifdef SUBDIV_PRT_AVX2
  if (internal::relight_avx2()) return &dense_relight_avx2;
#endif
  return &dense_relight;
}

}  // namespace

CubeMap rotated_cube_map(const EnvMap& map, const glm::mat3& rotation, int size) {
  CubeMap cube = make_cube_map(size);
  const glm::mat3 Rt = glm::transpose(rotation);
  // About one lookup per map texel: a small bright source (a sun) is averaged into its cube
  // texel instead of being missed between a few samples.
  const int ss = std::clamp(map.width / (4 * size), 2, 16);
  tbb::parallel_for(0, 6 * size, [&](int fj) {
    const int f = fj / size, j = fj % size;
    for (int i = 0; i < size; ++i) {
      Eigen::Vector3d sum = Eigen::Vector3d::Zero();
      double wsum = 0.0;
      for (int sy = 0; sy < ss; ++sy)
        for (int sx = 0; sx < ss; ++sx) {
          const double st = (i + (sx + 0.5) / ss) / size, tt = (j + (sy + 0.5) / ss) / size;
          const Eigen::Vector3d d = cube_direction(f, st, tt);
          const double sc = 2 * st - 1, tc = 2 * tt - 1, r2 = 1 + sc * sc + tc * tc;
          const double w = 1.0 / (r2 * std::sqrt(r2));  // solid-angle density on the face
          const glm::vec3 r = Rt * glm::vec3(d.x(), d.y(), d.z());
          sum += w * sample_equirect(map, Eigen::Vector3d(r.x, r.y, r.z)).cast<double>();
          wsum += w;
        }
      cube.set_texel(f, i, j, (sum / wsum).cast<float>());
    }
  });
  return cube;
}

PrtRelighter::PrtRelighter(const PrtTransfer& transfer) : t_(transfer) {
  terms_ = transfer.settings.haar_terms;
  if (transfer.settings.basis == PrtBasis::Lights) intensities_.assign(transfer.n_coefficients, glm::vec3(1.0f));
}

void PrtRelighter::set_environment(const EnvMap& map) {
  switch (t_.settings.basis) {
    case PrtBasis::SphericalHarmonics:
      sh_env_ = project_sh(map, t_.settings.sh_order);
      break;
    case PrtBasis::Haar:
      env_ = map;
      break;
    case PrtBasis::Lights:
      throw std::invalid_argument("a transfer of the lights basis is lit by its lights, not by an environment map");
  }
  has_env_ = true;
  dirty_ = true;
}

void PrtRelighter::set_rotation(const glm::mat3& rotation) {
  rotation_ = rotation;
  dirty_ = true;
}

void PrtRelighter::set_terms(int terms) {
  const int all = 6 * t_.settings.haar_size * t_.settings.haar_size;
  terms_ = std::max(1, std::min(terms, all));
  dirty_ = true;
}

void PrtRelighter::set_light_intensities(const std::vector<glm::vec3>& rgb) {
  intensities_.assign(t_.n_coefficients, glm::vec3(0.0f));
  for (size_t k = 0; k < rgb.size() && k < intensities_.size(); ++k) intensities_[k] = rgb[k];
  dirty_ = true;
}

void PrtRelighter::update_lighting() {
  const int K = t_.n_coefficients;
  lighting_.assign(t_.settings.basis == PrtBasis::Haar ? 0 : K, glm::vec3(0.0f));
  kept_.clear();
  truncation_error_ = 0.0;
  if (t_.settings.basis == PrtBasis::Lights) {
    lighting_ = intensities_;
  } else if (t_.settings.basis == PrtBasis::SphericalHarmonics && has_env_) {
    Eigen::Matrix3d R;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) R(r, c) = rotation_[c][r];  // glm is column-major
    const std::vector<Eigen::Vector3d> L = ShRotation(R, t_.settings.sh_order).apply(sh_env_);
    for (int k = 0; k < K; ++k) lighting_[k] = glm::vec3(L[k].x(), L[k].y(), L[k].z());
  } else if (t_.settings.basis == PrtBasis::Haar && has_env_) {
    const int N = t_.settings.haar_size;
    const std::vector<Eigen::Vector3d> all = cube_to_haar(rotated_cube_map(env_, rotation_, N));
    const std::vector<LightingTerm> kept = select_lighting_terms(all, N, terms_);
    std::vector<char> is_kept(all.size(), 0);
    for (const LightingTerm& term : kept) {
      kept_.push_back(term.index);
      lighting_.emplace_back(term.rgb.x(), term.rgb.y(), term.rgb.z());
      is_kept[term.index] = 1;
    }
    double total = 0.0, dropped = 0.0;  // the dropped energy summed itself, not total - kept
    for (size_t i = 0; i < all.size(); ++i) {
      total += all[i].squaredNorm();
      if (!is_kept[i]) dropped += all[i].squaredNorm();
    }
    truncation_error_ = total > 0 ? std::sqrt(dropped / total) : 0.0;
  }
  dirty_ = false;
}

void PrtRelighter::relight(std::vector<glm::vec3>& out) {
  if (dirty_) update_lighting();
  out.resize(t_.n_vertices);
  if (t_.settings.basis == PrtBasis::Haar) {
    std::vector<LightingTerm> terms(kept_.size());
    for (size_t i = 0; i < kept_.size(); ++i)
      terms[i].index = kept_[i], terms[i].rgb = Eigen::Vector3d(lighting_[i].x, lighting_[i].y, lighting_[i].z);
    if (terms.empty()) {
      std::fill(out.begin(), out.end(), glm::vec3(0.0f));
      return;
    }
    t_.haar.relight(terms, &out[0].x);
    return;
  }
  // Dense: out (V x 3) = T (V x K) * L (K x 3), in blocks of vertices on all cores.
  const int K = t_.n_coefficients, Kp = (K + 7) / 8 * 8;
  std::vector<float> L(3 * static_cast<size_t>(Kp), 0.0f);  // channel-major, zero-padded to 8
  for (int k = 0; k < K; ++k) L[k] = lighting_[k].x, L[Kp + k] = lighting_[k].y, L[2 * Kp + k] = lighting_[k].z;
  const DenseRelight kernel = dense_relight_kernel();
  tbb::parallel_for(tbb::blocked_range<size_t>(0, t_.n_vertices, 4096), [&](const tbb::blocked_range<size_t>& r) {
    kernel(t_.dense.data(), r.begin(), r.end(), K, L.data(), Kp, &out[0].x);
  });
}

}  // namespace subdiv::render
