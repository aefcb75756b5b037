#include "render/prt/relight.h"

#include "render/prt/haar_cube.h"
#include "render/prt/sh_basis.h"

#include <Eigen/Dense>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace subdiv::render {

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
  const int K = t_.n_coefficients;
  using RowMajor = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  Eigen::Matrix<float, Eigen::Dynamic, 3> L(K, 3);
  for (int k = 0; k < K; ++k) L.row(k) << lighting_[k].x, lighting_[k].y, lighting_[k].z;
  const Eigen::Map<const RowMajor> T(t_.dense.data(), static_cast<Eigen::Index>(t_.n_vertices), K);
  Eigen::Map<Eigen::Matrix<float, Eigen::Dynamic, 3, Eigen::RowMajor>> E(&out[0].x,
                                                                         static_cast<Eigen::Index>(t_.n_vertices), 3);
  tbb::parallel_for(tbb::blocked_range<Eigen::Index>(0, T.rows(), 4096),
                    [&](const tbb::blocked_range<Eigen::Index>& r) {
                      const Eigen::Index n = r.end() - r.begin();
                      E.middleRows(r.begin(), n).noalias() = T.middleRows(r.begin(), n) * L;
                    });
}

}  // namespace subdiv::render
