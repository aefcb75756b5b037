#include "subdiv/eval/limit_stencil.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numeric>
#include <string>

namespace subdiv {

std::vector<int> face_support(const Mesh& mesh, int face) {
  const PolyMesh& m = mesh.poly;
  std::vector<int> out;
  for (auto v : m.fv_range(m.face_handle(face)))
    for (auto g : m.vf_range(v))
      for (auto w : m.fv_range(g)) out.push_back(w.idx());
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

StencilValues chart_values(const LimitPoint& p, int chart) {
  auto scaled = [](const Vec3& x, int k) {
    return Vec3(std::ldexp(x[0], k), std::ldexp(x[1], k), std::ldexp(x[2], k));
  };
  const int k = p.depth - chart;
  return {p.P, scaled(p.du, k), scaled(p.dv, k), scaled(p.duu, 2 * k), scaled(p.duv, 2 * k), scaled(p.dvv, 2 * k)};
}

StencilValues LimitStencilTable::apply(int s, const Vec3* points) const {
  StencilValues out;
  out.fill(Vec3(0, 0, 0));
  const int* idx = support(samples_[s].face);
  const long b = begin(s), e = end(s);
  for (long k = b; k < e; ++k) {
    const Vec3& x = points[idx[k - b]];
    const StencilWeights& w = weights_[k];
    for (int c = 0; c < kStencilParts; ++c) out[c] += w[c] * x;
  }
  return out;
}

namespace {

// Greedy colouring: vertices in one face support get distinct colours. Returns the colour
// count.
int colour_vertices(int n_vertices, const std::vector<int>& offsets, const std::vector<int>& support,
                    std::vector<int>& colour) {
  const int F = static_cast<int>(offsets.size()) - 1;
  // vertex -> faces whose support holds it
  std::vector<int> count(n_vertices + 1, 0);
  for (int v : support) ++count[v + 1];
  std::partial_sum(count.begin(), count.end(), count.begin());
  std::vector<int> faces_of(support.size());
  std::vector<int> fill(count.begin(), count.end() - 1);
  for (int f = 0; f < F; ++f)
    for (int k = offsets[f]; k < offsets[f + 1]; ++k) faces_of[fill[support[k]]++] = f;
  colour.assign(n_vertices, -1);
  std::vector<int> stamp;  // stamp[c] == v: colour c is taken for v
  int n_colours = 0;
  for (int v = 0; v < n_vertices; ++v) {
    for (int k = count[v]; k < count[v + 1]; ++k) {
      const int f = faces_of[k];
      for (int j = offsets[f]; j < offsets[f + 1]; ++j) {
        const int c = colour[support[j]];
        if (c >= 0) stamp[c] = v;
      }
    }
    int c = 0;
    while (c < n_colours && stamp[c] == v) ++c;
    if (c == n_colours) {
      ++n_colours;
      stamp.push_back(-1);
    }
    colour[v] = c;
  }
  return n_colours;
}

}  // namespace

LimitStencilTable build_limit_stencils(const Mesh& mesh, const std::vector<LimitSample>& samples,
                                       const EvalOptions& opts) {
  const auto t0 = std::chrono::steady_clock::now();
  LimitStencilTable T;
  const int F = static_cast<int>(mesh.n_faces());
  const int V = static_cast<int>(mesh.n_vertices());
  T.n_control_ = V;
  T.samples_ = samples;
  T.support_offsets_.assign(F + 1, 0);
  for (int f = 0; f < F; ++f) {
    std::vector<int> s = face_support(mesh, f);
    T.support_.insert(T.support_.end(), s.begin(), s.end());
    T.support_offsets_[f + 1] = static_cast<int>(T.support_.size());
  }
  const int S = static_cast<int>(samples.size());
  T.weight_offsets_.resize(S + 1);
  T.weight_offsets_[0] = 0;
  for (int s = 0; s < S; ++s) {
    const LimitSample& q = samples[s];
    if (q.face < 0 || q.face >= F) throw EvalError("stencil sample " + std::to_string(s) + ": face out of range");
    if (q.chart < 0 || q.chart >= 1000) throw EvalError("stencil sample " + std::to_string(s) + ": chart out of range");
    T.weight_offsets_[s + 1] = T.weight_offsets_[s] + T.support_size(q.face);
  }
  T.weights_.assign(T.weight_offsets_[S], StencilWeights{});
  T.at_ev_.assign(S, 0);

  std::vector<int> colour;
  const int C = colour_vertices(V, T.support_offsets_, T.support_, colour);
  // ceil(C/3) evaluator builds, whatever the mesh's size: about 6 to 10 on quad meshes (the
  // figure once given in limit_stencil.h; docs/OPTIMIZE.md reports 16-40 colours, 6-14 builds).
  const int probes = (C + 2) / 3;
  T.stats_.colours = C;
  T.stats_.probes = probes;

  // Samples grouped by face (evaluated in batches), in sample order within a face.
  std::vector<int> order(S);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return samples[a].face < samples[b].face; });
  std::vector<int> runs{0};  // order[runs[i] .. runs[i+1]) share a face
  for (int i = 1; i <= S; ++i)
    if (i == S || samples[order[i]].face != samples[order[i - 1]].face) runs.push_back(i);
  const int n_runs = static_cast<int>(runs.size()) - 1;

  Mesh probe = mesh;
  for (int k = 0; k < probes; ++k) {
    for (int v = 0; v < V; ++v) {
      Vec3 p(0, 0, 0);
      if (colour[v] / 3 == k) p[colour[v] % 3] = 1.0;
      probe.poly.set_point(probe.poly.vertex_handle(v), p);
    }
    const LimitEvaluator eval(probe, opts);
    tbb::parallel_for(0, n_runs, [&](int r) {
      const int face = samples[order[runs[r]]].face;
      const int n = runs[r + 1] - runs[r];
      std::vector<double> uv(2 * n);
      for (int i = 0; i < n; ++i) {
        uv[2 * i] = samples[order[runs[r] + i]].u;
        uv[2 * i + 1] = samples[order[runs[r] + i]].v;
      }
      std::vector<LimitPoint> lp(n);
      eval.evaluate(face, uv.data(), n, lp.data());
      // The support vertices that this probe sets, with their channel.
      const int* sup = T.support(face);
      const int m = T.support_size(face);
      for (int i = 0; i < n; ++i) {
        const int s = order[runs[r] + i];
        const LimitPoint& p = lp[i];
        if (p.at_ev) T.at_ev_[s] = 1;
        const StencilValues cv = chart_values(p, samples[s].chart);
        for (int j = 0; j < m; ++j) {
          const int c = colour[sup[j]];
          if (c / 3 != k) continue;
          const int x = c % 3;
          StencilWeights& w = T.weights_[T.weight_offsets_[s] + j];
          // At an EV only the position is defined: the derivative weights stay zero.
          for (int part = 0; part < (p.at_ev ? 1 : kStencilParts); ++part) w[part] = cv[part][x];
        }
      }
    });
  }
  T.stats_.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return T;
}

}  // namespace subdiv
