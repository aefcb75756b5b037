#include "subdiv/eval/internal/face_neighborhood.h"

#include <algorithm>
#include <cstdint>
#include <unordered_map>

namespace subdiv {

void PolygonTopology::add_face(const std::vector<int>& vs) {
  const int f = n_faces();
  for (int v : vs) {
    face_verts.push_back(v);
    face_of.push_back(f);
    n_vertices = std::max(n_vertices, v + 1);
  }
  face_offsets.push_back(static_cast<int>(face_verts.size()));
}

void PolygonTopology::build_twins() {
  std::unordered_map<std::uint64_t, int> by_edge;
  by_edge.reserve(face_verts.size() * 2);
  auto key = [](int a, int b) { return (static_cast<std::uint64_t>(a) << 32) | static_cast<std::uint32_t>(b); };
  for (int h = 0; h < static_cast<int>(face_verts.size()); ++h) by_edge[key(from(h), to(h))] = h;
  twin.assign(face_verts.size(), -1);
  for (int h = 0; h < static_cast<int>(face_verts.size()); ++h) {
    auto it = by_edge.find(key(to(h), from(h)));
    if (it != by_edge.end()) twin[h] = it->second;
  }
}

PolygonTopology topology_of(const PolyMesh& mesh) {
  PolygonTopology t;
  t.face_verts.reserve(mesh.n_faces() * 4);
  std::vector<int> vs;
  for (auto f : mesh.faces()) {
    vs.clear();
    for (auto v : mesh.fv_ccw_range(f)) vs.push_back(v.idx());
    t.add_face(vs);
  }
  t.n_vertices = static_cast<int>(mesh.n_vertices());
  t.build_twins();
  return t;
}

int interior_valence(const TopologyView& t, int h) {
  int n = 0, g = h;
  do {
    g = t.rotate_ccw(g);
    if (g < 0) return -1;
    ++n;
  } while (g != h && n <= 100000);
  return g == h ? n : -1;
}

namespace {

// Faces around from(h) counter-clockwise starting with face_of[h]: edge neighbours and
// diagonal vertices (quads only). Returns false if the ring is open or not all quads.
bool quad_ring(const TopologyView& t, int h, std::vector<int>& edge_nbr, std::vector<int>& diag) {
  edge_nbr.clear();
  diag.clear();
  int g = h;
  do {
    if (t.face_size(t.face_of[g]) != 4) return false;
    edge_nbr.push_back(t.to(g));
    diag.push_back(t.to(t.next(g)));
    g = t.rotate_ccw(g);
    if (g < 0 || edge_nbr.size() > 100000) return false;
  } while (g != h);
  return true;
}

// quad_ring into fixed arrays for a regular vertex: true iff the ring is closed, has
// exactly 4 faces and all of them are quads.
bool regular_ring(const TopologyView& t, int h, int edge_nbr[4], int diag[4]) {
  int g = h;
  for (int i = 0; i < 4; ++i) {
    if (t.face_size(t.face_of[g]) != 4) return false;
    edge_nbr[i] = t.to(g);
    diag[i] = t.to(t.next(g));
    g = t.rotate_ccw(g);
    if (g < 0 || (i < 3 && g == h)) return false;
  }
  return g == h;
}

}  // namespace

bool gather_regular_grid(const TopologyView& t, int h0, int grid[16]) {
  int e[4], d[4], e1[4], d1[4], e2[4], d2[4], e3[4], d3[4];
  const int h1 = t.next(h0), h2 = t.next(h1), h3 = t.next(h2);
  if (!regular_ring(t, h0, e, d) || !regular_ring(t, h1, e1, d1) || !regular_ring(t, h2, e2, d2) ||
      !regular_ring(t, h3, e3, d3))
    return false;
  const int p[16] = {t.from(h0), e[0],  d[0],  e[1],  d[1],  e[2],  d[2],  e[3],
                     d[3],       d1[2], d2[1], e2[2], d2[2], e2[3], d2[3], d3[2]};
  grid_from_corner_patch(p, grid);
  return true;
}

bool gather_corner_patch(const TopologyView& t, int h0, std::vector<int>& out) {
  std::vector<int> e, d, e1, d1, e2, d2, e3, d3;
  if (!quad_ring(t, h0, e, d) || e.size() < 3) return false;
  const int h1 = t.next(h0), h2 = t.next(h1), h3 = t.next(h2);
  if (!quad_ring(t, h1, e1, d1) || e1.size() != 4) return false;
  if (!quad_ring(t, h2, e2, d2) || e2.size() != 4) return false;
  if (!quad_ring(t, h3, e3, d3) || e3.size() != 4) return false;
  const int N = static_cast<int>(e.size());
  out.resize(2 * N + 8);
  out[0] = t.from(h0);
  for (int i = 0; i < N; ++i) {
    out[1 + 2 * i] = e[i];
    out[2 + 2 * i] = d[i];
  }
  // c1 ring from c1->c2: diag[2] = P[0][3]. c2 ring from c2->c3: diag[1] = P[1][3],
  // edge[2] = P[2][3], diag[2] = P[3][3], edge[3] = P[3][2], diag[3] = P[3][1].
  // c3 ring from c3->c0: diag[2] = P[3][0].
  int* o = out.data() + 2 * N + 1;
  o[0] = d1[2];
  o[1] = d2[1];
  o[2] = e2[2];
  o[3] = d2[2];
  o[4] = e2[3];
  o[5] = d2[3];
  o[6] = d3[2];
  return true;
}

void grid_from_corner_patch(const int* p, int grid[16]) {
  auto at = [&](int j, int i) -> int& { return grid[4 * j + i]; };
  at(1, 1) = p[0];
  at(1, 2) = p[1];  // e0
  at(2, 2) = p[2];  // f0
  at(2, 1) = p[3];  // e1
  at(2, 0) = p[4];  // f1
  at(1, 0) = p[5];  // e2
  at(0, 0) = p[6];  // f2
  at(0, 1) = p[7];  // e3
  at(0, 2) = p[8];  // f3
  at(0, 3) = p[9];
  at(1, 3) = p[10];
  at(2, 3) = p[11];
  at(3, 3) = p[12];
  at(3, 2) = p[13];
  at(3, 1) = p[14];
  at(3, 0) = p[15];
}

PolygonTopology refine_local_topology(const PolygonTopology& t, WeightRows& weights) {
  const int F = t.n_faces(), V = t.n_vertices;
  const int H = static_cast<int>(t.face_verts.size());
  // Undirected edge index per half-edge.
  std::vector<int> edge_of(H, -1);
  int E = 0;
  for (int h = 0; h < H; ++h)
    if (edge_of[h] < 0) {
      edge_of[h] = E;
      if (t.twin[h] >= 0) edge_of[t.twin[h]] = E;
      ++E;
    }
  weights.assign(F + E + V, {});
  auto add = [](std::vector<std::pair<int, double>>& row, int v, double w) {
    for (auto& [u, x] : row)
      if (u == v) {
        x += w;
        return;
      }
    row.emplace_back(v, w);
  };
  auto add_face_point = [&](std::vector<std::pair<int, double>>& row, int f, double w) {
    const int n = t.face_size(f);
    for (int h = t.face_offsets[f]; h < t.face_offsets[f + 1]; ++h) add(row, t.face_verts[h], w / n);
  };
  for (int f = 0; f < F; ++f) add_face_point(weights[f], f, 1.0);
  for (int h = 0; h < H; ++h) {
    const int g = t.twin[h];
    if (g < 0 || g < h) continue;
    auto& row = weights[F + edge_of[h]];
    add(row, t.from(h), 0.25);
    add(row, t.to(h), 0.25);
    add_face_point(row, t.face_of[h], 0.25);
    add_face_point(row, t.face_of[g], 0.25);
  }
  // Vertex points: S' = (n-2)/n S + 1/n^2 (sum of edge neighbours + sum of face points).
  std::vector<char> done(V, 0);
  for (int h = 0; h < H; ++h) {
    const int v = t.from(h);
    if (done[v]) continue;
    const int n = interior_valence(t, h);
    if (n < 0) continue;  // boundary of the local patch (or of the mesh): left empty
    done[v] = 1;
    auto& row = weights[F + E + v];
    add(row, v, (n - 2.0) / n);
    int g = h;
    do {
      add(row, t.to(g), 1.0 / (n * double(n)));
      add_face_point(row, t.face_of[g], 1.0 / (n * double(n)));
      g = t.rotate_ccw(g);
    } while (g != h);
  }
  PolygonTopology c;
  c.face_verts.reserve(4 * H);
  for (int h = 0; h < H; ++h) {
    const int f = t.face_of[h];
    c.add_face({F + E + t.from(h), F + edge_of[h], f, F + edge_of[t.prev(h)]});
  }
  c.n_vertices = F + E + V;
  c.build_twins();
  return c;
}

PolygonTopology vertex_ring_faces(const TopologyView& t, int f, std::vector<int>& local_to_global) {
  std::vector<int> faces{f};
  auto push = [&](int g) {
    if (std::find(faces.begin(), faces.end(), t.face_of[g]) == faces.end()) faces.push_back(t.face_of[g]);
  };
  for (int h = t.face_offsets[f]; h < t.face_offsets[f + 1]; ++h) {
    int g = h, guard = 0;
    bool open = false;
    do {  // counter-clockwise
      push(g);
      g = t.rotate_ccw(g);
      if (g < 0) {
        open = true;
        break;
      }
    } while (g != h && ++guard < 100000);
    if (open) {  // clockwise from h as well
      g = h;
      while (t.twin[g] >= 0 && ++guard < 200000) {
        g = t.next(t.twin[g]);
        push(g);
      }
    }
  }
  PolygonTopology out;
  std::unordered_map<int, int> to_local;
  local_to_global.clear();
  std::vector<int> vs;
  for (int g : faces) {
    vs.clear();
    for (int h = t.face_offsets[g]; h < t.face_offsets[g + 1]; ++h) {
      const int v = t.face_verts[h];
      auto [it, fresh] = to_local.emplace(v, static_cast<int>(local_to_global.size()));
      if (fresh) local_to_global.push_back(v);
      vs.push_back(it->second);
    }
    out.add_face(vs);
  }
  out.n_vertices = static_cast<int>(local_to_global.size());
  out.build_twins();
  return out;
}

}  // namespace subdiv
