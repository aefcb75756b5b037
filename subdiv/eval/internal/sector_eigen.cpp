#include "subdiv/eval/internal/sector_eigen.h"

#include "subdiv/refine/internal/local_level.h"
#include "subdiv/refine/refine_level.h"
#include "subdiv/eval/internal/sharp_patch.h"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>

namespace subdiv {

bool sector_eigen(const Level& L, const VertexFaces& vf, const SchemeOptions& options, const Vec3* P, int v, int f,
                  std::vector<SectorMode>& modes) {
  // The sector, face by face across smooth edges at v.
  std::vector<int> sector{f};
  for (size_t q = 0; q < sector.size(); ++q) {
    const int g = sector[q], b = L.face_begin(g);
    if (L.face_size(g) != 4) return false;
    int j = 0;
    while (j < 4 && L.face_verts[b + j] != v) ++j;
    if (j == 4) return false;
    for (int e : {L.face_edges[b + j], L.face_edges[b + (j + 3) % 4]}) {
      if (L.edge_sharp(e) > 0) continue;
      for (int t = vf.begin(v); t < vf.end(v); ++t) {
        const int h = vf.faces[t];
        if (h == g || std::find(sector.begin(), sector.end(), h) != sector.end()) continue;
        const int bh = L.face_begin(h);
        for (int i = 0; i < L.face_size(h); ++i)
          if (L.face_edges[bh + i] == e) sector.push_back(h);
      }
    }
  }
  // Ring points and the child vertex each maps to (Far's order: vertices, faces, edges).
  const int nV = L.n_vertices, nF = L.n_faces();
  std::vector<int> ring{v}, child{v};
  auto add = [&](int point, int c) {
    for (size_t i = 0; i < ring.size(); ++i)
      if (ring[i] == point) return child[i] == c;
    ring.push_back(point);
    child.push_back(c);
    return true;
  };
  for (int g : sector) {
    const int b = L.face_begin(g);
    int j = 0;
    while (L.face_verts[b + j] != v) ++j;
    if (!add(L.face_verts[b + (j + 1) % 4], nV + nF + L.face_edges[b + j]) ||
        !add(L.face_verts[b + (j + 3) % 4], nV + nF + L.face_edges[b + (j + 3) % 4]) ||
        !add(L.face_verts[b + (j + 2) % 4], nV + g))
      return false;
  }
  const int n = static_cast<int>(ring.size());
  Level C;
  RefineScratch scratch;
  refine_topology(L, options, C, scratch);
  std::vector<Vec3> unit(nV, Vec3(0, 0, 0)), Q(C.n_vertices);
  Eigen::MatrixXd S(n, n);
  for (int j0 = 0; j0 < n; j0 += 3) {
    std::fill(unit.begin(), unit.end(), Vec3(0, 0, 0));
    for (int c = 0; c < 3 && j0 + c < n; ++c) unit[ring[j0 + c]][c] = 1;
    refine_points(L, options, unit.data(), C, Q.data(), scratch);
    for (int i = 0; i < n; ++i)
      for (int c = 0; c < 3 && j0 + c < n; ++c) S(i, j0 + c) = Q[child[i]][c];
  }
  Eigen::EigenSolver<Eigen::MatrixXd> es(S.transpose());
  if (es.info() != Eigen::Success) return false;
  modes.clear();
  for (int i = 0; i < n; ++i) {
    const auto lam = es.eigenvalues()[i];
    if (std::abs(lam.imag()) > 1e-9 || lam.real() > 1 - 1e-9) continue;
    Vec3 t(0, 0, 0);
    if (P)
      for (int j = 0; j < n; ++j) t += es.eigenvectors()(j, i).real() * P[ring[j]];
    modes.push_back({lam.real(), t});
  }
  std::sort(modes.begin(), modes.end(), [](const SectorMode& a, const SectorMode& b) { return a.lambda > b.lambda; });
  return modes.size() >= 2;
}

bool sector_normal(const Level& L, const VertexFaces& vf, const SchemeOptions& options, const Vec3* P, int v, int f,
                   const Vec3& reference, Vec3& normal) {
  std::vector<SectorMode> modes;
  if (!sector_eigen(L, vf, options, P, v, f, modes)) return false;
  // Pairs among the leading modes whose eigenvalue ties with the second one.
  size_t last = 1;
  while (last + 1 < modes.size() && std::abs(modes[last + 1].lambda - modes[1].lambda) < 1e-9) ++last;
  double best = -1;
  for (size_t a = 0; a <= last; ++a)
    for (size_t b = a + 1; b <= last; ++b) {
      Vec3 c = OpenMesh::cross(modes[a].tangent, modes[b].tangent);
      const double len = c.norm();
      if (!(len > 0)) continue;
      c /= len;
      const double d = OpenMesh::dot(c, reference);
      if (std::abs(d) > best) {
        best = std::abs(d);
        normal = d < 0 ? -c : c;
      }
    }
  return best > 0.9;  // within about 25 degrees of the measured normal
}

CornerKind classify_corner(const Level& L, const VertexFaces& vf, const SchemeOptions& options, int f, int k,
                           double& lambda, double& mu) {
  const int v = L.face_verts[L.face_begin(f) + k];
  bool quads = L.face_size(f) == 4;
  for (int j = vf.begin(v); j < vf.end(v); ++j) quads = quads && L.face_size(vf.faces[j]) == 4;
  if (!quads) {  // one local step makes every face a quad; the child of v keeps its local number
    Level local, child;
    std::vector<Vec3> none;
    crop_level(L, vf, none, f, 2, local, none);
    RefineScratch scratch;
    refine_topology(local, options, child, scratch);
    VertexFaces cvf;
    cvf.build(child);
    return classify_corner(child, cvf, options, k, 0, lambda, mu);  // child face k holds corner k at its 0
  }
  if (regular_corner(L, vf, f, k)) return CornerKind::Regular;
  if (!stationary_irregular_corner(L, vf, f, k)) return CornerKind::Decaying;
  std::vector<SectorMode> modes;
  if (!sector_eigen(L, vf, options, nullptr, v, f, modes) || modes.size() < 3) return CornerKind::Decaying;
  lambda = std::sqrt(std::max(0.0, modes[0].lambda * modes[1].lambda));  // ring areas shrink like lambda1 lambda2
  mu = modes[2].lambda;
  if (!(lambda > 0 && lambda < 1 && mu > 0)) return CornerKind::Decaying;
  return CornerKind::Irregular;
}

}  // namespace subdiv
