#include "subdiv/tessellate.h"

#include "subdiv/differential.h"

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

namespace subdiv {
namespace {

using UV = std::array<double, 2>;

int subface_udim(int n) { return n < 10 ? 2 + (n > 4) : 1 + static_cast<int>(std::sqrt(float(n - 1))); }

// Base-mesh connectivity the builder needs, flattened: per face its corners and, per corner k,
// the edge from corner k to k+1 and whether the face runs along the edge's canonical
// direction (halfedge 0).
struct BaseTopology {
  std::vector<int> offset;       // per face, into verts/edges/fwd (size n_faces + 1)
  std::vector<int> verts, edges;
  std::vector<char> fwd;
  std::vector<int> edge_from, edge_to;  // canonical end vertices
  std::vector<char> hole;               // per face
  std::vector<int> vertex_owner, edge_owner;  // smallest non-hole incident face, -1 if none

  int size(int f) const { return offset[f + 1] - offset[f]; }
};

BaseTopology base_topology(const Mesh& mesh, const LimitEvaluator& eval) {
  const PolyMesh& m = mesh.poly;
  BaseTopology T;
  const int nf = static_cast<int>(m.n_faces());
  T.offset.assign(1, 0);
  T.hole.resize(nf);
  T.vertex_owner.assign(m.n_vertices(), -1);
  T.edge_owner.assign(m.n_edges(), -1);
  T.edge_from.resize(m.n_edges());
  T.edge_to.resize(m.n_edges());
  for (auto e : m.edges()) {
    auto h = m.halfedge_handle(e, 0);
    T.edge_from[e.idx()] = m.from_vertex_handle(h).idx();
    T.edge_to[e.idx()] = m.to_vertex_handle(h).idx();
  }
  for (int f = 0; f < nf; ++f) {
    auto fh = m.face_handle(f);
    T.hole[f] = eval.face_method(f) == FaceMethod::Hole;
    const int first = static_cast<int>(T.verts.size());
    for (auto v : m.fv_ccw_range(fh)) T.verts.push_back(v.idx());
    const int n = static_cast<int>(T.verts.size()) - first;
    for (int k = 0; k < n; ++k) {
      auto a = m.vertex_handle(T.verts[first + k]), b = m.vertex_handle(T.verts[first + (k + 1) % n]);
      auto h = m.find_halfedge(a, b);
      auto e = m.edge_handle(h);
      T.edges.push_back(e.idx());
      T.fwd.push_back(m.halfedge_handle(e, 0) == h);
      if (!T.hole[f]) {
        if (T.vertex_owner[a.idx()] < 0) T.vertex_owner[a.idx()] = f;
        if (T.edge_owner[e.idx()] < 0) T.edge_owner[e.idx()] = f;
      }
    }
    T.offset.push_back(static_cast<int>(T.verts.size()));
  }
  return T;
}

// Patch grid rate and the edge rate a face asks of its edges.
struct Rates {
  std::vector<int> patch;  // per face (0 for holes)
  std::vector<int> edge;   // per edge: max over its faces of their edge rate
};

Rates make_rates(const BaseTopology& T, const std::vector<int>& level, TessMode mode) {
  Rates R;
  const int nf = static_cast<int>(T.hole.size());
  R.patch.assign(nf, 0);
  R.edge.assign(T.edge_from.size(), 0);
  for (int f = 0; f < nf; ++f) {
    if (T.hole[f]) continue;
    const int n = T.size(f);
    const int r = mode == TessMode::Uniform ? level[f] : (n == 4 ? 1 << level[f] : 1 << (level[f] - 1));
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

// Per-face output before concatenation.
struct FaceOut {
  std::vector<int> fv;      // polygon corners
  std::vector<char> size;   // 3 or 4 per polygon
  std::vector<UV> uv;       // per corner, in this face's (u, v)
};

struct Records {
  std::vector<int> face;
  std::vector<double> u, v;
  void set(int i, int f, const UV& uv) {
    face[i] = f;
    u[i] = uv[0];
    v[i] = uv[1];
  }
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
  // Sample p (0..S) of base edge k counted from corner k.
  int edge_sample(int k, int p) const {
    const int at = T_.offset[f_] + (k + n_) % n_;
    const int e = T_.edges[at], S = R_.edge[e];
    const int j = T_.fwd[at] ? p : S - p;
    if (j == 0) return N_->vertex[T_.edge_from[e]];
    if (j == S) return N_->vertex[T_.edge_to[e]];
    return N_->edge_offset[e] + j - 1;
  }
  bool owns_edge_sample(int k, int p) const {
    const int at = T_.offset[f_] + (k + n_) % n_;
    const int e = T_.edges[at], S = R_.edge[e];
    const int j = T_.fwd[at] ? p : S - p;
    if (j == 0) return T_.vertex_owner[T_.edge_from[e]] == f_;
    if (j == S) return T_.vertex_owner[T_.edge_to[e]] == f_;
    return T_.edge_owner[e] == f_;
  }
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
      int idx;
      bool mine;
      if (n_ == 4) {  // side i is base edge i
        idx = edge_sample(i, q);
        mine = owns_edge_sample(i, q);
      } else if (i == 0) {  // first half of edge k
        idx = edge_sample(k, q);
        mine = owns_edge_sample(k, q);
      } else if (i == 3) {  // second half of edge k-1
        const int p = edge_rate(k - 1) / 2 + q;
        idx = edge_sample(k - 1, p);
        mine = owns_edge_sample(k - 1, p);
      } else {  // spokes: i == 1 spoke k outwards-in, i == 2 spoke k-1 reversed
        const int sk = i == 1 ? k : (k - 1 + n_) % n_;
        const int p = i == 1 ? q : s - q;
        idx = p == 0 ? edge_sample(sk, edge_rate(sk) / 2) : p == s ? N_->face_offset[f_] : spoke(sk, p);
        mine = p == 0 ? owns_edge_sample(sk, edge_rate(sk) / 2) : false;  // interior ones done in build()
      }
      S.idx[q] = idx;
      if (mine) own(idx, face_uv(k, st));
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
        if (j == 0 && m[0] > 1) run(sd[0], i * m[0], m[0]); else corner(i, j);
        if (i == r - 1 && m[1] > 1) run(sd[1], j * m[1], m[1]); else corner(i + 1, j);
        if (j == r - 1 && m[2] > 1) run(sd[2], (r - i - 1) * m[2], m[2]); else corner(i + 1, j + 1);
        if (i == 0 && m[3] > 1) run(sd[3], (r - j - 1) * m[3], m[3]); else corner(i, j + 1);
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


// Quick deviation of an r x r grid per patch of face f (no neighbours): the limit surface at
// the cell centres and edge midpoints against the two triangles of each cell (shorter diagonal).
double grid_deviation(const LimitEvaluator& eval, int f, int n, int r) {
  const int patches = n == 4 ? 1 : n, m = 2 * r, udim = n == 4 ? 1 : subface_udim(n);
  std::vector<Vec3> P((m + 1) * (m + 1));
  auto p = [&](int a, int b) -> Vec3& { return P[b * (m + 1) + a]; };
  double worst = 0;
  for (int k = 0; k < patches; ++k) {
    for (int b = 0; b <= m; ++b)
      for (int a = 0; a <= m; ++a) {
        double s = double(a) / m, t = double(b) / m;
        if (n != 4) s = k % udim + 0.5 * s, t = k / udim + 0.5 * t;
        p(a, b) = eval.evaluate(f, s, t).P;
      }
    for (int j = 0; j < r; ++j)
      for (int i = 0; i < r; ++i) {
        const Vec3 &q00 = p(2 * i, 2 * j), &q10 = p(2 * i + 2, 2 * j), &q11 = p(2 * i + 2, 2 * j + 2),
                   &q01 = p(2 * i, 2 * j + 2);
        const Vec3 &c = p(2 * i + 1, 2 * j + 1), &eb = p(2 * i + 1, 2 * j), &er = p(2 * i + 2, 2 * j + 1),
                   &et = p(2 * i + 1, 2 * j + 2), &el = p(2 * i, 2 * j + 1);
        double d;
        if ((q11 - q00).sqrnorm() <= (q01 - q10).sqrnorm()) {
          d = std::max({point_triangle_distance(eb, q00, q10, q11), point_triangle_distance(er, q00, q10, q11),
                        point_triangle_distance(et, q00, q11, q01), point_triangle_distance(el, q00, q11, q01),
                        std::min(point_triangle_distance(c, q00, q10, q11), point_triangle_distance(c, q00, q11, q01))});
        } else {
          d = std::max({point_triangle_distance(eb, q00, q10, q01), point_triangle_distance(el, q00, q10, q01),
                        point_triangle_distance(er, q10, q11, q01), point_triangle_distance(et, q10, q11, q01),
                        std::min(point_triangle_distance(c, q00, q10, q01), point_triangle_distance(c, q10, q11, q01))});
        }
        worst = std::max(worst, d);
      }
  }
  return worst;
}

// Smallest level whose quick deviation meets tol (predicting the step from quadratic decay).
int choose_level(const LimitEvaluator& eval, int f, int n, double tol, int max_level) {
  const int lo = n == 4 ? 0 : 1;
  auto dev = [&](int L) { return grid_deviation(eval, f, n, n == 4 ? 1 << L : 1 << (L - 1)); };
  int L = lo;
  double d = dev(L);
  int last_step = 0;
  while (d > tol && L < max_level) {
    last_step = std::max(1, static_cast<int>(std::ceil(std::log(d / tol) / std::log(4.0))));
    L = std::min(max_level, L + last_step);
    d = dev(L);
  }
  if (last_step > 1 && d <= tol && L - 1 >= lo && dev(L - 1) <= tol) --L;
  return L;
}

// One complete build for the given per-face levels.
void build(const Mesh& mesh, const LimitEvaluator& eval, const BaseTopology& T, const std::vector<int>& level,
           const TessellateOptions& opts, Tessellation& out) {
  const int nf = static_cast<int>(T.hole.size());
  const Rates R = make_rates(T, level, opts.mode);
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
  rec.face.assign(count, -1);
  rec.u.assign(count, 0);
  rec.v.assign(count, 0);
  std::vector<FaceOut> faces(nf);
  tbb::parallel_for(0, nf, [&](int f) {
    if (!T.hole[f]) FaceBuilder(T, R, &N, &rec, f).build(faces[f]);
  });

  // Evaluate every vertex once.
  Tessellation& t = out;
  t.polygons = Polygons{};
  t.polygons.points.resize(count);
  t.face = std::move(rec.face);
  t.u = std::move(rec.u);
  t.v = std::move(rec.v);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const bool F = opts.fields;
  t.normal.assign(F ? count : 0, Vec3(0, 0, 0));
  t.dir1.assign(F ? count : 0, Vec3(nan, nan, nan));
  t.dir2.assign(F ? count : 0, Vec3(nan, nan, nan));
  for (auto* a : {&t.K, &t.H, &t.k1, &t.k2}) a->assign(F ? count : 0, nan);
  t.at_ev.assign(count, 0);
  t.overflow.assign(count, 0);
  t.approximate.assign(count, 0);
  tbb::parallel_for(tbb::blocked_range<int>(0, count, 256), [&](const tbb::blocked_range<int>& range) {
    for (int i = range.begin(); i != range.end(); ++i) {
      const LimitPoint p = eval.evaluate(t.face[i], t.u[i], t.v[i]);
      t.polygons.points[i] = {p.P[0], p.P[1], p.P[2]};
      t.approximate[i] = !p.exact;
      t.at_ev[i] = p.at_ev;
      if (!F) continue;
      const Differential d = differential(p);
      t.normal[i] = d.normal;
      t.overflow[i] = d.overflow;
      if (d.undefined_at_ev) continue;
      t.K[i] = d.K;
      t.H[i] = d.H;
      t.k1[i] = d.k1;
      t.k2[i] = d.k2;
      t.dir1[i] = d.dir1;
      t.dir2[i] = d.dir2;
    }
  });
  t.approximate_vertices = static_cast<int>(std::count(t.approximate.begin(), t.approximate.end(), 1));

  // Concatenate; in Triangles mode quads are split along their shorter diagonal.
  const bool tris = opts.primitive == TessPrimitive::Triangles;
  auto& P = t.polygons;
  P.face_offsets.assign(1, 0);
  P.face_vertices.clear();
  t.polygon_face.clear();
  t.corner_uv.clear();
  auto pt = [&](int i) { return Vec3(P.points[i][0], P.points[i][1], P.points[i][2]); };
  auto emit = [&](int f, const int* vs, const UV* uv, int n) {
    P.face_vertices.insert(P.face_vertices.end(), vs, vs + n);
    t.corner_uv.insert(t.corner_uv.end(), uv, uv + n);
    P.face_offsets.push_back(static_cast<int>(P.face_vertices.size()));
    t.polygon_face.push_back(f);
  };
  for (int f = 0; f < nf; ++f) {
    const FaceOut& fo = faces[f];
    size_t c = 0;
    for (char s : fo.size) {
      const int* vs = &fo.fv[c];
      const UV* uv = &fo.uv[c];
      if (s == 4 && tris) {
        if ((pt(vs[2]) - pt(vs[0])).sqrnorm() <= (pt(vs[3]) - pt(vs[1])).sqrnorm()) {
          const int a[3] = {vs[0], vs[1], vs[2]}, b[3] = {vs[0], vs[2], vs[3]};
          const UV ua[3] = {uv[0], uv[1], uv[2]}, ub[3] = {uv[0], uv[2], uv[3]};
          emit(f, a, ua, 3);
          emit(f, b, ub, 3);
        } else {
          const int a[3] = {vs[0], vs[1], vs[3]}, b[3] = {vs[1], vs[2], vs[3]};
          const UV ua[3] = {uv[0], uv[1], uv[3]}, ub[3] = {uv[1], uv[2], uv[3]};
          emit(f, a, ua, 3);
          emit(f, b, ub, 3);
        }
      } else {
        emit(f, vs, uv, s);
      }
      c += s;
    }
  }
  P.boundary = mesh.boundary;
  t.face_level = level;
  for (int f = 0; f < nf; ++f)
    if (T.hole[f]) t.face_level[f] = -1;
}

}  // namespace

size_t Tessellation::n_triangles() const {
  size_t n = 0;
  for (size_t f = 0; f < polygons.n_faces(); ++f) n += polygons.face_size(f) - 2;
  return n;
}

double point_triangle_distance(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab | ap, d2 = ac | ap;
  if (d1 <= 0 && d2 <= 0) return (p - a).norm();
  const Vec3 bp = p - b;
  const double d3 = ab | bp, d4 = ac | bp;
  if (d3 >= 0 && d4 <= d3) return (p - b).norm();
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return (p - (a + ab * (d1 / (d1 - d3)))).norm();
  const Vec3 cp = p - c;
  const double d5 = ab | cp, d6 = ac | cp;
  if (d6 >= 0 && d5 <= d6) return (p - c).norm();
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return (p - (a + ac * (d2 / (d2 - d6)))).norm();
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0)
    return (p - (b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6))))).norm();
  const double denom = 1.0 / (va + vb + vc);
  if (!std::isfinite(denom)) {  // degenerate triangle: nearest of its edges' end points
    return std::min({(p - a).norm(), (p - b).norm(), (p - c).norm()});
  }
  return (p - (a + ab * (vb * denom) + ac * (vc * denom))).norm();
}

double control_bbox_diagonal(const Mesh& mesh) {
  Vec3 lo(std::numeric_limits<double>::infinity()), hi(-std::numeric_limits<double>::infinity());
  for (auto v : mesh.poly.vertices()) {
    lo.minimize(mesh.poly.point(v));
    hi.maximize(mesh.poly.point(v));
  }
  return mesh.poly.n_vertices() ? (hi - lo).norm() : 0.0;
}

DeviationSample measure_deviation(const Tessellation& t, const LimitEvaluator& eval, int order,
                                  std::vector<double>* per_polygon) {
  order = std::max(order, 2);
  const auto& P = t.polygons;
  const int np = static_cast<int>(P.n_faces());
  if (per_polygon) per_polygon->assign(np, 0.0);
  tbb::enumerable_thread_specific<DeviationSample> local;
  auto pt = [&](int i) { return Vec3(P.points[i][0], P.points[i][1], P.points[i][2]); };
  tbb::parallel_for(tbb::blocked_range<int>(0, np, 64), [&](const tbb::blocked_range<int>& range) {
    DeviationSample& best = local.local();
    for (int p = range.begin(); p != range.end(); ++p) {
      const int o = P.face_offsets[p], n = P.face_size(p), f = t.polygon_face[p];
      double worst = 0;
      for (int tri = 0; tri + 2 < n; ++tri) {  // fan (0, tri+1, tri+2)
        const int c[3] = {o, o + tri + 1, o + tri + 2};
        const Vec3 a = pt(P.face_vertices[c[0]]), b = pt(P.face_vertices[c[1]]), cc = pt(P.face_vertices[c[2]]);
        for (int i = 0; i <= order; ++i)
          for (int j = 0; i + j <= order; ++j) {
            const int k = order - i - j;
            if (i == order || j == order || k == order) continue;
            const double wa = double(i) / order, wb = double(j) / order, wc = double(k) / order;
            const double u = wa * t.corner_uv[c[0]][0] + wb * t.corner_uv[c[1]][0] + wc * t.corner_uv[c[2]][0];
            const double v = wa * t.corner_uv[c[0]][1] + wb * t.corner_uv[c[1]][1] + wc * t.corner_uv[c[2]][1];
            const double d = point_triangle_distance(eval.evaluate(f, u, v).P, a, b, cc);
            worst = std::max(worst, d);
            if (d > best.distance) best = {d, f, u, v};
          }
      }
      if (per_polygon) (*per_polygon)[p] = worst;
    }
  });
  DeviationSample out;
  for (const auto& s : local)
    if (s.distance > out.distance) out = s;
  return out;
}

Tessellation tessellate(const Mesh& mesh, const LimitEvaluator& eval, const TessellateOptions& opts) {
  if (opts.mode == TessMode::Uniform && opts.grid < 1)
    throw EvalError("grid must be >= 1, got " + std::to_string(opts.grid));
  if (opts.mode == TessMode::Adaptive && !(opts.tolerance > 0 && std::isfinite(opts.tolerance)))
    throw EvalError("tolerance must be > 0, got " + std::to_string(opts.tolerance));
  if (opts.max_level < 1 || opts.max_level > 14) throw EvalError("max_level must be in [1, 14]");
  const BaseTopology T = base_topology(mesh, eval);
  const int nf = static_cast<int>(T.hole.size());
  Tessellation t;
  t.diagonal = control_bbox_diagonal(mesh);
  std::vector<int> level(nf, opts.mode == TessMode::Uniform ? opts.grid : 0);
  if (opts.mode == TessMode::Uniform) {
    build(mesh, eval, T, level, opts, t);
    if (opts.measure_samples > 0) t.max_deviation = measure_deviation(t, eval, opts.measure_samples);
    return t;
  }
  const double tol = opts.tolerance * t.diagonal;
  t.tolerance = tol;
  tbb::parallel_for(0, nf, [&](int f) {
    if (!T.hole[f]) level[f] = choose_level(eval, f, T.size(f), tol, opts.max_level);
  });
  std::vector<double> dev;
  for (int pass = 0;; ++pass) {
    build(mesh, eval, T, level, opts, t);
    t.max_deviation = measure_deviation(t, eval, opts.measure_samples, &dev);
    t.passes = pass + 1;
    if (t.max_deviation.distance <= tol || pass >= opts.max_passes) break;
    std::vector<char> raise(nf, 0);
    for (size_t p = 0; p < dev.size(); ++p)
      if (dev[p] > tol) raise[t.polygon_face[p]] = 1;
    bool any = false;
    for (int f = 0; f < nf; ++f)
      if (raise[f] && level[f] < opts.max_level) ++level[f], any = true;
    if (!any) break;
  }
  t.tolerance_met = t.max_deviation.distance <= tol;
  t.face_level = level;
  for (int f = 0; f < nf; ++f)
    if (T.hole[f]) t.face_level[f] = -1;
  return t;
}

}  // namespace subdiv
