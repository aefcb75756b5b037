#include "subdiv/eval/internal/sector_eigen.h"

#include "subdiv/refine/internal/local_level.h"
#include "subdiv/refine/refine_level.h"
#include "subdiv/eval/internal/sharp_patch.h"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>

namespace subdiv {

namespace {

// The sector of quad f at v (faces reached across smooth edges at v), its one-ring (v, then the
// edge neighbours and face diagonals, each once) and the matrix S mapping the ring onto the
// child ring (row i: the child of ring point i). False if a face is not a quad or the ring is
// not closed under refinement.
bool sector_matrix(const Level& L, const VertexFaces& vf, const SchemeOptions& options, int v, int f,
                   std::vector<int>& sector, std::vector<int>& ring, Eigen::MatrixXd& S) {
  sector.assign(1, f);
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
  std::vector<int> child{v};
  ring.assign(1, v);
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
  S.resize(n, n);
  for (int j0 = 0; j0 < n; j0 += 3) {
    std::fill(unit.begin(), unit.end(), Vec3(0, 0, 0));
    for (int c = 0; c < 3 && j0 + c < n; ++c) unit[ring[j0 + c]][c] = 1;
    refine_points(L, options, unit.data(), C, Q.data(), scratch);
    for (int i = 0; i < n; ++i)
      for (int c = 0; c < 3 && j0 + c < n; ++c) S(i, j0 + c) = Q[child[i]][c];
  }
  return true;
}

double angle_between(const Eigen::RowVector3d& a, const Eigen::RowVector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

// T is non-negative: its leading eigenvalue mu is real with a positive eigenvector r
// (Perron-Frobenius), so every interior point moves like mu^m r_i (l . data) where mu > 1/2, and
// like m 2^-(m-1) r_i (l c Y_C) where mu = 1/2 (a Jordan block with the crease modes): all
// interior edges share the direction w. False where mu is not simple and real, r not positive,
// mu below 1/2, or w vanishes.
bool interior_direction(const Eigen::MatrixXd& T, const Eigen::MatrixXd& c, const Eigen::MatrixXd& YI,
                        const Eigen::MatrixXd& YC, Eigen::RowVector3d& w) {
  const int ni = static_cast<int>(T.rows()), nc = static_cast<int>(c.cols());
  if (ni == 0) return false;
  Eigen::EigenSolver<Eigen::MatrixXd> right(T), left(T.transpose());
  if (right.info() != Eigen::Success || left.info() != Eigen::Success) return false;
  int ir = 0, il = 0;
  for (int i = 1; i < ni; ++i)
    if (right.eigenvalues()[i].real() > right.eigenvalues()[ir].real()) ir = i;
  const double mu = right.eigenvalues()[ir].real();
  for (int i = 1; i < ni; ++i)
    if (std::abs(left.eigenvalues()[i] - mu) < std::abs(left.eigenvalues()[il] - mu)) il = i;
  for (int i = 0; i < ni; ++i)  // simple and real
    if (i != ir && std::abs(right.eigenvalues()[i] - mu) < 1e-6) return false;
  if (std::abs(right.eigenvalues()[ir].imag()) > 1e-12 || std::abs(left.eigenvalues()[il] - mu) > 1e-9) return false;
  Eigen::VectorXd r = right.eigenvectors().col(ir).real(), l = left.eigenvectors().col(il).real();
  if (r.sum() < 0) r = -r;
  if (r.minCoeff() <= 1e-12 * r.maxCoeff()) return false;
  const double lr = l.dot(r);
  if (!(std::abs(lr) > 1e-12)) return false;
  l /= lr;
  if (mu > 0.5 + 1e-7)
    w = l.transpose() * YI + (l.transpose() * c * YC) / (mu - 0.5);
  else if (std::abs(mu - 0.5) <= 1e-10 && nc > 0)
    w = l.transpose() * c * YC;
  else
    return false;
  double scale = 0;
  for (int i = 0; i < ni; ++i) scale = std::max(scale, YI.row(i).norm());
  for (int i = 0; i < nc; ++i) scale = std::max(scale, YC.row(i).norm());
  return w.norm() > 1e-9 * scale;
}

}  // namespace

bool sector_eigen(const Level& L, const VertexFaces& vf, const SchemeOptions& options, const Vec3* P, int v, int f,
                  std::vector<SectorMode>& modes) {
  std::vector<int> sector, ring;
  Eigen::MatrixXd S;
  if (!sector_matrix(L, vf, options, v, f, sector, ring, S)) return false;
  const int n = static_cast<int>(ring.size());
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

bool sector_wedge_angle(const Level& L, const VertexFaces& vf, const SchemeOptions& options, const Vec3* P, int v,
                        int f, double& angle) {
  bool quads = true;
  for (int t = vf.begin(v); t < vf.end(v); ++t) {
    const int g = vf.faces[t];
    quads = quads && L.face_size(g) == 4;
    if (L.is_hole(g)) return false;  // the wedge (non-hole faces) and the sector would differ
  }
  if (!quads) {  // one local step makes every face a quad; child face k holds corner k at its 0
    int k = 0;
    while (k < L.face_size(f) && L.face_verts[L.face_begin(f) + k] != v) ++k;
    Level local, child;
    std::vector<Vec3> points(P, P + L.n_vertices), local_points;
    crop_level(L, vf, points, f, 2, local, local_points);
    RefineScratch scratch;
    refine_topology(local, options, child, scratch);
    std::vector<Vec3> child_points(child.n_vertices);
    refine_points(local, options, local_points.data(), child, child_points.data(), scratch);
    VertexFaces cvf;
    cvf.build(child);
    return sector_wedge_angle(child, cvf, options, child_points.data(), k, k, angle);
  }
  if (L.vertex_sharp(v) > 0 && !is_infinite(L.vertex_sharp(v))) return false;  // rule still changing
  for (int t = vf.begin(v); t < vf.end(v); ++t) {
    const int g = vf.faces[t], b = L.face_begin(g);
    for (int i = 0; i < 4; ++i) {
      const int e = L.face_edges[b + i];
      if (L.face_verts[b + i] != v && L.face_verts[b + (i + 1) % 4] != v) continue;
      if (L.edge_sharp(e) > 0 && !is_infinite(L.edge_sharp(e))) return false;  // semi-sharp: not stationary
    }
  }
  std::vector<int> sector, ring;
  Eigen::MatrixXd S;
  if (!sector_matrix(L, vf, options, v, f, sector, ring, S)) return false;
  const int n = static_cast<int>(ring.size());
  // v must stay where it is (the corner rule); the ring's other points split into crease
  // neighbours (child: the midpoint of v and itself) and the interior I.
  for (int j = 0; j < n; ++j)
    if (S(0, j) != (j == 0 ? 1.0 : 0.0)) return false;
  std::vector<int> crease, interior, slot(n, -1);
  std::vector<char> on_crease(n, 0);
  for (int i = 1; i < n; ++i) {
    bool is_crease = S(i, 0) == 0.5 && S(i, i) == 0.5;
    for (int j = 1; j < n && is_crease; ++j) is_crease = j == i || S(i, j) == 0;
    on_crease[i] = is_crease;
    std::vector<int>& part = is_crease ? crease : interior;
    slot[i] = static_cast<int>(part.size());
    part.push_back(i);
  }
  // Relative to v (fixed), crease points shrink like 2^-m exactly: Y_C(m) = 2^-m Y_C. The
  // interior follows Y_I(m+1) = T Y_I(m) + c Y_C(m).
  const int nc = static_cast<int>(crease.size()), ni = static_cast<int>(interior.size());
  Eigen::MatrixXd YC(nc, 3), YI(ni, 3), T(ni, ni), c(ni, nc);
  for (int a = 0; a < nc; ++a)
    for (int k = 0; k < 3; ++k) YC(a, k) = P[ring[crease[a]]][k] - P[v][k];
  for (int a = 0; a < ni; ++a) {
    for (int k = 0; k < 3; ++k) YI(a, k) = P[ring[interior[a]]][k] - P[v][k];
    for (int b = 0; b < ni; ++b) T(a, b) = S(interior[a], interior[b]);
    for (int b = 0; b < nc; ++b) c(a, b) = S(interior[a], crease[b]);
  }
  // The limit direction of each edge neighbour: its crease tangent, or the interior's common
  // direction w.
  Eigen::RowVector3d w(0, 0, 0);
  const bool one_face = sector.size() == 1 && nc == 2;
  if (!one_face && !interior_direction(T, c, YI, YC, w)) return false;
  angle = 0;
  for (int g : sector) {
    const int b = L.face_begin(g);
    int j = 0;
    while (L.face_verts[b + j] != v) ++j;
    auto direction = [&](int point) -> Eigen::RowVector3d {
      const int i = static_cast<int>(std::find(ring.begin(), ring.end(), point) - ring.begin());
      return on_crease[i] ? Eigen::RowVector3d(YC.row(slot[i])) : w;
    };
    angle += angle_between(direction(L.face_verts[b + (j + 1) % 4]), direction(L.face_verts[b + (j + 3) % 4]));
  }
  return std::isfinite(angle);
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
    // Child face k holds corner k: at its own corner k for a quad (Far keeps quad children
    // axis-aligned), at its corner 0 for an n-gon's sub-faces.
    return classify_corner(child, cvf, options, k, L.face_size(f) == 4 ? k : 0, lambda, mu);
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

CornerKind classify_corner_after_decay(const Level& L, const VertexFaces& vf, const SchemeOptions& options, int f,
                                       int k, double& lambda, double& mu, int& levels, int max_levels) {
  levels = 0;
  CornerKind kind = classify_corner(L, vf, options, f, k, lambda, mu);
  Level cur = L;
  VertexFaces cur_vf = vf;
  std::vector<Vec3> none;
  RefineScratch scratch;
  while (kind == CornerKind::Decaying && levels < max_levels) {
    // One local step: the crop keeps f as face 0 with its corner order; child face k holds
    // corner k, at its own corner k for a quad (Far keeps quad children axis-aligned), at its
    // corner 0 for an n-gon's sub-faces.
    const bool quad = cur.face_size(f) == 4;
    Level local, child;
    crop_level(cur, cur_vf, none, f, 2, local, none);
    refine_topology(local, options, child, scratch);
    cur = std::move(child);
    cur_vf.build(cur);
    f = k;
    if (!quad) k = 0;
    ++levels;
    kind = classify_corner(cur, cur_vf, options, f, k, lambda, mu);
  }
  return kind;
}

}  // namespace subdiv
