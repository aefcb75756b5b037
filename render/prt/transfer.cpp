#include "render/prt/transfer.h"

#include "render/core/ray_scene.h"
#include "render/prt/prt_directions.h"
#include "render/prt/sh_basis.h"

#include <Eigen/Core>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/enumerable_thread_specific.h>

#include <chrono>
#include <cmath>
#include <cstring>
#include <mutex>
#include <stdexcept>
#include <thread>

namespace subdiv::render {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr size_t kBlock = 32;  // vertices a task: the unit of progress and of cancellation

// A front hit the bounces gather from: the triangle, the barycentrics of its corners 1 and 2,
// and the direction's weight max(n.w, 0) dw.
struct BounceHit {
  int triangle;
  float u, v, weight;
};

// Everything the per-vertex loop reads, built once.
struct Setup {
  const SurfaceMesh& mesh;
  const PrtSettings& s;
  int K = 0;
  DirectionSet dirs;
  std::vector<float> table;  // SH: dirs x K basis values
  std::vector<glm::vec3> lights;
  float offset = 0.0f;  // ray origins move this far along the normal (self-hits)
  bool trace_samples = false, need_hits = false;
  Setup(const SurfaceMesh& m, const PrtSettings& settings) : mesh(m), s(settings) {}
};

DirectionSet make_directions(const PrtSettings& s) {
  if (s.basis == PrtBasis::Haar) return cube_stratified(s.haar_size, prt_directions_per_texel(s), s.seed);
  return spherical_fibonacci(s.samples, s.seed);
}

float bounds_diagonal(const SurfaceMesh& m) {
  glm::vec3 lo(std::numeric_limits<float>::max()), hi(-std::numeric_limits<float>::max());
  for (const glm::vec3& p : m.positions) lo = glm::min(lo, p), hi = glm::max(hi, p);
  return glm::length(hi - lo);
}

// Per-thread scratch of the direct pass.
struct Scratch {
  std::vector<Ray> rays;
  std::vector<int> sample;    // direction index of each ray
  std::vector<float> cosine;  // n . direction of each ray
  std::vector<unsigned char> blocked;
  std::vector<RayHit> hits;
  std::vector<double> acc;
  std::vector<float> accf, texels;
};

// The direct (unshadowed or shadowed) transfer of vertex v into row[0..K), and, for the
// bounces, its front hits appended to `bounce`. Returns the rays traced.
std::uint64_t direct_transfer(const Setup& S, const RayScene* scene, size_t v, Scratch& w, float* row,
                              std::vector<BounceHit>& bounce) {
  const glm::vec3 n = glm::normalize(S.mesh.normals[v]);
  const glm::vec3 p = S.mesh.positions[v] + S.offset * n;
  std::uint64_t traced = 0;
  w.acc.assign(S.K, 0.0);
  w.accf.assign(S.K, 0.0f);
  if (S.trace_samples || S.s.basis != PrtBasis::Lights) {
    w.rays.clear(), w.sample.clear(), w.cosine.clear();
    for (size_t i = 0; i < S.dirs.directions.size(); ++i)
      if (const float c = glm::dot(n, S.dirs.directions[i]); c > 0.0f) {
        w.rays.push_back(Ray{p, S.dirs.directions[i], 0.0f, 1e30f});
        w.sample.push_back(static_cast<int>(i));
        w.cosine.push_back(c);
      }
    const size_t m = w.rays.size();
    w.blocked.assign(m, 0);
    if (S.need_hits) {
      w.hits.resize(m);
      scene->intersect(w.rays.data(), m, w.hits.data());
      for (size_t r = 0; r < m; ++r) w.blocked[r] = w.hits[r].triangle >= 0;
      traced += m;
    } else if (scene && S.s.transport != PrtTransport::Unshadowed && S.s.basis != PrtBasis::Lights) {
      scene->occluded(w.rays.data(), m, w.blocked.data());
      traced += m;
    }
    if (S.s.basis == PrtBasis::Haar) w.texels.assign(S.K, 0.0f);
    for (size_t r = 0; r < m; ++r) {
      const int i = w.sample[r];
      const float weight = w.cosine[r] * S.dirs.weights[i];
      if (w.blocked[r]) {
        if (S.need_hits && w.hits[r].front)
          bounce.push_back(BounceHit{w.hits[r].triangle, w.hits[r].u, w.hits[r].v, weight});
        continue;
      }
      if (S.s.basis == PrtBasis::SphericalHarmonics) {  // float: the loop vectorises (element-wise)
        Eigen::Map<Eigen::VectorXf>(w.accf.data(), S.K) +=
            weight * Eigen::Map<const Eigen::VectorXf>(&S.table[static_cast<size_t>(i) * S.K], S.K);
      } else if (S.s.basis == PrtBasis::Haar) {
        w.texels[S.dirs.texel[i]] += weight;
      }
    }
  }
  if (S.s.basis == PrtBasis::Lights) {  // exact directional lights, one ray each
    w.rays.clear(), w.sample.clear();
    for (int k = 0; k < S.K; ++k)
      if (glm::dot(n, S.lights[k]) > 0.0f) {
        w.rays.push_back(Ray{p, S.lights[k], 0.0f, 1e30f});
        w.sample.push_back(k);
      }
    w.blocked.assign(w.rays.size(), 0);
    if (scene && S.s.transport != PrtTransport::Unshadowed) {
      scene->occluded(w.rays.data(), w.rays.size(), w.blocked.data());
      traced += w.rays.size();
    }
    for (size_t r = 0; r < w.rays.size(); ++r)
      if (!w.blocked[r]) w.acc[w.sample[r]] = glm::dot(n, S.lights[w.sample[r]]);
  }
  if (S.s.basis == PrtBasis::Haar) {
    haar_forward_cube(w.texels.data(), S.s.haar_size);
    std::copy(w.texels.begin(), w.texels.end(), row);
  } else if (S.s.basis == PrtBasis::SphericalHarmonics) {
    std::copy(w.accf.begin(), w.accf.end(), row);
  } else {
    for (int k = 0; k < S.K; ++k) row[k] = static_cast<float>(w.acc[k]);
  }
  return traced;
}

// Runs body(first, last) over blocks of vertices on all cores while the calling thread reports
// progress; stops early when `stop` is raised. Returns false when stopped.
template <class Body>
bool for_vertex_blocks(size_t n, const PrtRunOptions& run, size_t done0, size_t total, Body&& body) {
  std::atomic<size_t> done{0};
  std::atomic<bool> finished{false};
  auto stopped = [&] { return run.stop && run.stop->load(); };
  std::thread reporter;
  if (run.progress)
    reporter = std::thread([&] {
      while (!finished.load()) {
        std::this_thread::sleep_for(std::chrono::milliseconds(100));
        if (!finished.load()) run.progress(done0 + done.load(), total);
      }
    });
  tbb::parallel_for(tbb::blocked_range<size_t>(0, (n + kBlock - 1) / kBlock, 1),
                    [&](const tbb::blocked_range<size_t>& r) {
                      flush_denormals();
                      for (size_t b = r.begin(); b != r.end(); ++b) {
                        if (stopped()) return;
                        const size_t first = b * kBlock, last = std::min(n, first + kBlock);
                        body(b, first, last);
                        done += last - first;
                      }
                    });
  finished = true;
  if (reporter.joinable()) reporter.join();
  return !stopped();
}

// The bounces (interreflected): T^b(v) = albedo/pi sum_hits weight * T^(b-1)(hit), summed into T.
void add_bounces(const Setup& S, const std::vector<std::vector<BounceHit>>& hits, std::vector<float>& T,
                 const PrtRunOptions& run, PrtStats& stats) {
  const size_t nv = S.mesh.positions.size();
  const size_t K = S.K;
  std::vector<float> prev = T, next(T.size());
  double norm0 = 0.0;
  for (float x : T) norm0 += double(x) * x;
  norm0 = std::sqrt(norm0);
  const float scale = static_cast<float>(S.s.albedo / kPi);
  for (int b = 1; b <= S.s.bounces; ++b) {
    const bool ok =
        for_vertex_blocks(nv, run, nv * b, nv * (S.s.bounces + 1), [&](size_t blk, size_t first, size_t last) {
          const std::vector<BounceHit>& list = hits[blk];
          size_t h = 0;
          for (size_t v = first; v < last; ++v) {
            float* out = &next[v * K];
            std::fill(out, out + K, 0.0f);
            // Hits of a block are stored vertex after vertex, each list ended by a sentinel.
            for (; h < list.size() && list[h].triangle >= 0; ++h) {
              const BounceHit& e = list[h];
              const std::uint32_t* tri = &S.mesh.triangles[3 * static_cast<size_t>(e.triangle)];
              const float w0 = scale * e.weight * (1.0f - e.u - e.v), w1 = scale * e.weight * e.u,
                          w2 = scale * e.weight * e.v;
              const float *a = &prev[tri[0] * K], *bb = &prev[tri[1] * K], *c = &prev[tri[2] * K];
              for (size_t k = 0; k < K; ++k) out[k] += w0 * a[k] + w1 * bb[k] + w2 * c[k];
            }
            ++h;  // the sentinel
          }
        });
    if (!ok) {
      stats.cancelled = true;
      return;
    }
    double norm = 0.0;
    for (size_t i = 0; i < T.size(); ++i) T[i] += next[i], norm += double(next[i]) * next[i];
    stats.bounce_norms.push_back(norm0 > 0 ? std::sqrt(norm) / norm0 : 0.0);
    std::swap(prev, next);
  }
}

TransferOptions haar_storage(const PrtSettings& s) {
  TransferOptions o;
  o.relative_threshold = s.haar_threshold;
  o.quantisation = s.haar_bits == 8    ? TransferQuantisation::Int8
                   : s.haar_bits == 16 ? TransferQuantisation::Int16
                                       : TransferQuantisation::Float32;
  return o;
}

void hash_bytes(std::uint64_t& h, const void* data, size_t n) {
  const auto* p = static_cast<const unsigned char*>(data);
  for (size_t i = 0; i < n; ++i) h = (h ^ p[i]) * 0x100000001B3ull;
}

}  // namespace

int prt_directions_per_texel(const PrtSettings& s) {
  const int texels = 6 * s.haar_size * s.haar_size;
  return std::max(1, (s.samples + texels - 1) / texels);
}

long long prt_direction_count(const PrtSettings& s) {
  if (s.basis == PrtBasis::Haar) return 6LL * s.haar_size * s.haar_size * prt_directions_per_texel(s);
  return s.samples;
}

std::vector<glm::vec3> prt_light_directions(const PrtSettings& s) {
  if (!s.light_dirs.empty()) return s.light_dirs;
  return spherical_fibonacci(s.n_lights, 0).directions;
}

std::uint64_t transfer_key(const SurfaceMesh& m, const PrtSettings& s) {
  std::uint64_t h = 0xCBF29CE484222325ull;
  hash_bytes(h, m.positions.data(), m.positions.size() * sizeof(glm::vec3));
  hash_bytes(h, m.normals.data(), m.normals.size() * sizeof(glm::vec3));
  hash_bytes(h, m.triangles.data(), m.triangles.size() * sizeof(std::uint32_t));
  const int ints[] = {static_cast<int>(s.basis),
                      static_cast<int>(s.transport),
                      s.sh_order,
                      s.haar_size,
                      s.samples,
                      s.transport == PrtTransport::Interreflected ? s.bounces : 0,
                      s.haar_bits};
  hash_bytes(h, ints, sizeof ints);
  const double reals[] = {s.transport == PrtTransport::Interreflected ? s.albedo : 0.0, s.haar_threshold};
  hash_bytes(h, reals, sizeof reals);
  hash_bytes(h, &s.seed, sizeof s.seed);
  const auto lights = s.basis == PrtBasis::Lights ? prt_light_directions(s) : std::vector<glm::vec3>{};
  hash_bytes(h, lights.data(), lights.size() * sizeof(glm::vec3));
  return h;
}

double transfer_memory_estimate(size_t nv, const PrtSettings& s) {
  const double K = s.n_coefficients();
  const bool dense = s.basis != PrtBasis::Haar || s.transport == PrtTransport::Interreflected;
  double bytes = dense ? nv * K * 4.0 : nv * std::min(K, 2048.0) * 6.0;  // rows, or sparse entries
  if (s.transport == PrtTransport::Interreflected) {
    const double samples =
        s.basis == PrtBasis::Haar ? std::max<double>(s.samples, 6.0 * s.haar_size * s.haar_size) : s.samples;
    bytes += 2 * nv * K * 4.0 + nv * samples * 0.5 * sizeof(BounceHit);
  }
  return bytes;
}

PrtTransfer compute_transfer(const SurfaceMesh& mesh, const PrtSettings& settings, const PrtRunOptions& run) {
  check_prt_settings(settings);
  if (mesh.positions.empty() || mesh.triangles.empty()) throw std::invalid_argument("PRT: the mesh has no triangles");
  const auto t0 = std::chrono::steady_clock::now();
  Setup S(mesh, settings);
  S.K = settings.n_coefficients();
  S.need_hits = settings.transport == PrtTransport::Interreflected;
  S.trace_samples = settings.basis != PrtBasis::Lights || S.need_hits;
  S.dirs = make_directions(settings);
  S.lights = settings.basis == PrtBasis::Lights ? prt_light_directions(settings) : std::vector<glm::vec3>{};
  S.offset = 1e-5f * bounds_diagonal(mesh);
  if (settings.basis == PrtBasis::SphericalHarmonics) {
    S.table.resize(S.dirs.directions.size() * S.K);
    for (size_t i = 0; i < S.dirs.directions.size(); ++i) {
      const glm::vec3& d = S.dirs.directions[i];
      sh_basis(settings.sh_order, Eigen::Vector3f(d.x, d.y, d.z), &S.table[i * S.K]);
    }
  }
  std::unique_ptr<RayScene> scene;
  if (settings.transport != PrtTransport::Unshadowed) scene = std::make_unique<RayScene>(mesh);

  PrtTransfer out;
  out.settings = settings;
  out.key = transfer_key(mesh, settings);
  out.n_vertices = mesh.positions.size();
  out.n_coefficients = S.K;
  out.light_dirs = S.lights;
  const size_t nv = mesh.positions.size(), K = S.K;
  const bool dense = settings.basis != PrtBasis::Haar || S.need_hits;
  if (dense) out.dense.assign(nv * K, 0.0f);
  const size_t n_blocks = (nv + kBlock - 1) / kBlock;
  std::vector<std::vector<BounceHit>> hits(S.need_hits ? n_blocks : 0);
  std::unique_ptr<SparseTransferBuilder> builder;
  if (settings.basis == PrtBasis::Haar)
    builder = std::make_unique<SparseTransferBuilder>(settings.haar_size, static_cast<int>(nv), haar_storage(settings));
  tbb::enumerable_thread_specific<Scratch> scratch;
  std::atomic<std::uint64_t> rays{0};
  const size_t passes = S.need_hits ? settings.bounces + 1 : 1;
  const auto t_direct = std::chrono::steady_clock::now();
  const bool ok = for_vertex_blocks(nv, run, 0, nv * passes, [&](size_t blk, size_t first, size_t last) {
    Scratch& w = scratch.local();
    std::vector<float> row(dense ? 0 : K);
    std::vector<BounceHit> block_hits;
    std::uint64_t traced = 0;
    for (size_t v = first; v < last; ++v) {
      float* dst = dense ? &out.dense[v * K] : row.data();
      traced += direct_transfer(S, scene.get(), v, w, dst, block_hits);
      if (S.need_hits) block_hits.push_back(BounceHit{-1, 0, 0, 0});  // end of vertex v's hits
      if (!dense) builder->add(static_cast<int>(v), row.data());
    }
    if (S.need_hits) hits[blk] = std::move(block_hits);
    rays += traced;
  });
  out.stats.direct_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_direct).count();
  out.stats.rays = rays.load();
  out.stats.cancelled = !ok;
  if (ok && S.need_hits) {
    for (const auto& list : hits) out.stats.hits_stored += list.size();
    add_bounces(S, hits, out.dense, run, out.stats);
  }
  if (settings.basis == PrtBasis::Haar && !out.stats.cancelled) {
    if (dense)
      for (size_t v = 0; v < nv; ++v) builder->add(static_cast<int>(v), &out.dense[v * K]);
    out.haar = builder->build();
    out.dense.clear();
    out.dense.shrink_to_fit();
  }
  if (run.progress) run.progress(nv * passes, nv * passes);
  out.stats.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  out.stats.rays_per_second = out.stats.seconds > 0 ? out.stats.rays / out.stats.seconds : 0.0;
  return out;
}

}  // namespace subdiv::render
