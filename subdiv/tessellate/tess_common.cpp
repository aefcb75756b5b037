// Shared parts of the tessellation builders (tess_internal.h): base topology and the finish
// step (evaluate every vertex once, concatenate the faces' polygons).
#include "subdiv/tessellate/internal/tess_internal.h"

#include "subdiv/eval/differential.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_invoke.h>

#include <algorithm>
#include <limits>

namespace subdiv::tess {

BaseTopology base_topology(const Mesh& mesh, const LimitEvaluator& eval) {
  const PolyMesh& m = mesh.poly;
  BaseTopology T;
  const int nf = static_cast<int>(m.n_faces());
  T.offset.assign(1, 0);
  T.hole.resize(nf);
  T.vertex_owner.assign(m.n_vertices(), -1);
  T.vertex_owner_corner.assign(m.n_vertices(), -1);
  T.edge_owner.assign(m.n_edges(), -1);
  T.edge_owner_local.assign(m.n_edges(), -1);
  T.edge_face.assign(m.n_edges(), {-1, -1});
  T.edge_face_local.assign(m.n_edges(), {-1, -1});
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
      if (T.hole[f]) continue;
      if (T.vertex_owner[a.idx()] < 0) T.vertex_owner[a.idx()] = f, T.vertex_owner_corner[a.idx()] = k;
      if (T.edge_owner[e.idx()] < 0) T.edge_owner[e.idx()] = f, T.edge_owner_local[e.idx()] = k;
      const int slot = T.edge_face[e.idx()][0] < 0 ? 0 : 1;
      T.edge_face[e.idx()][slot] = f;
      T.edge_face_local[e.idx()][slot] = k;
    }
    T.offset.push_back(static_cast<int>(T.verts.size()));
  }
  return T;
}

void Records::resize(size_t n) {
  tbb::parallel_invoke([&] { face.assign(n, -1); }, [&] { u.assign(n, 0); }, [&] { v.assign(n, 0); });
}

void finish(const Mesh& mesh, const LimitEvaluator& eval, Records&& rec, const std::vector<FaceOut>& faces,
            const TessellateOptions& opts, Tessellation& t) {
  const int count = static_cast<int>(rec.face.size());
  t.polygons = Polygons{};
  t.face = std::move(rec.face);
  t.u = std::move(rec.u);
  t.v = std::move(rec.v);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const bool F = opts.fields;
  const size_t nF = F ? count : 0;
  // Large arrays: their first touch (page faults) dominates big builds, so in parallel.
  tbb::parallel_invoke([&] { t.polygons.points.resize(count); }, [&] { t.normal.assign(nF, Vec3(0, 0, 0)); },
                       [&] { t.dir1.assign(nF, Vec3(nan, nan, nan)); }, [&] { t.dir2.assign(nF, Vec3(nan, nan, nan)); },
                       [&] {
                         t.K.assign(nF, nan);
                         t.H.assign(nF, nan);
                       },
                       [&] {
                         t.k1.assign(nF, nan);
                         t.k2.assign(nF, nan);
                       },
                       [&] {
                         t.at_ev.assign(count, 0);
                         t.overflow.assign(count, 0);
                         t.approximate.assign(count, 0);
                       });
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

  // Concatenate in face order (prefix sums, then parallel copy); Triangles: quads split.
  const bool tris = opts.primitive == TessPrimitive::Triangles;
  const int nf = static_cast<int>(faces.size());
  std::vector<size_t> poly_at(nf + 1, 0), corner_at(nf + 1, 0);
  for (int f = 0; f < nf; ++f) {
    size_t np = 0, nc = 0;
    for (char s : faces[f].size) np += s == 4 && tris ? 2 : 1, nc += s == 4 && tris ? 6 : s;
    poly_at[f + 1] = poly_at[f] + np;
    corner_at[f + 1] = corner_at[f] + nc;
  }
  auto& P = t.polygons;
  tbb::parallel_invoke([&] { P.face_offsets.resize(poly_at[nf] + 1); }, [&] { P.face_vertices.resize(corner_at[nf]); },
                       [&] { t.polygon_face.resize(poly_at[nf]); }, [&] { t.corner_uv.resize(corner_at[nf]); });
  P.face_offsets[0] = 0;
  auto pt = [&](int i) { return Vec3(P.points[i][0], P.points[i][1], P.points[i][2]); };
  tbb::parallel_for(0, nf, [&](int f) {
    const FaceOut& fo = faces[f];
    size_t p = poly_at[f], c = corner_at[f], in = 0;
    auto emit = [&](const int* vs, const UV* uv, int n) {
      for (int a = 0; a < n; ++a) P.face_vertices[c + a] = vs[a], t.corner_uv[c + a] = uv[a];
      c += n;
      P.face_offsets[p + 1] = static_cast<int>(c);
      t.polygon_face[p++] = f;
    };
    for (char s : fo.size) {
      const int* vs = &fo.fv[in];
      const UV* uv = &fo.uv[in];
      if (s == 4 && tris) {
        if (split_02(pt(vs[0]), pt(vs[1]), pt(vs[2]), pt(vs[3]))) {
          const int a[3] = {vs[0], vs[1], vs[2]}, b[3] = {vs[0], vs[2], vs[3]};
          const UV ua[3] = {uv[0], uv[1], uv[2]}, ub[3] = {uv[0], uv[2], uv[3]};
          emit(a, ua, 3);
          emit(b, ub, 3);
        } else {
          const int a[3] = {vs[0], vs[1], vs[3]}, b[3] = {vs[1], vs[2], vs[3]};
          const UV ua[3] = {uv[0], uv[1], uv[3]}, ub[3] = {uv[1], uv[2], uv[3]};
          emit(a, ua, 3);
          emit(b, ub, 3);
        }
      } else {
        emit(vs, uv, s);
      }
      in += s;
    }
  });
  if (corner_at[nf] > size_t(std::numeric_limits<int>::max())) throw EvalError("tessellation too large");
  P.boundary = mesh.boundary;
}

}  // namespace subdiv::tess
