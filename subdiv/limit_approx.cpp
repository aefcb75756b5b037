#include "subdiv/limit_approx.h"

#include "subdiv/limit_eval.h"
#include "subdiv/refine_level.h"
#include "subdiv/topology.h"

#include <algorithm>
#include <cmath>
#include <unordered_map>

namespace subdiv {

namespace {

// The faces within `rings` vertex rings of face g of L, as a new level (face 0 = g, same
// corner order) with the sharpness tags and holes carried over.
void crop(const Level& L, const VertexFaces& vf, const std::vector<Vec3>& P, int g, int rings, Level& out,
          std::vector<Vec3>& Q) {
  std::vector<int> faces{g};
  std::unordered_map<int, char> in_set{{g, 1}};
  size_t begin = 0;
  for (int r = 0; r < rings; ++r) {
    const size_t end = faces.size();
    for (size_t i = begin; i < end; ++i) {
      const int f = faces[i];
      for (int k = L.face_begin(f), e = k + L.face_size(f); k < e; ++k) {
        const int v = L.face_verts[k];
        for (int j = vf.begin(v); j < vf.end(v); ++j)
          if (in_set.emplace(vf.faces[j], 1).second) faces.push_back(vf.faces[j]);
      }
    }
    begin = end;
  }
  out = Level{};
  std::unordered_map<int, int> vmap;
  Q.clear();
  out.face_offsets.assign(1, 0);
  std::vector<int> old_corner;  // corner index in L of each new corner
  for (int f : faces) {
    for (int k = L.face_begin(f), e = k + L.face_size(f); k < e; ++k) {
      auto [it, fresh] = vmap.emplace(L.face_verts[k], static_cast<int>(Q.size()));
      if (fresh) Q.push_back(P[L.face_verts[k]]);
      out.face_verts.push_back(it->second);
      old_corner.push_back(k);
    }
    out.face_offsets.push_back(static_cast<int>(out.face_verts.size()));
  }
  out.n_vertices = static_cast<int>(Q.size());
  out.build_edges();
  if (!L.edge_sharpness.empty()) {
    out.edge_sharpness.assign(out.n_edges(), 0.0f);
    for (size_t c = 0; c < old_corner.size(); ++c)
      out.edge_sharpness[out.face_edges[c]] = L.edge_sharp(L.face_edges[old_corner[c]]);
  }
  if (!L.vertex_sharpness.empty()) {
    out.vertex_sharpness.assign(out.n_vertices, 0.0f);
    for (auto [old_v, new_v] : vmap) out.vertex_sharpness[new_v] = L.vertex_sharp(old_v);
  }
  if (!L.face_hole.empty()) {
    out.face_hole.assign(faces.size(), 0);
    for (size_t i = 0; i < faces.size(); ++i) out.face_hole[i] = L.is_hole(faces[i]);
  }
}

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

}  // namespace

struct ApproxEvaluator::Impl {
  Level base;
  VertexFaces base_vf;
  SchemeOptions options;
  std::vector<Vec3> points;
  double tolerance;
  int max_level;
};

ApproxEvaluator::ApproxEvaluator(const Mesh& mesh, double tolerance, int max_level) : impl_(std::make_unique<Impl>()) {
  impl_->base = level_from_mesh(mesh, &impl_->options);
  impl_->base_vf.build(impl_->base);
  impl_->points = mesh_points(mesh);
  impl_->tolerance = tolerance;
  impl_->max_level = max_level;
}
ApproxEvaluator::~ApproxEvaluator() = default;

void ApproxEvaluator::evaluate(int face, double u, double v, LimitPoint& p) const {
  const Impl& I = *impl_;
  Level L, C;
  std::vector<Vec3> P, Q;
  crop(I.base, I.base_vf, I.points, face, 2, L, P);
  double a = u, b = v;  // coordinates in face 0 of L (quads: its [0,1]^2)
  RefineScratch scratch;
  for (int level = 0;; ++level) {
    VertexFaces vf;
    vf.build(L);
    const bool quad = L.face_size(0) == 4;
    if (quad && level > 0 && smooth_around_face0(L, vf)) {
      // Stationary smooth neighbourhood: evaluate it exactly (B-spline, Stam or local
      // refinement) from the faces around face 0, and map back to the base face.
      Level R;
      std::vector<Vec3> RP;
      crop(L, vf, P, 0, 1, R, RP);
      Mesh m;
      std::vector<PolyMesh::VertexHandle> vh;
      for (const Vec3& x : RP) vh.push_back(m.poly.add_vertex(x));
      bool ok = true;
      for (int f = 0; f < R.n_faces() && ok; ++f) {
        std::vector<PolyMesh::VertexHandle> fv;
        for (int i = R.face_begin(f), e = i + R.face_size(f); i < e; ++i) fv.push_back(vh[R.face_verts[i]]);
        ok = m.poly.add_face(fv).is_valid();
      }
      if (ok) {
        m.sync_tags();
        EvalOptions eo;
        eo.approximate_fallback = false;
        const LimitEvaluator sub(m, eo);
        if (sub.face_is_exact(0)) {
          p = sub.evaluate(0, a, b);
          p.depth += level;
          p.level += level;
          const double f1 = std::ldexp(1.0, level), f2 = f1 * f1;
          if (!p.at_ev) {
            p.Du *= f1;
            p.Dv *= f1;
            p.Duu *= f2;
            p.Duv *= f2;
            p.Dvv *= f2;
          }
          p.exact = true;
          p.error_bound = 0;
          return;
        }
      }
    }
    if (quad && level > 0) {
      // Estimate: bilinear in the corners' control points (their limits would need a
      // closed form per vertex rule). Bound: the limit surface over face 0 lies in the
      // convex hull of the points of the faces around it.
      const Vec3 c0 = P[L.face_verts[0]], c1 = P[L.face_verts[1]], c2 = P[L.face_verts[2]], c3 = P[L.face_verts[3]];
      const Vec3 est = (1 - a) * (1 - b) * c0 + a * (1 - b) * c1 + a * b * c2 + (1 - a) * b * c3;
      double bound = 0;
      for (int k = 0; k < 4; ++k) {
        const int w = L.face_verts[k];
        for (int j = vf.begin(w); j < vf.end(w); ++j) {
          const int f = vf.faces[j];
          for (int i = L.face_begin(f), e = i + L.face_size(f); i < e; ++i)
            bound = std::max(bound, (P[L.face_verts[i]] - est).norm());
        }
      }
      if (bound <= I.tolerance || level >= I.max_level) {
        p = LimitPoint{};
        p.P = est;
        p.du = (1 - b) * (c1 - c0) + b * (c2 - c3);
        p.dv = (1 - a) * (c3 - c0) + a * (c2 - c1);
        p.duv = c0 - c1 + c2 - c3;
        p.duu = p.dvv = Vec3(0, 0, 0);
        p.duv_c = p.duv;
        p.depth = p.level = level;
        const double f1 = std::ldexp(1.0, level);
        p.Du = f1 * p.du;
        p.Dv = f1 * p.dv;
        p.Duv = f1 * f1 * p.duv;
        p.Duu = p.Dvv = Vec3(0, 0, 0);
        p.exact = false;
        p.error_bound = bound;
        return;
      }
    }
    // One more level around the sub-face containing (a, b).
    refine_topology(L, I.options, C, scratch);
    Q.resize(C.n_vertices);
    refine_points(L, I.options, P.data(), C, Q.data(), scratch);
    int child;
    if (quad) {  // Far keeps quad children axis-aligned: child j holds corner j
      const int qa = a >= 0.5, qb = b >= 0.5;
      child = qa ? (qb ? 2 : 1) : (qb ? 3 : 0);
      a = 2 * a - qa;
      b = 2 * b - qb;
    } else {  // n-gon: Bfr's sub-face k is child k (corner k at its (0,0))
      const int n = L.face_size(0), udim = subface_udim(n);
      int ut = std::max(0, std::min(static_cast<int>(a + 0.25), udim - 1));
      int vt = std::max(0, static_cast<int>(b + 0.25));
      if (vt * udim + ut >= n) vt = n / udim - 1 + (ut < n % udim);
      child = vt * udim + ut;
      a = 2 * (a - ut);
      b = 2 * (b - vt);
    }
    VertexFaces cvf;
    cvf.build(C);
    crop(C, cvf, Q, child, 2, L, P);
  }
}

}  // namespace subdiv
