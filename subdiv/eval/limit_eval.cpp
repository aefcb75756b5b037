#include "subdiv/eval/limit_eval.h"

#include "subdiv/eval/internal/bspline_patch.h"
#include "subdiv/eval/internal/face_neighborhood.h"
#include "subdiv/eval/internal/limit_iterate.h"
#include "subdiv/eval/internal/sharp_patch.h"
#include "subdiv/refine/topology.h"
#include "subdiv/eval/internal/stam_eigen.h"
#include "subdiv/eval/internal/stam_patch.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <string>
#include <unordered_map>

namespace subdiv {

using namespace patch;

LimitPoint evaluate_ev_patch(int valence, const Vec3* points, double u, double v) {
  const StamEigen& E = stam_eigen(valence);
  const StamPatch sp = make_stam_patch(E, std::vector<Vec3>(points, points + E.size));
  LimitPoint p;
  fill_limit_point(eval_stam(sp, u, v), p);
  return p;
}

namespace {

// A point of a B-spline tile stored in the base-aligned frame, at tile level `level`.
inline void bspline_point(const Vec3* cp, double s, double t, int level, LimitPoint& p) {
  fill_bspline_point(eval_bspline_patch(cp, s, t), level, p);
}

enum class NodeKind : std::uint8_t { BSpline, Stam, Split4, SplitSub, Iterate };

struct Node {
  NodeKind kind = NodeKind::BSpline;
  std::uint8_t rot = 0;  // own frame (leaves: patch frame) relative to the base axes
  std::int8_t level = 0; // the node covers a square of side 2^-level
  double u0 = 0, v0 = 0; // its lower left corner in the base face's (u, v)
  int data = -1;         // leaf: patch index; split: first child node
};

// Bfr's quad sub-face tiling of an n-gon: tiles per row.
int subface_udim(int n) { return n < 10 ? 2 + (n > 4) : 1 + static_cast<int>(std::sqrt(float(n - 1))); }

}  // namespace

struct LimitEvaluator::Impl {
  EvalOptions opts;
  PolygonTopology topo;
  std::vector<Vec3> points;
  std::vector<FaceMethod> method;
  std::vector<int> root;  // node per face, -1 for holes
  std::vector<Node> nodes;
  std::vector<std::array<Vec3, 16>> bspline;
  std::vector<StamPatch> stam;
  std::unique_ptr<IteratedEvaluator> iterated;
  Stats stats;

  // Try to make face g of T a leaf; returns false if it needs refinement first.
  bool make_leaf(const PolygonTopology& T, const std::vector<Vec3>& P, const std::vector<char>& valid, int g,
                 Node& node) {
    if (T.face_size(g) != 4) return false;
    std::vector<int> ids;
    for (int c = 0; c < 4; ++c) {
      if (!gather_corner_patch(T, T.face_offsets[g] + c, ids)) continue;
      bool ok = true;
      for (int i : ids) ok = ok && valid[i];
      if (!ok) continue;
      const int N = (static_cast<int>(ids.size()) - 8) / 2;
      node.rot = static_cast<std::uint8_t>((node.rot + c) % 4);
      if (N == 4) {
        int grid[16];
        grid_from_corner_patch(ids.data(), grid);
        // Store the grid in the base-aligned frame (aligned point (x, y) is own point
        // (xs, ys)), so that B-spline tiles need no rotation of their derivatives.
        std::array<Vec3, 16> cp;
        std::array<Vec3, 16> own;
        for (int r = 0; r < 16; ++r) own[r] = P[grid[r]];
        align_grid(node.rot, own.data(), cp.data());
        node.rot = 0;
        node.kind = NodeKind::BSpline;
        node.data = static_cast<int>(bspline.size());
        bspline.push_back(cp);
        ++stats.bspline_tiles;
      } else {
        std::vector<Vec3> C0(ids.size());
        for (size_t i = 0; i < ids.size(); ++i) C0[i] = P[ids[i]];
        node.kind = NodeKind::Stam;
        node.data = static_cast<int>(stam.size());
        stam.push_back(make_stam_patch(stam_eigen(N), C0));
        align_cached(stam.back(), node.rot);
        ++stats.stam_tiles;
        stats.max_valence = std::max(stats.max_valence, N);
      }
      return true;
    }
    return false;
  }

  // Node for face g of T (a local topology) with the given frame; refines locally (at most
  // `budget` steps) until every piece is a B-spline or Stam patch. False on failure.
  bool build_node(const PolygonTopology& T, const std::vector<Vec3>& P, const std::vector<char>& valid, int g,
                  int slot, int budget) {
    {
      Node node = nodes[slot];
      if (make_leaf(T, P, valid, g, node)) {
        nodes[slot] = node;
        return true;
      }
    }
    if (budget == 0) return false;
    WeightRows W;
    PolygonTopology C = refine_local_topology(T, W);
    std::vector<Vec3> Q(C.n_vertices, Vec3(0, 0, 0));
    std::vector<char> cvalid(C.n_vertices, 0);
    for (int i = 0; i < C.n_vertices; ++i) {
      if (W[i].empty()) continue;
      bool ok = true;
      for (auto [j, w] : W[i]) {
        ok = ok && valid[j];
        Q[i] += w * P[j];
      }
      cvalid[i] = ok;
    }
    const int n = T.face_size(g);
    const Node parent = nodes[slot];
    const int first = static_cast<int>(nodes.size());
    nodes.resize(nodes.size() + n);
    nodes[slot].kind = n == 4 ? NodeKind::Split4 : NodeKind::SplitSub;
    nodes[slot].data = first;
    for (int k = 0; k < n; ++k) {
      Node child;
      if (n == 4) {
        const int r = (parent.rot + k) % 4;
        child.rot = static_cast<std::uint8_t>(r);
        child.level = static_cast<std::int8_t>(parent.level + 1);
        child.u0 = parent.u0 + std::ldexp(kFrames[r].cx, -(parent.level + 1));
        child.v0 = parent.v0 + std::ldexp(kFrames[r].cy, -(parent.level + 1));
      } else {  // n-gon (base level only): Bfr's sub-face k, aligned with the base axes
        const int udim = subface_udim(n);
        child.rot = 0;
        child.level = 1;
        child.u0 = k % udim;
        child.v0 = k / udim;
      }
      nodes[first + k] = child;
      if (!build_node(C, Q, cvalid, T.face_offsets[g] + k, first + k, budget - 1)) return false;
    }
    return true;
  }
};

namespace {

struct SharpEdges {
  std::unordered_map<std::uint64_t, double> by_pair;
  static std::uint64_t key(int a, int b) {
    if (a > b) std::swap(a, b);
    return (static_cast<std::uint64_t>(a) << 32) | static_cast<std::uint32_t>(b);
  }
};

}  // namespace

LimitEvaluator::LimitEvaluator(const Mesh& mesh, const EvalOptions& opts) : impl_(std::make_unique<Impl>()) {
  Impl& I = *impl_;
  I.opts = opts;
  I.topo = topology_of(mesh.poly);
  I.points.reserve(mesh.n_vertices());
  for (auto v : mesh.poly.vertices()) I.points.push_back(mesh.poly.point(v));
  const int F = I.topo.n_faces();
  I.method.assign(F, FaceMethod::Iterated);
  I.root.assign(F, -1);

  SharpEdges sharp;
  for (auto e : mesh.poly.edges()) {
    const double s = e.idx() < static_cast<int>(mesh.edge_sharpness.size()) ? mesh.edge_sharpness[e.idx()] : 0.0;
    if (s > 0) {
      auto h = mesh.poly.halfedge_handle(e, 0);
      sharp.by_pair[SharpEdges::key(mesh.poly.from_vertex_handle(h).idx(), mesh.poly.to_vertex_handle(h).idx())] = s;
    }
  }
  auto vertex_sharp = [&](int v) {
    return v < static_cast<int>(mesh.vertex_sharpness.size()) && mesh.vertex_sharpness[v] > 0;
  };
  auto is_hole = [&](int f) { return f < static_cast<int>(mesh.face_hole.size()) && mesh.face_hole[f]; };
  const bool smooth_tris = mesh.triangle_subdivision == TriangleSubdivision::Smooth;

  // Faces whose corners are smooth interior vertices get exact patches: every face around
  // each corner present and not a hole, no sharp edge at a corner, no sharp corner vertex,
  // interior valence >= 3. (Tags further out do not change the limit over the face: its
  // patches only use the points of the faces around its corners, refined by the smooth
  // rules at the corners.)
  auto smooth_ring = [&](int f) {
    const PolygonTopology& T = I.topo;
    for (int h = T.face_offsets[f]; h < T.face_offsets[f + 1]; ++h) {
      const int n = interior_valence(T, h);
      if (n < 3 || vertex_sharp(T.from(h))) return false;
      int g = h;
      do {
        const int ff = T.face_of[g];
        if (is_hole(ff)) return false;
        if (smooth_tris && T.face_size(ff) == 3) return false;
        if (!sharp.by_pair.empty() && sharp.by_pair.count(SharpEdges::key(T.from(g), T.to(g)))) return false;
        g = T.rotate_ccw(g);
      } while (g != h);
    }
    return true;
  };

  std::vector<char> all_valid(I.topo.n_vertices, 1);
  std::vector<int> iterated_faces;
  // Faces at boundaries and sharp features: regular ones are B-splines with phantom points.
  Level base;
  VertexFaces base_vf;
  bool base_built = false;
  for (int f = 0; f < F; ++f) {
    if (is_hole(f)) {
      I.method[f] = FaceMethod::Hole;
      ++I.stats.hole_faces;
      continue;
    }
    const int slot = static_cast<int>(I.nodes.size());
    I.nodes.emplace_back();
    I.root[f] = slot;
    if (!smooth_ring(f)) {
      if (I.topo.face_size(f) == 4) {
        if (!base_built) {
          base = level_from_mesh(mesh);
          base_vf.build(base);
          base_built = true;
        }
        std::array<Vec3, 16> cp;
        if (regular_sharp_grid(base, base_vf, f, I.points.data(), cp)) {
          I.nodes[slot].kind = NodeKind::BSpline;
          I.nodes[slot].data = static_cast<int>(I.bspline.size());
          I.bspline.push_back(cp);
          I.method[f] = FaceMethod::Regular;
          ++I.stats.regular_faces;
          ++I.stats.sharp_regular_faces;
          ++I.stats.bspline_tiles;
          continue;
        }
      }
      I.nodes[slot].kind = NodeKind::Iterate;
      iterated_faces.push_back(f);
      continue;
    }
    Node node;
    if (I.make_leaf(I.topo, I.points, all_valid, f, node)) {
      I.nodes[slot] = node;
      I.method[f] = node.kind == NodeKind::BSpline ? FaceMethod::Regular : FaceMethod::Stam;
      ++(node.kind == NodeKind::BSpline ? I.stats.regular_faces : I.stats.stam_faces);
      continue;
    }
    std::vector<int> l2g;
    PolygonTopology local = vertex_ring_faces(I.topo, f, l2g);
    std::vector<Vec3> lp(l2g.size());
    for (size_t i = 0; i < l2g.size(); ++i) lp[i] = I.points[l2g[i]];
    std::vector<char> lvalid(l2g.size(), 1);
    const size_t n_nodes = I.nodes.size(), n_bs = I.bspline.size(), n_st = I.stam.size();
    if (I.build_node(local, lp, lvalid, 0, slot, 3)) {
      I.method[f] = FaceMethod::LocalRefined;
      ++I.stats.local_refined_faces;
    } else {  // undo and fall back
      I.nodes.resize(n_nodes);
      I.bspline.resize(n_bs);
      I.stam.resize(n_st);
      I.nodes[slot] = Node{};
      I.nodes[slot].kind = NodeKind::Iterate;
      iterated_faces.push_back(f);
    }
  }
  I.stats.iterated_faces = static_cast<int>(iterated_faces.size());
  if (!iterated_faces.empty() && opts.allow_iteration)
    I.iterated = std::make_unique<IteratedEvaluator>(mesh, opts.max_iteration_depth);
}

LimitEvaluator::~LimitEvaluator() = default;
LimitEvaluator::LimitEvaluator(LimitEvaluator&&) noexcept = default;
LimitEvaluator& LimitEvaluator::operator=(LimitEvaluator&&) noexcept = default;

int LimitEvaluator::n_faces() const { return impl_->topo.n_faces(); }
int LimitEvaluator::face_size(int f) const { return impl_->topo.face_size(f); }
FaceMethod LimitEvaluator::face_method(int f) const { return impl_->method.at(f); }
bool LimitEvaluator::face_is_exact(int f) const {
  const FaceMethod m = face_method(f);
  return m != FaceMethod::Hole && (m != FaceMethod::Iterated || impl_->iterated);
}
const LimitEvaluator::Stats& LimitEvaluator::stats() const { return impl_->stats; }

bool LimitEvaluator::face_domain_contains(int f, double u, double v) const {
  if (f < 0 || f >= n_faces() || impl_->method[f] == FaceMethod::Hole) return false;
  if (!(u >= 0 && v >= 0)) return false;  // also rejects NaN
  const int n = face_size(f);
  if (n == 4) return u <= 1 && v <= 1;
  const int udim = subface_udim(n);
  for (int k = 0; k < n; ++k) {
    const double ut = k % udim, vt = k / udim;
    if (u >= ut && u <= ut + 0.5 && v >= vt && v <= vt + 0.5) return true;
  }
  return false;
}

LimitPoint LimitEvaluator::evaluate(int f, double u, double v) const {
  LimitPoint p;
  const double uv[2] = {u, v};
  evaluate(f, uv, 1, &p);
  return p;
}

void LimitEvaluator::evaluate(int f, const double* uv, int count, LimitPoint* out) const {
  const Impl& I = *impl_;
  if (f < 0 || f >= n_faces()) throw EvalError("face " + std::to_string(f) + " out of range [0, " + std::to_string(n_faces()) + ")");
  if (I.method[f] == FaceMethod::Hole) throw EvalError("face " + std::to_string(f) + " is a hole");
  for (int i = 0; i < count; ++i) {
    const double u = uv[2 * i], v = uv[2 * i + 1];
    if (!face_domain_contains(f, u, v))
      throw EvalError("(u, v) = (" + std::to_string(u) + ", " + std::to_string(v) + ") outside the domain of face " +
                      std::to_string(f));
    LimitPoint& p = out[i];
    const Node* node = &I.nodes[I.root[f]];
    if (node->kind == NodeKind::Iterate) {
      if (!I.iterated) throw EvalError("face " + std::to_string(f) + " needs local iteration (disabled)");
      p = LimitPoint{};
      I.iterated->evaluate(f, u, v, p);
      continue;
    }
    if (node->kind == NodeKind::BSpline && node->level == 0) {  // regular face
      bspline_point(I.bspline[node->data].data(), u, v, 0, p);
      continue;
    }
    if (node->kind == NodeKind::SplitSub) {  // Bfr's sub-face choice (convertCoordToSubFace)
      const int n = face_size(f), udim = subface_udim(n);
      int ut = std::max(0, std::min(static_cast<int>(u + 0.25), udim - 1));
      int vt = std::max(0, static_cast<int>(v + 0.25));
      if (vt * udim + ut >= n) vt = n / udim - 1 + (ut < n % udim);
      node = &I.nodes[node->data + vt * udim + ut];
    }
    while (node->kind == NodeKind::Split4) {
      const double scale = double(1 << node->level);
      const double a = (u - node->u0) * scale, b = (v - node->v0) * scale;
      const int qa = a >= 0.5, qb = b >= 0.5;
      const int q = qa ? (qb ? 2 : 1) : (qb ? 3 : 0);  // quadrant as a frame index
      node = &I.nodes[node->data + (q - node->rot + 4) % 4];
    }
    const double scale = double(1 << node->level);
    const double a = (u - node->u0) * scale, b = (v - node->v0) * scale;
    double s, t;
    to_own(node->rot, a, b, s, t);
    Local L;
    if (node->kind == NodeKind::BSpline) {  // stored aligned (rot 0): (s, t) = (a, b)
      bspline_point(I.bspline[node->data].data(), s, t, node->level, p);
      continue;
    } else {
      if (cached_point(I.stam[node->data], s, t, node->level, p)) continue;
      L = eval_stam(I.stam[node->data], s, t, node->rot);
    }
    L.exp += node->level;
    L.level += node->level;
    fill_limit_point(L, p);
  }
}

LimitPoint evaluate_at_vertex(const LimitEvaluator& eval, const Mesh& mesh, int vertex) {
  const PolyMesh& m = mesh.poly;
  auto vh = m.vertex_handle(vertex);
  for (auto f : m.vf_range(vh)) {
    if (eval.face_method(f.idx()) == FaceMethod::Hole) continue;
    int k = 0;
    for (auto w : m.fv_ccw_range(f)) {
      if (w == vh) break;
      ++k;
    }
    const int n = eval.face_size(f.idx());
    double u, v;
    if (n == 4) {
      u = (k == 1 || k == 2);
      v = (k >= 2);
    } else {
      const int udim = subface_udim(n);
      u = k % udim;
      v = k / udim;
    }
    return eval.evaluate(f.idx(), u, v);
  }
  throw EvalError("vertex " + std::to_string(vertex) + " has no non-hole face");
}

}  // namespace subdiv
