#include "subdiv/refine/limit_mask.h"

#include "subdiv/refine/refine_level.h"

#include <algorithm>
#include <cmath>
#include <unordered_map>

namespace subdiv {

namespace {

Vec3 closed_form(VertexRule rule, int n, const Vec3& v, const Vec3& edge_sum, const Vec3& diag_sum,
                 const Vec3& sharp_sum) {
  switch (rule) {
    case VertexRule::Corner:
      return v;
    case VertexRule::Crease:
      return (2.0 / 3.0) * v + (1.0 / 6.0) * sharp_sum;
    default: {
      if (n == 4) return (4.0 / 9.0) * v + (1.0 / 9.0) * edge_sum + (1.0 / 36.0) * diag_sum;
      const double fw = 1.0 / (n * (n + 5.0)), ew = 4.0 * fw, vw = 1.0 - n * (ew + fw);
      return vw * v + ew * edge_sum + fw * diag_sum;
    }
  }
}

// A vertex whose limit the closed-form masks give directly (see limit_mask.h).
bool closed_form_applies(VertexRule rule, int n_edges, bool semi, bool non_quad) {
  if (semi || non_quad) return false;
  if (rule == VertexRule::Dart) return false;
  if (rule == VertexRule::Smooth && n_edges == 2) return false;
  return true;
}

// The faces within `radius` face-rings of vertex w, as a standalone Level with the same
// sharpness. Near w it refines exactly like the full level (see limit_mask.h).
struct Crop {
  Level level;
  std::vector<Vec3> points;
  int w = -1;
};

void crop_around(const Level& L, const VertexFaces& vf, const Vec3* P, int w, int radius, Crop& out) {
  std::unordered_map<int, int> local;  // vertex -> local index
  std::vector<int> ring{w}, faces;
  std::unordered_map<int, char> face_seen, vert_seen;
  vert_seen[w] = 1;
  for (int r = 0; r < radius; ++r) {
    std::vector<int> next;
    for (int v : ring)
      for (int i = vf.begin(v); i < vf.end(v); ++i) {
        const int f = vf.faces[i];
        if (face_seen.emplace(f, 1).second) {
          faces.push_back(f);
          for (int k = L.face_begin(f), e = k + L.face_size(f); k < e; ++k)
            if (vert_seen.emplace(L.face_verts[k], 1).second) next.push_back(L.face_verts[k]);
        }
      }
    ring.swap(next);
  }
  std::sort(faces.begin(), faces.end());
  Level& C = out.level;
  C = Level{};
  out.points.clear();
  C.face_offsets.push_back(0);
  auto local_of = [&](int v) {
    auto it = local.find(v);
    if (it != local.end()) return it->second;
    const int id = static_cast<int>(out.points.size());
    local.emplace(v, id);
    out.points.push_back(P[v]);
    return id;
  };
  out.w = local_of(w);
  for (int f : faces) {
    for (int k = L.face_begin(f), e = k + L.face_size(f); k < e; ++k) C.face_verts.push_back(local_of(L.face_verts[k]));
    C.face_offsets.push_back(static_cast<int>(C.face_verts.size()));
  }
  C.n_vertices = static_cast<int>(out.points.size());
  C.build_edges();
  C.edge_sharpness.assign(C.n_edges(), 0.0f);
  C.vertex_sharpness.assign(C.n_vertices, 0.0f);
  for (size_t fi = 0; fi < faces.size(); ++fi) {
    const int f = faces[fi];
    for (int k = 0, n = L.face_size(f); k < n; ++k)
      C.edge_sharpness[C.face_edges[C.face_offsets[fi] + k]] = L.edge_sharp(L.face_edges[L.face_begin(f) + k]);
  }
  for (const auto& [v, id] : local) C.vertex_sharpness[id] = L.vertex_sharp(v);
  bool quads = true;
  for (size_t fi = 0; fi + 1 < C.face_offsets.size(); ++fi) quads = quads && C.face_size(static_cast<int>(fi)) == 4;
  if (quads) C.face_offsets.clear();
}

// Rule and sums at vertex w of a (small) level, by scanning it.
struct Neighbourhood {
  int n_edges = 0, sharp = 0;
  bool semi = false, non_quad = false;
  Vec3 edge_sum{0, 0, 0}, diag_sum{0, 0, 0}, sharp_sum{0, 0, 0};
  double ring_radius = 0;
};

Neighbourhood scan(const Level& L, const Vec3* P, int w) {
  Neighbourhood h;
  for (int e = 0; e < L.n_edges(); ++e) {
    const int a = L.edge_verts[2 * e], b = L.edge_verts[2 * e + 1];
    if (a != w && b != w) continue;
    const int o = a == w ? b : a;
    ++h.n_edges;
    h.edge_sum += P[o];
    h.ring_radius = std::max(h.ring_radius, (P[o] - P[w]).norm());
    const Sharpness s = L.edge_sharp(e);
    if (s > 0.0f) {
      ++h.sharp;
      h.sharp_sum += P[o];
    }
    if (is_semi_sharp(s)) h.semi = true;
  }
  for (int f = 0; f < L.n_faces(); ++f) {
    const int b = L.face_begin(f), n = L.face_size(f);
    for (int j = 0; j < n; ++j) {
      if (L.face_verts[b + j] != w) continue;
      if (n != 4) {
        h.non_quad = true;
        break;
      }
      h.diag_sum += P[L.face_verts[b + ((j + 2) & 3)]];
      for (int k = 0; k < 4; ++k) h.ring_radius = std::max(h.ring_radius, (P[L.face_verts[b + k]] - P[w]).norm());
    }
  }
  if (is_semi_sharp(L.vertex_sharp(w))) h.semi = true;
  return h;
}

// Follow vertex w through local refinement until its limit is known.
Vec3 followed_limit(const Level& L, const VertexFaces& vf, const SchemeOptions& options, const Vec3* P, int w,
                    int* steps_out) {
  constexpr int kRadius = 3;
  constexpr int kMaxSteps = 200;
  Crop cur, next;
  crop_around(L, vf, P, w, kRadius, cur);
  RefineScratch scratch;
  Level child;
  std::vector<Vec3> q;
  VertexFaces cvf;
  double radius0 = -1;
  for (int step = 0;; ++step) {
    const Neighbourhood h = scan(cur.level, cur.points.data(), cur.w);
    const VertexRule rule = vertex_rule(cur.level.vertex_sharp(cur.w), h.sharp);
    if (h.n_edges == 0) return cur.points[cur.w];
    if (closed_form_applies(rule, h.n_edges, h.semi, h.non_quad)) {
      *steps_out = step;
      return closed_form(rule, h.n_edges, cur.points[cur.w], h.edge_sum, h.diag_sum, h.sharp_sum);
    }
    if (radius0 < 0) radius0 = h.ring_radius;
    if (!h.semi && !h.non_quad && (h.ring_radius <= 1e-14 * radius0 || step >= kMaxSteps)) {
      *steps_out = step;
      return cur.points[cur.w];
    }
    refine_topology(cur.level, options, child, scratch);
    q.resize(child.n_vertices);
    refine_points(cur.level, options, cur.points.data(), child, q.data(), scratch);
    const int cw = cur.w;  // a vertex's child keeps its index (Far's vertex order)
    cvf.build(child);
    crop_around(child, cvf, q.data(), cw, kRadius, next);
    std::swap(cur, next);
  }
}

}  // namespace

void limit_positions(const Level& L, const SchemeOptions& options, const std::vector<Vec3>& P, std::vector<Vec3>& out,
                     LimitStats* stats) {
  const int nV = L.n_vertices, nF = L.n_faces(), nE = L.n_edges();
  out.resize(nV);
  std::vector<Vec3> edge_sum(nV, Vec3(0, 0, 0)), diag_sum(nV, Vec3(0, 0, 0)), sharp_sum;
  std::vector<int> sharp_count;
  std::vector<char> special(nV, 0);
  if (L.has_sharpness()) {
    sharp_sum.assign(nV, Vec3(0, 0, 0));
    sharp_count.assign(nV, 0);
  }
  for (int e = 0; e < nE; ++e) {
    const int a = L.edge_verts[2 * e], b = L.edge_verts[2 * e + 1];
    edge_sum[a] += P[b];
    edge_sum[b] += P[a];
    const Sharpness s = L.edge_sharp(e);
    if (s > 0.0f) {
      ++sharp_count[a];
      ++sharp_count[b];
      sharp_sum[a] += P[b];
      sharp_sum[b] += P[a];
      if (is_semi_sharp(s)) special[a] = special[b] = 1;
    }
  }
  for (int f = 0; f < nF; ++f) {
    const int b = L.face_begin(f), n = L.face_size(f);
    if (n != 4) {
      for (int j = 0; j < n; ++j) special[L.face_verts[b + j]] = 1;
      continue;
    }
    const int* v = L.face_verts.data() + b;
    diag_sum[v[0]] += P[v[2]];
    diag_sum[v[2]] += P[v[0]];
    diag_sum[v[1]] += P[v[3]];
    diag_sum[v[3]] += P[v[1]];
  }
  LimitStats st;
  std::vector<int> followed;
  for (int v = 0; v < nV; ++v) {
    const int n = L.vertex_n_edges[v];
    if (n == 0) {
      out[v] = P[v];
      continue;
    }
    const Sharpness vs = L.vertex_sharp(v);
    const VertexRule rule = vertex_rule(vs, sharp_count.empty() ? 0 : sharp_count[v]);
    if (special[v] || is_semi_sharp(vs) || !closed_form_applies(rule, n, false, false)) {
      followed.push_back(v);
      continue;
    }
    out[v] = closed_form(rule, n, P[v], edge_sum[v], diag_sum[v], sharp_sum.empty() ? Vec3(0, 0, 0) : sharp_sum[v]);
    ++st.closed_form;
  }
  if (!followed.empty()) {
    VertexFaces vf;
    vf.build(L);
    for (int v : followed) {
      int steps = 0;
      out[v] = followed_limit(L, vf, options, P.data(), v, &steps);
      st.max_steps = std::max(st.max_steps, steps);
      ++st.followed;
    }
  }
  if (stats) *stats = st;
}

}  // namespace subdiv
