// Strip tessellation (tess_internal.h, build_strips): the adaptive mode's alternative for
// all-quad meshes whose deviation is spread evenly, where a quadtree can at best match the
// best uniform grid (the cube: every face has the same error everywhere, to 1.6x).
//
// The base edges fall into chords (quad strips: opposite edges of a quad are one chord);
// every edge of a chord gets the same number of uniform samples, so neighbouring faces meet
// vertex for vertex. A face whose chords have a and b segments is then filled with the
// fewest triangles that meet the tolerance, by measurement, among
//   - the a x b grid (each cell split along its shorter diagonal), and
//   - staggered rows: b rows of vertices (b even) alternately at u = i/a and at the cell
//     midpoints (i + 1/2)/a plus u = 0, 1, zipped into near-isosceles triangles, which
//     need fewer triangles than right ones for the same deviation on a surface curved about
//     equally in all directions (the linear interpolation error of a quadratic is half the
//     curvature times the squared circumradius: R^2 / area is 1 for a right isosceles
//     triangle, 0.78 for an isosceles one with equal base and height); and the same with
//     rows along v (a even).
// After either, an interior diagonal is flipped while that lowers the larger measured
// deviation of its two triangles (near a valence-3 EV the parameter square is a 120 degree
// rhombus on the surface, and the row pattern's diagonals there are the long ones).
// Chord counts: the smallest uniform count meeting the tolerance, then each chord in turn
// one or two segments fewer while all its faces still meet it and the total drops. Last,
// staggered rows of their own lengths per face (polish: interior rows lose segments where
// the face has slack).
// Every face is measured exactly as its triangles are emitted, at the same barycentric
// lattice as the quadtrees, and the final output once more by measure_deviation.
#include "subdiv/tessellate/internal/tess_internal.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <map>
#include <numeric>
#include <unordered_map>

namespace subdiv::tess {
namespace {

enum class Pattern : char { Grid, RowsU, RowsV };

constexpr double kFlipGain = 1.4;           // plans measured above kFlipGain x tolerance are given up
constexpr size_t kPolishTriangles = 10000;  // per-row counts only below this size (each try re-measures a face)

// One face's triangulation in its (u, v), with the measured deviation of each triangle.
struct Plan {
  std::vector<UV> uv;
  std::vector<Vec3> P;
  std::vector<std::array<int, 3>> tri;  // counter-clockwise in (u, v)
  std::vector<double> dev;
  double max_dev() const { return dev.empty() ? 0.0 : *std::max_element(dev.begin(), dev.end()); }
};

size_t pattern_triangles(Pattern p, int a, int b) {
  switch (p) {
    case Pattern::Grid:
      return size_t(2) * a * b;
    case Pattern::RowsU:
      return size_t(b) * (2 * a + 1);
    case Pattern::RowsV:
      return size_t(a) * (2 * b + 1);
  }
  return 0;
}

class FacePlanner {
 public:
  FacePlanner(const LimitEvaluator& eval, int order, double tol) : eval_(eval), order_(order), tol_(tol) {}

  // The plan of face f with a segments along u (edges 0, 2) and b along v (edges 1, 3).
  // Rows patterns: `row_counts` (M + 1 entries, the first and last the chord count) gives
  // each row its own number of segments; empty: all rows the chord count.
  Plan build(int f, int a, int b, Pattern p, bool searching = false, const std::vector<int>& row_counts = {}) const {
    Plan pl;
    if (p == Pattern::Grid) {
      grid(a, b, pl);
    } else {
      // Rows along the plan's s with n segments, M (even) rows; (u, v) = (s, t) or (t, s).
      const bool swap = p == Pattern::RowsV;
      const int n = swap ? b : a, M = swap ? a : b;
      rows(row_counts.empty() ? std::vector<int>(M + 1, n) : row_counts, M, pl);
      if (swap) {
        for (UV& x : pl.uv) std::swap(x[0], x[1]);
        for (auto& t : pl.tri) std::swap(t[1], t[2]);  // the swap mirrors: keep counter-clockwise
      }
    }
    pl.P.resize(pl.uv.size());
    for (size_t i = 0; i < pl.uv.size(); ++i) pl.P[i] = eval_.evaluate(f, pl.uv[i][0], pl.uv[i][1]).P;
    if (p == Pattern::Grid) split_cells(a, b, pl);
    // Flips cannot rescue a plan far over the tolerance (on the cube they lowered the worst
    // triangle by at most 27%), so a search stops measuring at the first triangle over 1.4x
    // the tolerance, and plans above that are not flipped.
    pl.dev.assign(pl.tri.size(), 0.0);
    for (size_t t = 0; t < pl.tri.size(); ++t) {
      pl.dev[t] = measure(f, pl, pl.tri[t]);
      if (searching && pl.dev[t] > kFlipGain * tol_) return pl;
    }
    // A search only asks whether the face can meet the tolerance: a plan already within it
    // is not flipped (flips never raise the worst triangle, so the final build, which flips,
    // meets it too, with the same triangle count).
    const double worst = pl.max_dev();
    if (worst <= kFlipGain * tol_ && !(searching && worst <= tol_)) flip(f, pl);
    return pl;
  }

 private:
  double measure(int f, const Plan& pl, const std::array<int, 3>& t) const {
    DeviationSample s;
    return triangle_deviation(eval_, f, pl.P[t[0]], pl.P[t[1]], pl.P[t[2]], pl.uv[t[0]], pl.uv[t[1]], pl.uv[t[2]],
                              order_, s);
  }

  static void grid(int a, int b, Plan& pl) {
    for (int j = 0; j <= b; ++j)
      for (int i = 0; i <= a; ++i) pl.uv.push_back({double(i) / a, double(j) / b});
  }
  // Cells split as finish() splits quads (shorter diagonal in space).
  static void split_cells(int a, int b, Plan& pl) {
    auto id = [&](int i, int j) { return j * (a + 1) + i; };
    for (int j = 0; j < b; ++j)
      for (int i = 0; i < a; ++i) {
        const int c0 = id(i, j), c1 = id(i + 1, j), c2 = id(i + 1, j + 1), c3 = id(i, j + 1);
        if (split_02(pl.P[c0], pl.P[c1], pl.P[c2], pl.P[c3])) {
          pl.tri.push_back({c0, c1, c2});
          pl.tri.push_back({c0, c2, c3});
        } else {
          pl.tri.push_back({c0, c1, c3});
          pl.tri.push_back({c1, c2, c3});
        }
      }
  }
  // M + 1 rows at t = j / M: even rows at s = i / n_j, odd rows at 0, (i + 1/2) / n_j, 1;
  // each strip zipped left to right (advance the row whose next edge has the smaller
  // midpoint).
  static void rows(const std::vector<int>& counts, int M, Plan& pl) {
    std::vector<int> prev, cur;
    for (int j = 0; j <= M; ++j) {
      cur.clear();
      const int n = counts[j];
      const double t = j == M ? 1.0 : double(j) / M;
      auto add = [&](double s) {
        cur.push_back(static_cast<int>(pl.uv.size()));
        pl.uv.push_back({s, t});
      };
      if (j % 2 == 0) {
        for (int i = 0; i <= n; ++i) add(i == n ? 1.0 : double(i) / n);
      } else {
        add(0.0);
        for (int i = 0; i < n; ++i) add((i + 0.5) / n);
        add(1.0);
      }
      if (j > 0) {
        size_t x = 0, y = 0;
        auto s = [&](int v) { return pl.uv[v][0]; };
        while (x + 1 < prev.size() || y + 1 < cur.size()) {
          const bool lower =
              y + 1 >= cur.size() || (x + 1 < prev.size() && s(prev[x]) + s(prev[x + 1]) <= s(cur[y]) + s(cur[y + 1]));
          if (lower) {
            pl.tri.push_back({prev[x], prev[x + 1], cur[y]});
            ++x;
          } else {
            pl.tri.push_back({prev[x], cur[y + 1], cur[y]});
            ++y;
          }
        }
      }
      std::swap(prev, cur);
    }
  }

  // Greedy measured flips of interior diagonals (both triangles stay counter-clockwise).
  void flip(int f, Plan& pl) const {
    auto area2 = [&](int o, int p, int q) {
      const UV &A = pl.uv[o], &B = pl.uv[p], &C = pl.uv[q];
      return (B[0] - A[0]) * (C[1] - A[1]) - (B[1] - A[1]) * (C[0] - A[0]);
    };
    const int nv = static_cast<int>(pl.uv.size());
    std::unordered_map<long long, int> half;  // directed edge (from, to) -> triangle * 3 + corner
    auto key = [&](int x, int y) { return static_cast<long long>(x) * nv + y; };
    for (int pass = 0; pass < 8; ++pass) {
      half.clear();
      for (int t = 0; t < static_cast<int>(pl.tri.size()); ++t)
        for (int k = 0; k < 3; ++k) half[key(pl.tri[t][k], pl.tri[t][(k + 1) % 3])] = t * 3 + k;
      bool changed = false;
      for (int t1 = 0; t1 < static_cast<int>(pl.tri.size()); ++t1)
        for (int k = 0; k < 3; ++k) {
          const int x = pl.tri[t1][k], y = pl.tri[t1][(k + 1) % 3];
          if (x > y) continue;  // each interior edge once
          auto it = half.find(key(y, x));
          if (it == half.end()) continue;
          const int t2 = it->second / 3, k2 = it->second % 3;
          if (pl.tri[t2][k2] != y || pl.tri[t2][(k2 + 1) % 3] != x) continue;  // changed this pass
          const int c = pl.tri[t1][(k + 2) % 3], d = pl.tri[t2][(k2 + 2) % 3];
          const std::array<int, 3> n1{x, d, c}, n2{d, y, c};
          if (area2(x, d, c) <= 1e-14 || area2(d, y, c) <= 1e-14) continue;  // not convex
          const double e1 = measure(f, pl, n1), e2 = measure(f, pl, n2);
          if (std::max(e1, e2) >= std::max(pl.dev[t1], pl.dev[t2]) * (1 - 1e-9)) continue;
          pl.tri[t1] = n1, pl.tri[t2] = n2, pl.dev[t1] = e1, pl.dev[t2] = e2;
          changed = true;
        }
      if (!changed) break;
    }
  }

  const LimitEvaluator& eval_;
  int order_;
  double tol_;
};

// Per face: the fewest triangles meeting the tolerance for its chord counts (a, b).
struct Choice {
  bool ok = false;
  Pattern pattern = Pattern::Grid;
  size_t triangles = 0;
  std::vector<int> rows;  // Rows patterns after polish(): segments per row (empty: uniform)
};

// Triangles of a rows plan with these per-row segment counts (even rows n + 1 vertices,
// odd rows n + 2; a strip zips its two rows into (vertices - 1) + (vertices - 1)).
size_t rows_triangles(const std::vector<int>& counts) {
  size_t n = 0;
  for (size_t j = 0; j + 1 < counts.size(); ++j) n += counts[j] + (j % 2) + counts[j + 1] + ((j + 1) % 2);
  return n;
}

class StripSearch {
 public:
  StripSearch(const BaseTopology& T, const LimitEvaluator& eval, const TessellateOptions& opts, double tol)
      : T_(T), planner_(eval, std::max(opts.measure_samples, 2), tol), tol_(tol) {
    const int ne = static_cast<int>(T.edge_from.size());
    std::vector<int> parent(ne);
    std::iota(parent.begin(), parent.end(), 0);
    auto find = [&](int e) {
      while (parent[e] != e) e = parent[e] = parent[parent[e]];
      return e;
    };
    for (int f = 0; f < T.n_faces(); ++f) {
      if (T.hole[f]) continue;
      const int* E = &T.edges[T.offset[f]];
      parent[find(E[0])] = find(E[2]);
      parent[find(E[1])] = find(E[3]);
    }
    std::map<int, int> id;
    chord_.resize(ne);
    for (int e = 0; e < ne; ++e) chord_[e] = id.emplace(find(e), static_cast<int>(id.size())).first->second;
    faces_of_.resize(id.size());
    choice_.resize(T.n_faces());
    for (int f = 0; f < T.n_faces(); ++f)
      if (!T.hole[f]) {
        faces_.push_back(f);
        faces_of_[chord_u(f)].push_back(f);
        if (chord_v(f) != chord_u(f)) faces_of_[chord_v(f)].push_back(f);
      }
  }

  int chord_u(int f) const { return chord_[T_.edges[T_.offset[f]]]; }
  int chord_v(int f) const { return chord_[T_.edges[T_.offset[f] + 1]]; }
  int edge_count(int e) const { return count_[chord_[e]]; }
  int a(int f) const { return count_[chord_u(f)]; }
  int b(int f) const { return count_[chord_v(f)]; }
  Pattern pattern(int f) const { return choice_[f].pattern; }
  const std::vector<int>& rows(int f) const { return choice_[f].rows; }
  const FacePlanner& planner() const { return planner_; }

  // Chord counts with fewer than `beat` triangles in all; false if none was found within
  // the budget (a uniform count needing more than 1.5 beat triangles is not tried).
  bool search(size_t beat) {
    const double budget = 1.5 * double(beat);
    const double nq = double(faces_.size());
    const int cap = static_cast<int>(std::sqrt(budget / (2 * nq)));  // largest count in the budget
    if (cap < 1) return false;
    int lo = 0, hi = 1;  // uniform count: lo fails, hi passes
    for (;; hi = std::min(2 * hi, cap)) {
      if (try_uniform(hi)) break;
      if (hi == cap) return false;
      lo = hi;
    }
    while (hi - lo > 1) {
      const int mid = (lo + hi) / 2;
      (try_uniform(mid) ? hi : lo) = mid;
    }
    count_.assign(faces_of_.size(), hi);
    set_choices(faces_);
    size_t total = triangles();
    for (int round = 0; round < 16; ++round) {
      bool improved = false;
      for (size_t c = 0; c < faces_of_.size(); ++c) {
        if (faces_of_[c].empty()) continue;
        const int was = count_[c];
        for (int d = 1; d <= 2 && was - d >= 1; ++d) {
          count_[c] = was - d;
          std::vector<std::pair<int, Choice>> saved;
          for (int f : faces_of_[c]) saved.push_back({f, choice_[f]});
          if (set_choices(faces_of_[c])) {
            const size_t now = triangles();
            if (now < total) {
              total = now, improved = true;
              break;
            }
          }
          for (auto& [f, ch] : saved) choice_[f] = ch;
          count_[c] = was;
        }
      }
      if (!improved) break;
    }
    if (total < beat) polish(beat);
    return total < beat;
  }

  // Per face with an even chord count across its rows: rows of their own lengths. Starting
  // from staggered rows at the chord count, every interior row in turn loses a segment
  // while the face still meets the tolerance (the cube's 12 x 12 faces: 300 -> 268
  // triangles, fewer than the 288 of their grid, as the middle rows carry less deviation);
  // kept where fewer triangles than the face's choice. Skipped for large outputs (each try
  // re-measures the face).
  void polish(size_t beat) {
    if (beat > kPolishTriangles) return;
    tbb::parallel_for(size_t(0), faces_.size(), [&](size_t i) {
      const int f = faces_[i], a = this->a(f), b = this->b(f);
      Choice& c = choice_[f];
      for (Pattern p : {Pattern::RowsU, Pattern::RowsV}) {
        const int n = p == Pattern::RowsU ? a : b, M = p == Pattern::RowsU ? b : a;
        if (M % 2 != 0 || M < 2) continue;
        std::vector<int> counts(M + 1, n);
        if (planner_.build(f, a, b, p, true, counts).max_dev() > tol_) continue;
        for (bool improved = true; improved;) {
          improved = false;
          for (int j = 1; j < M; ++j) {
            if (counts[j] <= 1) continue;
            --counts[j];
            if (planner_.build(f, a, b, p, true, counts).max_dev() <= tol_)
              improved = true;
            else
              ++counts[j];
          }
        }
        const size_t tris = rows_triangles(counts);
        if (tris < c.triangles) c = {true, p, tris, counts};
      }
    });
  }

  size_t triangles() const {
    size_t n = 0;
    for (int f : faces_) n += choice_[f].triangles;
    return n;
  }

 private:
  // Chooses every face of the list for the current counts; false if one fails (then the
  // others may be left unevaluated: the search stops at the first failure).
  bool set_choices(const std::vector<int>& fs) {
    std::vector<std::tuple<int, int, int>> keys(fs.size());
    for (size_t i = 0; i < fs.size(); ++i) keys[i] = {fs[i], a(fs[i]), b(fs[i])};
    std::vector<Choice> out(fs.size());
    std::vector<char> done(fs.size(), 0);
    std::atomic<bool> fail{false};
    tbb::parallel_for(size_t(0), fs.size(), [&](size_t i) {  // the cache is only read here
      if (fail.load(std::memory_order_relaxed)) return;
      if (auto it = cache_.find(keys[i]); it != cache_.end()) {
        out[i] = it->second;
      } else {
        auto [f, aa, bb] = keys[i];
        out[i] = choose(f, aa, bb);
        done[i] = 1;
      }
      if (!out[i].ok) fail = true;
    });
    for (size_t i = 0; i < fs.size(); ++i)
      if (done[i]) cache_[keys[i]] = out[i];
    if (fail) return false;
    for (size_t i = 0; i < fs.size(); ++i) choice_[fs[i]] = out[i];
    return true;
  }
  Choice choose(int f, int a, int b) const {
    std::vector<Pattern> order = {Pattern::Grid};
    if (b % 2 == 0) order.push_back(Pattern::RowsU);
    if (a % 2 == 0) order.push_back(Pattern::RowsV);
    std::stable_sort(order.begin(), order.end(),
                     [&](Pattern x, Pattern y) { return pattern_triangles(x, a, b) < pattern_triangles(y, a, b); });
    for (Pattern p : order)
      if (planner_.build(f, a, b, p, true).max_dev() <= tol_) return {true, p, pattern_triangles(p, a, b), {}};
    return {false, Pattern::Grid, 0, {}};
  }
  bool try_uniform(int c) {
    count_.assign(faces_of_.size(), c);
    return set_choices(faces_);
  }

  const BaseTopology& T_;
  FacePlanner planner_;
  double tol_;
  std::vector<int> chord_;                  // per edge
  std::vector<std::vector<int>> faces_of_;  // per chord: its faces
  std::vector<int> faces_;                  // non-hole faces
  std::vector<int> count_;                  // per chord: segments per edge
  std::vector<Choice> choice_;              // per face
  std::map<std::tuple<int, int, int>, Choice> cache_;
};

}  // namespace

bool build_strips(const Mesh& mesh, const LimitEvaluator& eval, const BaseTopology& T, const TessellateOptions& opts,
                  size_t beat, Tessellation& t) {
  for (int f = 0; f < T.n_faces(); ++f)
    if (!T.hole[f] && T.size(f) != 4) return false;
  StripSearch S(T, eval, opts, t.tolerance);
  if (!S.search(beat)) return false;

  // Numbering: used base vertices, edge interior samples, then each face's interior vertices.
  const int nf = T.n_faces(), ne = static_cast<int>(T.edge_from.size());
  std::vector<int> vertex(T.vertex_owner.size(), -1), edge_offset(ne, 0), samples(ne);
  for (int e = 0; e < ne; ++e) samples[e] = S.edge_count(e);
  int count = 0;
  for (size_t v = 0; v < T.vertex_owner.size(); ++v)
    if (T.vertex_owner[v] >= 0) vertex[v] = count++;
  for (int e = 0; e < ne; ++e) {
    edge_offset[e] = count;
    if (T.edge_owner[e] >= 0) count += samples[e] - 1;
  }
  std::vector<Plan> plans(nf);
  tbb::parallel_for(0, nf, [&](int f) {
    if (!T.hole[f]) plans[f] = S.planner().build(f, S.a(f), S.b(f), S.pattern(f), false, S.rows(f));
  });
  std::vector<int> face_offset(nf + 1, count);
  for (int f = 0; f < nf; ++f) {
    int own = 0;
    for (const UV& x : plans[f].uv) own += x[0] > 0 && x[0] < 1 && x[1] > 0 && x[1] < 1;
    face_offset[f] = count;
    count += own;
  }
  face_offset[nf] = count;
  Records rec;
  rec.resize(count);
  std::vector<FaceOut> faces(nf);
  std::vector<int> levels(nf, -1);
  tbb::parallel_for(0, nf, [&](int f) {
    if (T.hole[f]) return;
    const Plan& pl = plans[f];
    const int a = S.a(f), b = S.b(f);
    levels[f] = std::max(a, b);
    std::vector<int> g(pl.uv.size());
    int next = face_offset[f];
    for (size_t i = 0; i < pl.uv.size(); ++i) {
      const double u = pl.uv[i][0], v = pl.uv[i][1];
      int k, p;  // boundary sample p of local edge k, counted from corner k
      if (v == 0)
        k = 0, p = static_cast<int>(std::lround(u * a));
      else if (u == 1)
        k = 1, p = static_cast<int>(std::lround(v * b));
      else if (v == 1)
        k = 2, p = static_cast<int>(std::lround((1 - u) * a));
      else if (u == 0)
        k = 3, p = static_cast<int>(std::lround((1 - v) * b));
      else {
        g[i] = next++;
        rec.set(g[i], f, pl.uv[i]);
        continue;
      }
      const EdgeSampleRef r = edge_sample(T, vertex, edge_offset, samples, f, k, p);
      g[i] = r.index;
      if (r.owned) rec.set(g[i], f, pl.uv[i]);
    }
    FaceOut& out = faces[f];
    for (const auto& tr : pl.tri) {
      for (int c : tr) out.fv.push_back(g[c]), out.uv.push_back(pl.uv[c]);
      out.size.push_back(3);
    }
  });
  Tessellation s;
  s.diagonal = t.diagonal;
  s.tolerance = t.tolerance;
  finish(mesh, eval, std::move(rec), faces, opts, s);
  s.max_deviation = measure_deviation(s, eval, std::max(opts.measure_samples, 2));
  if (s.max_deviation.distance > s.tolerance) return false;  // rounding between faces: keep the quadtrees
  s.face_level = std::move(levels);
  s.layout = TessLayout::Strips;
  s.root_grid = 0;
  s.passes = 0;
  s.tolerance_met = true;
  t = std::move(s);
  return true;
}

}  // namespace subdiv::tess
