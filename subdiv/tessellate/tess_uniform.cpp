// Uniform tessellation: every patch (a base quad, or one quad sub-face of an n-gon) an N x N
// grid. A base edge is sampled once, at the finer of its two faces' rates (a quad next to an
// n-gon sees 2N samples, its sub-face neighbours N each); its samples are vertices shared by
// both faces, evaluated once from one owning face (the smaller index), so positions are
// bitwise equal. A grid cell next to a finer side becomes a fan around a new vertex at the
// cell centre (transition cell), so there are no T-junctions. Hole faces are omitted.
#include "subdiv/tessellate/internal/tess_internal.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <limits>

namespace subdiv::tess {
namespace {

// Patch grid rate and the edge rate a face asks of its edges.
struct Rates {
  std::vector<int> patch;  // per face (0 for holes)
  std::vector<int> edge;   // per edge: max over its faces of their edge rate
};

Rates make_rates(const BaseTopology& T, int N) {
  Rates R;
  const int nf = static_cast<int>(T.hole.size());
  R.patch.assign(nf, 0);
  R.edge.assign(T.edge_from.size(), 0);
  for (int f = 0; f < nf; ++f) {
    if (T.hole[f]) continue;
    const int n = T.size(f);
    const int r = N;
    R.patch[f] = r;
    const int need = n == 4 ? r : 2 * r;
    for (int k = 0; k < n; ++k) {
      int& s = R.edge[T.edges[T.offset[f] + k]];
      s = std::max(s, need);
    }
  }
  return R;
}

// Global vertex numbering: used base vertices, then edge interior samples, then per face its
// own vertices (n-gon centre and spokes, patch interiors, transition-cell centres).
struct Numbering {
  std::vector<int> vertex;       // base vertex -> index (-1 unused)
  std::vector<int> edge_offset;  // first interior sample of each edge
  std::vector<int> face_offset;  // size n_faces + 1
};

// One side of a patch: s+1 vertices in counter-clockwise order with their local (s, t).
struct Side {
  std::vector<int> idx;
  std::vector<UV> st;
};

// Builds (or only counts the own vertices of) one base face.
class FaceBuilder {
 public:
  FaceBuilder(const BaseTopology& T, const Rates& R, const Numbering* N, Records* rec, int f)
      : T_(T), R_(R), N_(N), rec_(rec), f_(f), n_(T.size(f)), r_(R.patch[f]) {}

  // Number of vertices this face owns exclusively.
  int count() {
    int c = n_ == 4 ? 0 : 1 + n_ * (r_ - 1);
    for (int k = 0; k < patches(); ++k) {
      std::array<int, 4> m = multipliers(k);
      c += (r_ - 1) * (r_ - 1);
      for (int j = 0; j < r_; ++j)
        for (int i = 0; i < r_; ++i)
          if ((j == 0 || j == r_ - 1 || i == 0 || i == r_ - 1) && touches(m, i, j)) ++c;
    }
    return c;
  }

  void build(FaceOut& out) {
    const size_t cells = size_t(patches()) * r_ * r_;  // quads: 4 corners each (fans: a few more)
    out.fv.reserve(cells * 4 + 32);
    out.uv.reserve(cells * 4 + 32);
    out.size.reserve(cells + 8);
    next_ = N_->face_offset[f_] + (n_ == 4 ? 0 : 1 + n_ * (r_ - 1));
    if (n_ != 4) {  // centre and spoke samples: owned by this face
      own(N_->face_offset[f_], face_uv(0, {1.0, 1.0}));
      for (int k = 0; k < n_; ++k)
        for (int q = 1; q < r_; ++q) own(spoke(k, q), face_uv(k, {1.0, double(q) / r_}));
    }
    for (int k = 0; k < patches(); ++k) build_patch(k, out);
  }

 private:
  int patches() const { return n_ == 4 ? 1 : n_; }
  UV face_uv(int k, const UV& st) const {
    if (n_ == 4) return st;
    const int udim = subface_udim(n_);
    return {k % udim + 0.5 * st[0], k / udim + 0.5 * st[1]};
  }
  int edge_rate(int k) const { return R_.edge[T_.edges[T_.offset[f_] + (k + n_) % n_]]; }
  // Side multipliers m_i = side rate / r.
  std::array<int, 4> multipliers(int k) const {
    if (n_ == 4) {
      std::array<int, 4> m;
      for (int i = 0; i < 4; ++i) m[i] = edge_rate(i) / r_;
      return m;
    }
    return {edge_rate(k) / 2 / r_, 1, 1, edge_rate(k - 1) / 2 / r_};
  }
  bool touches(const std::array<int, 4>& m, int i, int j) const {
    return (j == 0 && m[0] > 1) || (i == r_ - 1 && m[1] > 1) || (j == r_ - 1 && m[2] > 1) || (i == 0 && m[3] > 1);
  }
  int spoke(int k, int q) const {  // spoke k: midpoint of edge k (q = 0) to the centre (q = r)
    return N_->face_offset[f_] + 1 + k * (r_ - 1) + (q - 1);
  }
  // Sample p (0..S) of base edge k counted from corner k, and whether this face owns it.
  EdgeSampleRef sample(int k, int p) const { return edge_sample(T_, N_->vertex, N_->edge_offset, R_.edge, f_, k, p); }
  void own(int idx, const UV& uv) { rec_->set(idx, f_, uv); }

  // Side i of patch k with rate s (s+1 vertices), writing the records this face owns.
  Side side(int k, int i, int s) {
    Side S;
    S.idx.resize(s + 1);
    S.st.resize(s + 1);
    for (int q = 0; q <= s; ++q) {
      const double a = double(q) / s;
      UV st = i == 0 ? UV{a, 0} : i == 1 ? UV{1, a} : i == 2 ? UV{1 - a, 1} : UV{0, 1 - a};
      if (q == s) st = i == 0 ? UV{1, 0} : i == 1 ? UV{1, 1} : i == 2 ? UV{0, 1} : UV{0, 0};
      S.st[q] = st;
      EdgeSampleRef r;
      if (n_ == 4) {  // side i is base edge i
        r = sample(i, q);
      } else if (i == 0) {  // first half of edge k
        r = sample(k, q);
      } else if (i == 3) {  // second half of edge k-1
        r = sample(k - 1, edge_rate(k - 1) / 2 + q);
      } else {  // spokes: i == 1 spoke k outwards-in, i == 2 spoke k-1 reversed
        const int sk = i == 1 ? k : (k - 1 + n_) % n_;
        const int p = i == 1 ? q : s - q;
        // The edge midpoint; the spoke's interior points and the centre are owned in build().
        r = p == 0 ? sample(sk, edge_rate(sk) / 2) : EdgeSampleRef{p == s ? N_->face_offset[f_] : spoke(sk, p), false};
      }
      S.idx[q] = r.index;
      if (r.owned) own(r.index, face_uv(k, st));
    }
    return S;
  }

  void build_patch(int k, FaceOut& out) {
    const int r = r_;
    const std::array<int, 4> m = multipliers(k);
    Side sd[4];
    for (int i = 0; i < 4; ++i) sd[i] = side(k, i, r * m[i]);
    std::vector<int> G((r + 1) * (r + 1));
    auto g = [&](int i, int j) -> int& { return G[j * (r + 1) + i]; };
    for (int i = 0; i <= r; ++i) {
      g(i, 0) = sd[0].idx[i * m[0]];
      g(i, r) = sd[2].idx[(r - i) * m[2]];
    }
    for (int j = 0; j <= r; ++j) {
      g(r, j) = sd[1].idx[j * m[1]];
      g(0, j) = sd[3].idx[(r - j) * m[3]];
    }
    for (int j = 1; j < r; ++j)
      for (int i = 1; i < r; ++i) {
        g(i, j) = next_++;
        own(g(i, j), face_uv(k, {double(i) / r, double(j) / r}));
      }
    auto st = [&](int i, int j) { return UV{double(i) / r, double(j) / r}; };
    std::vector<int> loop;
    std::vector<UV> loop_st;
    for (int j = 0; j < r; ++j)
      for (int i = 0; i < r; ++i) {
        if (!touches(m, i, j)) {
          const int c[4][2] = {{i, j}, {i + 1, j}, {i + 1, j + 1}, {i, j + 1}};
          for (auto& cc : c) {
            out.fv.push_back(g(cc[0], cc[1]));
            out.uv.push_back(face_uv(k, st(cc[0], cc[1])));
          }
          out.size.push_back(4);
          continue;
        }
        // Transition cell: its boundary (with the finer side's samples) fanned around its centre.
        loop.clear();
        loop_st.clear();
        auto run = [&](const Side& s, int from, int count) {
          for (int q = from; q < from + count; ++q) {
            loop.push_back(s.idx[q]);
            loop_st.push_back(s.st[q]);
          }
        };
        auto corner = [&](int a, int b) {
          loop.push_back(g(a, b));
          loop_st.push_back(st(a, b));
        };
        if (j == 0 && m[0] > 1)
          run(sd[0], i * m[0], m[0]);
        else
          corner(i, j);
        if (i == r - 1 && m[1] > 1)
          run(sd[1], j * m[1], m[1]);
        else
          corner(i + 1, j);
        if (j == r - 1 && m[2] > 1)
          run(sd[2], (r - i - 1) * m[2], m[2]);
        else
          corner(i + 1, j + 1);
        if (i == 0 && m[3] > 1)
          run(sd[3], (r - j - 1) * m[3], m[3]);
        else
          corner(i, j + 1);
        const int c = next_++;
        const UV cst{(i + 0.5) / r, (j + 0.5) / r};
        own(c, face_uv(k, cst));
        const int L = static_cast<int>(loop.size());
        for (int a = 0; a < L; ++a) {
          const int b = (a + 1) % L;
          out.fv.insert(out.fv.end(), {c, loop[a], loop[b]});
          out.uv.insert(out.uv.end(), {face_uv(k, cst), face_uv(k, loop_st[a]), face_uv(k, loop_st[b])});
          out.size.push_back(3);
        }
      }
  }

  const BaseTopology& T_;
  const Rates& R_;
  const Numbering* N_;
  Records* rec_;
  int f_, n_, r_;
  int next_ = 0;
};

}  // namespace

void build_uniform(const Mesh& mesh, const LimitEvaluator& eval, const BaseTopology& T, const TessellateOptions& opts,
                   Tessellation& t, ProgressStage* progress) {
  const int nf = T.n_faces();
  const Rates R = make_rates(T, opts.grid);
  Numbering N;
  N.vertex.assign(T.vertex_owner.size(), -1);
  int count = 0;
  for (size_t v = 0; v < T.vertex_owner.size(); ++v)
    if (T.vertex_owner[v] >= 0) N.vertex[v] = count++;
  N.edge_offset.resize(R.edge.size());
  for (size_t e = 0; e < R.edge.size(); ++e) {
    N.edge_offset[e] = count;
    if (R.edge[e] > 0) count += R.edge[e] - 1;
  }
  std::vector<int> own(nf, 0);
  tbb::parallel_for(0, nf, [&](int f) {
    if (!T.hole[f]) own[f] = FaceBuilder(T, R, nullptr, nullptr, f).count();
  });
  N.face_offset.resize(nf + 1);
  for (int f = 0; f < nf; ++f) {
    N.face_offset[f] = count;
    if (static_cast<long long>(count) + own[f] > std::numeric_limits<int>::max())
      throw EvalError("tessellation too large (more than 2^31 vertices)");
    count += own[f];
  }
  N.face_offset[nf] = count;
  Records rec;
  rec.resize(count);
  std::vector<FaceOut> faces(nf);
  tbb::parallel_for(0, nf, [&](int f) {
    if (!T.hole[f]) FaceBuilder(T, R, &N, &rec, f).build(faces[f]);
    if (progress) progress->item();
  });
  finish(mesh, eval, std::move(rec), faces, opts, t);
  t.face_level.assign(nf, opts.grid);
  for (int f = 0; f < nf; ++f)
    if (T.hole[f]) t.face_level[f] = -1;
}

}  // namespace subdiv::tess
