#include "subdiv/eval/internal/sharp_patch.h"

#include <algorithm>

namespace subdiv {

namespace {

// Grid positions (i along u, j along v) of a quad's corners, and the outward step across
// each of its edges (edge k joins corners k and k + 1).
constexpr int kPos[4][2] = {{1, 1}, {2, 1}, {2, 2}, {1, 2}};
constexpr int kOut[4][2] = {{0, -1}, {1, 0}, {0, 1}, {-1, 0}};

struct CornerInfo {
  int n_sharp = 0;        // distinct incident edges that are infinitely sharp
  bool semi = false;      // an incident edge or the vertex itself is semi-sharp
  bool all_quads = true;  // every face around the vertex is a quad
};

CornerInfo corner_info(const Level& L, const VertexFaces& vf, int v) {
  CornerInfo info;
  int edges[64];
  int n = 0;
  bool overflow = false;
  for (int j = vf.begin(v); j < vf.end(v); ++j) {
    const int g = vf.faces[j], b = L.face_begin(g), m = L.face_size(g);
    if (m != 4) info.all_quads = false;
    for (int i = 0; i < m; ++i) {
      if (L.face_verts[b + i] != v) continue;
      for (int e : {L.face_edges[b + i], L.face_edges[b + (i + m - 1) % m]}) {
        if (std::find(edges, edges + n, e) != edges + n) continue;
        if (n == 64) {
          overflow = true;
          continue;
        }
        edges[n++] = e;
      }
    }
  }
  for (int i = 0; i < n; ++i) {
    const Sharpness s = L.edge_sharp(edges[i]);
    if (is_infinite(s))
      ++info.n_sharp;
    else if (s > 0)
      info.semi = true;
  }
  const Sharpness vs = L.vertex_sharp(v);
  if (vs > 0 && !is_infinite(vs)) info.semi = true;
  if (overflow) info.semi = true;  // valence > 32: never a regular configuration anyway
  return info;
}

// The face across edge e from face f, and the position of e in it ({-1, -1} if none).
std::pair<int, int> across(const Level& L, const VertexFaces& vf, int f, int e) {
  const int v = L.edge_verts[2 * e];
  for (int j = vf.begin(v); j < vf.end(v); ++j) {
    const int g = vf.faces[j];
    if (g == f) continue;
    const int b = L.face_begin(g), m = L.face_size(g);
    for (int i = 0; i < m; ++i)
      if (L.face_edges[b + i] == e) return {g, i};
  }
  return {-1, -1};
}

int corner_of(const Level& L, int g, int v) {
  const int b = L.face_begin(g), m = L.face_size(g);
  for (int i = 0; i < m; ++i)
    if (L.face_verts[b + i] == v) return i;
  return -1;
}

// Corner k of quad f is one of the three regular configurations (see the header).
bool corner_regular(const Level& L, const VertexFaces& vf, int f, int k, const CornerInfo& info) {
  const int b = L.face_begin(f), v = L.face_verts[b + k];
  const int e_k = L.face_edges[b + k], e_prev = L.face_edges[b + (k + 3) % 4];
  const bool sh_k = is_infinite(L.edge_sharp(e_k)), sh_prev = is_infinite(L.edge_sharp(e_prev));
  if (info.semi || !info.all_quads) return false;
  if (!sh_k && !sh_prev)
    return info.n_sharp == 0 && L.vertex_sharp(v) == 0 && L.vertex_n_faces[v] == 4 && L.vertex_n_edges[v] == 4;
  if (sh_k != sh_prev) {
    if (info.n_sharp != 2 || L.vertex_sharp(v) != 0) return false;
    // The face across f's smooth edge at v must have its other edge at v sharp.
    const int e_smooth = sh_k ? e_prev : e_k;
    const auto [g, i] = across(L, vf, f, e_smooth);
    if (g < 0) return false;
    const int j = corner_of(L, g, v), bg = L.face_begin(g);
    if (j < 0) return false;
    const int a = L.face_edges[bg + j], c = L.face_edges[bg + (j + 3) % 4];
    const int other = a == e_smooth ? c : a;
    return is_infinite(L.edge_sharp(other));
  }
  return is_infinite(L.vertex_sharp(v)) || info.n_sharp >= 3;  // corner rule
}

}  // namespace

bool regular_sharp_grid(const Level& L, const VertexFaces& vf, int f, const Vec3* P, std::array<Vec3, 16>& grid) {
  if (L.face_size(f) != 4) return false;
  const int b = L.face_begin(f);
  int c[4], e[4];
  bool sh[4];
  for (int k = 0; k < 4; ++k) {
    c[k] = L.face_verts[b + k];
    e[k] = L.face_edges[b + k];
    const Sharpness s = L.edge_sharp(e[k]);
    if (s > 0 && !is_infinite(s)) return false;
    sh[k] = is_infinite(s);
  }
  for (int k = 0; k < 4; ++k)
    if (!corner_regular(L, vf, f, k, corner_info(L, vf, c[k]))) return false;

  auto G = [&](int i, int j) -> Vec3& { return grid[4 * j + i]; };
  for (int k = 0; k < 4; ++k) G(kPos[k][0], kPos[k][1]) = P[c[k]];
  // The two points beyond each edge: from the neighbour across it, or extrapolated.
  for (int k = 0; k < 4; ++k) {
    const int k1 = (k + 1) % 4;
    const int di = kOut[k][0], dj = kOut[k][1];
    if (!sh[k]) {
      const auto [g, i] = across(L, vf, f, e[k]);
      if (g < 0 || L.face_size(g) != 4) return false;
      const int bg = L.face_begin(g);
      if (L.face_verts[bg + i] != c[k1] || L.face_verts[bg + (i + 1) % 4] != c[k]) return false;  // orientation
      G(kPos[k][0] + di, kPos[k][1] + dj) = P[L.face_verts[bg + (i + 2) % 4]];
      G(kPos[k1][0] + di, kPos[k1][1] + dj) = P[L.face_verts[bg + (i + 3) % 4]];
    } else {
      for (int q : {k, k1})
        G(kPos[q][0] + di, kPos[q][1] + dj) = 2.0 * G(kPos[q][0], kPos[q][1]) - G(kPos[q][0] - di, kPos[q][1] - dj);
    }
  }
  // The diagonal point at each corner.
  for (int k = 0; k < 4; ++k) {
    const int p = (k + 3) % 4;
    const int i0 = kPos[k][0], j0 = kPos[k][1];
    Vec3& D = G(i0 + kOut[p][0] + kOut[k][0], j0 + kOut[p][1] + kOut[k][1]);
    if (!sh[p] && !sh[k]) {
      // Across edge k to g, then across g's other edge at c[k] to the diagonal face d.
      const auto [g, i] = across(L, vf, f, e[k]);
      const int bg = L.face_begin(g);
      const int e_next = L.face_edges[bg + (i + 1) % 4];  // g's edge from c[k] to the point beyond it
      const auto [d, id] = across(L, vf, g, e_next);
      if (d < 0 || L.face_size(d) != 4) return false;
      const int jd = corner_of(L, d, c[k]);
      if (jd < 0) return false;
      D = P[L.face_verts[L.face_begin(d) + (jd + 2) % 4]];
      (void)id;
    } else if (sh[k]) {
      const int ia = i0 + kOut[p][0], ja = j0 + kOut[p][1];
      D = 2.0 * G(ia, ja) - G(ia - kOut[k][0], ja - kOut[k][1]);
    } else {
      const int ia = i0 + kOut[k][0], ja = j0 + kOut[k][1];
      D = 2.0 * G(ia, ja) - G(ia - kOut[p][0], ja - kOut[p][1]);
    }
  }
  return true;
}

bool stationary_irregular_corner(const Level& L, const VertexFaces& vf, int f, int k) {
  if (L.face_size(f) != 4) return false;
  const CornerInfo info = corner_info(L, vf, L.face_verts[L.face_begin(f) + k]);
  if (info.semi || !info.all_quads) return false;
  const int b = L.face_begin(f);
  for (int e : {L.face_edges[b + k], L.face_edges[b + (k + 3) % 4]}) {
    const Sharpness s = L.edge_sharp(e);
    if (s > 0 && !is_infinite(s)) return false;
  }
  return !corner_regular(L, vf, f, k, info);
}

bool regular_corner(const Level& L, const VertexFaces& vf, int f, int k) {
  if (L.face_size(f) != 4) return false;
  return corner_regular(L, vf, f, k, corner_info(L, vf, L.face_verts[L.face_begin(f) + k]));
}

}  // namespace subdiv
