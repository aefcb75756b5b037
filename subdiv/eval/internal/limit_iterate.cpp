#include "subdiv/eval/internal/limit_iterate.h"

#include "subdiv/eval/internal/bspline_patch.h"
#include "subdiv/eval/internal/face_neighborhood.h"
#include "subdiv/eval/limit_eval.h"
#include "subdiv/refine/limit_mask.h"
#include "subdiv/refine/internal/local_level.h"
#include "subdiv/eval/internal/sector_eigen.h"
#include "subdiv/refine/refine_level.h"
#include "subdiv/eval/internal/sharp_patch.h"
#include "subdiv/eval/internal/stam_eigen.h"
#include "subdiv/eval/internal/stam_patch.h"
#include "subdiv/refine/topology.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <atomic>
#include <deque>
#include <memory>
#include <mutex>

namespace subdiv {

using namespace patch;

namespace {

// The corners of face 0 of L are smooth interior vertices: not sharp, every edge at them
// shared by two faces and not sharp, no hole around them (see limit_eval.cpp).
bool smooth_around_face0(const Level& L, const VertexFaces& vf) {
  for (int k = 0; k < L.face_size(0); ++k) {
    const int v = L.face_verts[k];
    if (L.vertex_sharp(v) > 0 || L.vertex_n_faces[v] != L.vertex_n_edges[v] || L.vertex_n_edges[v] < 3) return false;
    for (int j = vf.begin(v); j < vf.end(v); ++j) {
      const int f = vf.faces[j];
      if (L.is_hole(f)) return false;
      const int b = L.face_begin(f), n = L.face_size(f);
      for (int i = 0; i < n; ++i) {
        if (L.face_verts[b + i] != v) continue;
        for (int ed : {L.face_edges[b + i], L.face_edges[b + (i + n - 1) % n]})
          if (L.edge_n_faces[ed] != 2 || L.edge_sharp(ed) > 0) return false;
      }
    }
  }
  return true;
}

int subface_udim(int n) { return n < 10 ? 2 + (n > 4) : 1 + static_cast<int>(std::sqrt(float(n - 1))); }

// The local neighbourhood being refined: true point i = origin + 2^-scale * P[i].
struct State {
  Level L;
  std::vector<Vec3> P;
  Vec3 origin{0, 0, 0};
  int scale = 0;
  int level = 0;  // refinement steps from the base face
};

// One node of a face's refinement tree: the neighbourhood of one sub-face (face 0 of its
// level) and what is known about it. Leaves hold a closed-form patch; inner nodes have
// children (one per sub-face), made when a point first needs them.
struct Node {
  enum Kind : std::uint8_t { Inner, Grid, Stam, Evaluator };
  State s;
  VertexFaces vf;
  Kind kind = Inner;
  int rot = 0;                      // Stam: the EV corner
  std::array<Vec3, 16> grid;        // Grid: B-spline control points (offsets)
  std::unique_ptr<StamPatch> stam;  // Stam
  std::array<char, 4> irregular{};  // quad corners at a stationary irregular vertex
  std::vector<std::atomic<Node*>> children;
  std::array<std::atomic<LimitPoint*>, 4> at_vertex{};  // cached results at irregular corners
};

// Approximate heap and object size of a node (for the cache budget).
size_t node_bytes(const Node& n) {
  const Level& L = n.s.L;
  size_t b = sizeof(Node) + n.s.P.capacity() * sizeof(Vec3) + n.children.size() * sizeof(void*);
  b += (L.face_offsets.capacity() + L.face_verts.capacity() + L.face_edges.capacity() + L.edge_verts.capacity() +
        L.vertex_n_edges.capacity() + L.vertex_n_faces.capacity()) * sizeof(int);
  b += L.edge_n_faces.capacity() + (L.edge_sharpness.capacity() + L.vertex_sharpness.capacity()) * sizeof(float);
  b += (n.vf.faces.capacity() + n.vf.offsets.capacity()) * sizeof(int);
  if (n.stam) b += 4096;
  return b;
}

// Chart for the results of a state: first derivatives 2^(m - scale) d, second 2^(2m - scale)
// d (d computed on the offsets), so both stay representable; base derivatives are then
// 2^(level - m) and 4^(level - m) times those.
int chart_exponent(int scale) { return scale <= 500 ? scale : scale / 2; }

// Corner index of face 0 of a quad state at which (a, b) sits, or -1.
int corner_at(double a, double b) {
  const bool a0 = a == 0, a1 = a == 1, b0 = b == 0, b1 = b == 1;
  if (!(a0 || a1) || !(b0 || b1)) return -1;
  return a0 ? (b0 ? 0 : 3) : (b0 ? 1 : 2);
}

Vec3 normal_part(const Vec3& d, const Vec3& n) { return OpenMesh::dot(d, n) * n; }

}  // namespace

struct IteratedEvaluator::Impl {
  Level base;
  VertexFaces base_vf;
  SchemeOptions options;
  std::vector<Vec3> points;
  int max_depth = 1100;
  // The cached trees: roots per face; nodes owned here, made under `mutex`.
  // Bytes of cached nodes at most: a face near semi-sharp tags of sharpness s holds about
  // 4 * 2^(s+1) nodes per tagged side (inner ones ~5 KB with their neighbourhood, leaves
  // ~0.7 KB), so OpenSubdiv's car (314 creases of sharpness 6) needs a few hundred MB. Past
  // the budget, nodes are made per point and dropped (correct, much slower).
  static constexpr size_t kMaxCachedBytes = size_t(1536) << 20;
  mutable size_t cached_bytes = 0;
  std::vector<std::atomic<Node*>> roots;
  mutable std::mutex mutex;
  mutable std::deque<std::unique_ptr<Node>> owned;
  mutable std::deque<std::unique_ptr<LimitPoint>> owned_points;

  void classify(Node& n) const;
  std::unique_ptr<Node> make_root(int face) const;
  std::unique_ptr<Node> make_child(const Node& parent, int child) const;
  const Node* child_of(const Node& parent, int child, std::unique_ptr<Node>& scratch) const;
  void finish_patch(const State& s, const PatchValue& pv, LimitPoint& p) const;
  void finish_local(const State& s, const Local& q, LimitPoint& p) const;
  void by_evaluator(const Node& n, double a, double b, LimitPoint& p) const;
  void at_vertex(const Node& n, int corner, LimitPoint& p) const;
  void estimate(const Node& n, double a, double b, LimitPoint& p) const;
  void descend(const Node* node, double a, double b, LimitPoint& p) const;
  const Node* root_of(int face) const;  // made on first use
};

void IteratedEvaluator::Impl::finish_patch(const State& s, const PatchValue& pv, LimitPoint& p) const {
  const int m = chart_exponent(s.scale);
  Local R;
  R.P = s.origin + ldexp3(pv.P, -s.scale);
  R.d[0] = ldexp3(pv.Du, m - s.scale);
  R.d[1] = ldexp3(pv.Dv, m - s.scale);
  R.d[2] = ldexp3(pv.Duu, 2 * m - s.scale);
  R.d[3] = ldexp3(pv.Duv, 2 * m - s.scale);
  R.d[4] = ldexp3(pv.Dvv, 2 * m - s.scale);
  if (s.scale > 0) {  // curvature from the normal parts only (see LimitPoint::duu_c)
    Vec3 n = OpenMesh::cross(pv.Du, pv.Dv);
    const double len = n.norm();
    if (len > 0) {
      n /= len;
      R.c[0] = ldexp3(normal_part(pv.Duu, n), 2 * m - s.scale);
      R.c[1] = ldexp3(normal_part(pv.Duv, n), 2 * m - s.scale);
      R.c[2] = ldexp3(normal_part(pv.Dvv, n), 2 * m - s.scale);
      R.has_c = true;
    }
  }
  R.exp = s.level - m;
  R.level = s.level;
  fill_limit_point(R, p);
}

// A result in face 0's parameterization, computed on the offsets (Stam or a sub-evaluator).
void IteratedEvaluator::Impl::finish_local(const State& s, const Local& q, LimitPoint& p) const {
  const int m = chart_exponent(s.scale);
  Local R = q;
  R.P = s.origin + ldexp3(q.P, -s.scale);
  for (int i = 0; i < 5; ++i) R.d[i] = ldexp3(q.d[i], i < 2 ? m - s.scale : 2 * m - s.scale);
  for (int i = 0; i < 3; ++i) R.c[i] = ldexp3(q.has_c ? q.c[i] : q.d[2 + i], 2 * m - s.scale);
  R.has_c = true;
  R.exp = q.exp + s.level - m;
  R.level = q.level + s.level;
  fill_limit_point(R, p);
}

void IteratedEvaluator::Impl::classify(Node& n) const {
  n.vf.build(n.s.L);
  const Level& L = n.s.L;
  const int size = L.face_size(0);
  n.children = std::vector<std::atomic<Node*>>(static_cast<size_t>(size));
  if (size != 4) return;
  if (regular_sharp_grid(L, n.vf, 0, n.s.P.data(), n.grid)) {
    n.kind = Node::Grid;
  } else if (n.s.level > 0 && smooth_around_face0(L, n.vf)) {
    // Smooth corners: usually one EV and three regular ones, Stam's patch gathered directly;
    // otherwise the closed-form evaluator on the neighbourhood (per point).
    n.kind = Node::Evaluator;
    Level R;
    std::vector<Vec3> RP;
    crop_level(L, n.vf, n.s.P, 0, 1, R, RP);
    PolygonTopology T;
    std::vector<int> vs, ids;
    for (int f = 0; f < R.n_faces(); ++f) {
      vs.assign(R.face_verts.begin() + R.face_begin(f), R.face_verts.begin() + R.face_begin(f) + R.face_size(f));
      T.add_face(vs);
    }
    T.build_twins();
    for (int c = 0; c < 4; ++c) {
      if (!gather_corner_patch(T, c, ids)) continue;
      const int N = (static_cast<int>(ids.size()) - 8) / 2;
      if (N == 4) break;
      std::vector<Vec3> C0(ids.size());
      for (size_t i = 0; i < ids.size(); ++i) C0[i] = RP[ids[i]];
      n.stam = std::make_unique<StamPatch>(make_stam_patch(stam_eigen(N), C0));
      n.rot = c;
      n.kind = Node::Stam;
      break;
    }
  }
  if (n.kind == Node::Inner || n.kind == Node::Evaluator)
    for (int k = 0; k < 4; ++k) n.irregular[k] = stationary_irregular_corner(L, n.vf, 0, k);
  if (n.kind == Node::Grid || n.kind == Node::Stam) {  // leaves keep only their patch
    n.s.L = Level{};
    n.s.P = {};
    n.vf = VertexFaces{};
  }
}

std::unique_ptr<Node> IteratedEvaluator::Impl::make_root(int face) const {
  auto n = std::make_unique<Node>();
  crop_level(base, base_vf, points, face, 2, n->s.L, n->s.P);
  classify(*n);
  return n;
}

std::unique_ptr<Node> IteratedEvaluator::Impl::make_child(const Node& parent, int child) const {
  auto n = std::make_unique<Node>();
  Level C;
  std::vector<Vec3> Q;
  RefineScratch scratch;
  refine_topology(parent.s.L, options, C, scratch);
  Q.resize(C.n_vertices);
  refine_points(parent.s.L, options, parent.s.P.data(), C, Q.data(), scratch);
  VertexFaces cvf;
  cvf.build(C);
  State& s = n->s;
  crop_level(C, cvf, Q, child, 2, s.L, s.P);
  s.level = parent.s.level + 1;
  s.origin = parent.s.origin;
  s.scale = parent.s.scale;
  // Recentre on a corner of face 0 and rescale so that the offsets are about 1.
  const Vec3 o = s.P[s.L.face_verts[0]];
  double extent = 0;
  for (Vec3& x : s.P) {
    x -= o;
    extent = std::max({extent, std::abs(x[0]), std::abs(x[1]), std::abs(x[2])});
  }
  s.origin += ldexp3(o, -s.scale);
  if (extent > 0 && std::isfinite(extent)) {
    const int k = -std::ilogb(extent);
    for (Vec3& x : s.P) x = ldexp3(x, k);
    s.scale += k;
  }
  classify(*n);
  return n;
}

// The child node, from the cache or made now (kept in the cache while it has room, else
// in `scratch`, which the caller keeps alive until it is done with the node).
const Node* IteratedEvaluator::Impl::child_of(const Node& parent, int child, std::unique_ptr<Node>& scratch) const {
  auto& slot = const_cast<Node&>(parent).children[child];
  if (Node* c = slot.load(std::memory_order_acquire)) return c;
  std::unique_ptr<Node> made = make_child(parent, child);
  std::lock_guard<std::mutex> lock(mutex);
  if (Node* c = slot.load(std::memory_order_acquire)) return c;  // made meanwhile
  const size_t bytes = node_bytes(*made);
  if (cached_bytes + bytes > kMaxCachedBytes) {
    scratch = std::move(made);
    return scratch.get();
  }
  Node* c = made.get();
  cached_bytes += bytes;
  owned.push_back(std::move(made));
  slot.store(c, std::memory_order_release);
  return c;
}

// Smooth neighbourhood without a single Stam patch: the closed-form evaluator on it.
void IteratedEvaluator::Impl::by_evaluator(const Node& n, double a, double b, LimitPoint& p) const {
  Level R;
  std::vector<Vec3> RP;
  crop_level(n.s.L, n.vf, n.s.P, 0, 1, R, RP);
  Mesh mesh;
  std::vector<PolyMesh::VertexHandle> vh;
  for (const Vec3& x : RP) vh.push_back(mesh.poly.add_vertex(x));
  for (int f = 0; f < R.n_faces(); ++f) {
    std::vector<PolyMesh::VertexHandle> fv;
    for (int i = R.face_begin(f), e = i + R.face_size(f); i < e; ++i) fv.push_back(vh[R.face_verts[i]]);
    mesh.poly.add_face(fv);
  }
  mesh.sync_tags();
  EvalOptions eo;
  eo.allow_iteration = false;
  const LimitEvaluator sub(mesh, eo);
  const LimitPoint q = sub.evaluate(0, a, b);
  Local L;
  L.P = q.P;
  const Vec3 d[5] = {q.du, q.dv, q.duu, q.duv, q.dvv};
  for (int i = 0; i < 5; ++i) L.d[i] = d[i];
  L.c[0] = q.duu_c;
  L.c[1] = q.duv_c;
  L.c[2] = q.dvv_c;
  L.has_c = true;
  L.exp = q.depth;
  L.level = q.level;
  L.at_ev = q.at_ev;
  L.normal = q.normal_at_ev;
  finish_local(n.s, L, p);
}

// (a, b) is corner `corner` of face 0 and that vertex is irregular for good: its limit
// mask, and the normal from the sector's eigenvectors (sign from a point just inside).
void IteratedEvaluator::Impl::at_vertex(const Node& n, int corner, LimitPoint& p) const {
  auto& slot = const_cast<Node&>(n).at_vertex[corner];
  if (const LimitPoint* cached = slot.load(std::memory_order_acquire)) {
    p = *cached;
    return;
  }
  std::vector<Vec3> limit;
  limit_positions(n.s.L, options, n.s.P, limit);
  const int v = n.s.L.face_verts[corner];
  const double eps = std::ldexp(1.0, -45);  // 1 - 2^-45 is still exact in double
  LimitPoint q;
  descend(&n, (corner == 1 || corner == 2) ? 1 - eps : eps, corner >= 2 ? 1 - eps : eps, q);
  Vec3 nrm = OpenMesh::cross(q.du, q.dv);
  const double len = nrm.norm();
  if (len > 0) nrm /= len;
  Vec3 exact_n;
  if (sector_normal(n.s.L, n.vf, options, n.s.P.data(), v, 0, nrm, exact_n)) nrm = exact_n;
  Local R;
  R.P = n.s.origin + ldexp3(limit[v], -n.s.scale);
  R.at_ev = true;
  R.normal = nrm;
  R.exp = n.s.level;
  R.level = n.s.level;
  fill_limit_point(R, p);
  std::lock_guard<std::mutex> lock(mutex);
  if (!slot.load(std::memory_order_acquire)) {
    owned_points.push_back(std::make_unique<LimitPoint>(p));
    slot.store(owned_points.back().get(), std::memory_order_release);
  }
}

// Depth limit reached without a closed form: bilinear in face 0's corner points, with the
// convex-hull bound (all rules have non-negative weights).
void IteratedEvaluator::Impl::estimate(const Node& n, double a, double b, LimitPoint& p) const {
  const Level& L = n.s.L;
  const std::vector<Vec3>& P = n.s.P;
  const Vec3 c0 = P[L.face_verts[0]], c1 = P[L.face_verts[1]], c2 = P[L.face_verts[2]], c3 = P[L.face_verts[3]];
  const Vec3 est = (1 - a) * (1 - b) * c0 + a * (1 - b) * c1 + a * b * c2 + (1 - a) * b * c3;
  double bound = 0;
  for (int k = 0; k < 4; ++k) {
    const int w = L.face_verts[k];
    for (int j = n.vf.begin(w); j < n.vf.end(w); ++j) {
      const int f = n.vf.faces[j];
      for (int i = L.face_begin(f), e = i + L.face_size(f); i < e; ++i)
        bound = std::max(bound, (P[L.face_verts[i]] - est).norm());
    }
  }
  PatchValue pv;
  pv.P = est;
  pv.Du = (1 - b) * (c1 - c0) + b * (c2 - c3);
  pv.Dv = (1 - a) * (c3 - c0) + a * (c2 - c1);
  pv.Duv = c0 - c1 + c2 - c3;
  pv.Duu = pv.Dvv = Vec3(0, 0, 0);
  finish_patch(n.s, pv, p);
  p.exact = false;
  p.error_bound = std::ldexp(bound, -n.s.scale);
}

void IteratedEvaluator::Impl::descend(const Node* node, double a, double b, LimitPoint& p) const {
  std::unique_ptr<Node> keep[2];  // uncached nodes: the current one and the next
  for (int flip = 0;; flip ^= 1) {
    const Node& n = *node;
    switch (n.kind) {
      case Node::Grid:
        finish_patch(n.s, eval_bspline_patch(n.grid.data(), a, b), p);
        return;
      case Node::Stam: {
        double s, t;
        to_own(n.rot, a, b, s, t);
        finish_local(n.s, eval_stam(*n.stam, s, t, n.rot), p);
        return;
      }
      case Node::Evaluator:
        by_evaluator(n, a, b, p);
        return;
      case Node::Inner:
        break;
    }
    const bool quad = n.s.L.face_size(0) == 4;
    if (quad) {
      const int k = corner_at(a, b);
      if (k >= 0 && n.irregular[k]) {
        at_vertex(n, k, p);
        return;
      }
      if (n.s.level >= max_depth) {
        estimate(n, a, b, p);
        return;
      }
    }
    int child;
    if (quad) {  // Far keeps quad children axis-aligned: child j holds corner j
      const int qa = a >= 0.5, qb = b >= 0.5;
      child = qa ? (qb ? 2 : 1) : (qb ? 3 : 0);
      a = 2 * a - qa;
      b = 2 * b - qb;
    } else {  // n-gon: Bfr's sub-face k is child k (corner k at its (0,0))
      const int sz = n.s.L.face_size(0), udim = subface_udim(sz);
      int ut = std::max(0, std::min(static_cast<int>(a + 0.25), udim - 1));
      int vt = std::max(0, static_cast<int>(b + 0.25));
      if (vt * udim + ut >= sz) vt = sz / udim - 1 + (ut < sz % udim);
      child = vt * udim + ut;
      a = 2 * (a - ut);
      b = 2 * (b - vt);
    }
    node = child_of(n, child, keep[flip]);
  }
}

IteratedEvaluator::IteratedEvaluator(const Mesh& mesh, int max_depth) : impl_(std::make_unique<Impl>()) {
  impl_->base = level_from_mesh(mesh, &impl_->options);
  impl_->base_vf.build(impl_->base);
  impl_->points = mesh_points(mesh);
  impl_->max_depth = max_depth;
  impl_->roots = std::vector<std::atomic<Node*>>(static_cast<size_t>(impl_->base.n_faces()));
}
IteratedEvaluator::~IteratedEvaluator() = default;

const Node* IteratedEvaluator::Impl::root_of(int face) const {
  auto& slot = const_cast<Impl&>(*this).roots[face];
  Node* root = slot.load(std::memory_order_acquire);
  if (!root) {
    std::unique_ptr<Node> made = make_root(face);
    std::lock_guard<std::mutex> lock(mutex);
    root = slot.load(std::memory_order_acquire);
    if (!root) {
      root = made.get();
      owned.push_back(std::move(made));
      slot.store(root, std::memory_order_release);
    }
  }
  return root;
}

void IteratedEvaluator::evaluate(int face, double u, double v, LimitPoint& p) const {
  impl_->descend(impl_->root_of(face), u, v, p);
}

void IteratedEvaluator::evaluate_near_corner(int face, int corner, double x, double y, LimitPoint& p,
                                             int subface) const {
  const Impl& I = *impl_;
  const Node* node = I.root_of(face);
  std::unique_ptr<Node> keep[2], sub_keep;
  if (subface >= 0) node = I.child_of(*node, subface, sub_keep);  // Bfr's sub-face k is child k
  // Down the chain of sub-faces at the corner (quad child k holds corner k) while the point
  // stays in it, doubling the offsets (exact); then the aligned coordinates of the sub-face,
  // where 1 - x loses nothing that matters (x >= 1/2, or the point is the corner itself).
  for (int flip = 0;; flip ^= 1) {
    const Node& n = *node;
    const bool stop = std::max(x, y) >= 0.5 || (x == 0 && y == 0) || n.kind != Node::Inner ||
                      n.s.L.face_size(0) != 4 || n.s.level >= I.max_depth;
    if (stop) {
      double a, b;
      quad_corner_uv(corner, x, y, a, b);
      I.descend(node, a, b, p);
      return;
    }
    node = I.child_of(n, corner, keep[flip]);
    x *= 2;
    y *= 2;
  }
}

}  // namespace subdiv
