#include "subdiv/integrals/gauss_bonnet.h"

#include "subdiv/eval/differential.h"
#include "subdiv/eval/internal/sector_eigen.h"
#include "subdiv/eval/limit_eval.h"
#include "subdiv/integrals/integrate.h"
#include "subdiv/integrals/internal/series_tail.h"
#include "subdiv/refine/topology.h"

#include <Eigen/Dense>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>

namespace subdiv {

bool has_infinitely_sharp_features(const Mesh& mesh) {
  for (double s : mesh.edge_sharpness)
    if (s >= kInfiniteSharpness) return true;
  for (double s : mesh.vertex_sharpness)
    if (s >= kInfiniteSharpness) return true;
  return false;
}

namespace {

// Patch corner c at kCorner[c]; the edge from corner c to c + 1 is patch edge c.
constexpr double kCorner[4][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};

// One face edge on G seen from one face, as patch edges (two halves for an n-gon's edge).
struct EdgeSide {
  int patch = 0, patch_edge = 0, face = 0, face_edge = 0;
  bool boundary = false;
};

struct Topology {
  Level L;
  SchemeOptions options;
  VertexFaces vf;
  std::vector<Vec3> P;
  std::vector<int> nf;           // non-hole faces on each edge
  std::vector<char> in_g;        // edge of the crease graph G
  std::vector<int> first_patch;  // by face; -1 for holes
};

int find(std::vector<int>& parent, int x) {
  while (parent[x] != x) x = parent[x] = parent[parent[x]];
  return x;
}

// Geodesic curvature integrand c''.(N x c') / |c'|^2 at t along patch edge j (the patch on the left).
double kg_integrand(const PatchSurface& s, int patch, int j, double t, bool& bad) {
  const double u = j == 0 ? t : j == 1 ? 1 : j == 2 ? 1 - t : 0;
  const double v = j == 0 ? 0 : j == 1 ? t : j == 2 ? 1 : 1 - t;
  const LimitPoint lp = s.evaluate(patch, u, v);
  const Differential d = differential(lp);
  const bool along_u = j == 0 || j == 2;
  const double sign = j < 2 ? 1.0 : -1.0;
  const Vec3 d1 = along_u ? lp.du : lp.dv, d2 = along_u ? lp.duu : lp.dvv;
  const double len2 = d1.sqrnorm();
  // A chart that folds at a corner (interior angle pi, e.g. a one-face piece between two
  // crease edges) keeps its normal; only a missing normal or tangent is a failure.
  if (!(len2 > 0) || !std::isfinite(len2) || !(d.normal.sqrnorm() > 0.5)) {
    bad = true;  // the caller decides whether the point matters
    return 0;
  }
  return sign * std::ldexp(OpenMesh::dot(d2, OpenMesh::cross(d.normal, d1)) / len2, lp.depth);
}

struct EdgeResult {
  double value = 0, error = 0;
  long evaluations = 0;
  bool ok = true, bad_point = false;
};

class EdgeQuadrature {
 public:
  EdgeQuadrature(const PatchSurface& s, const GaussBonnetOptions& o)
      : s_(s), o_(o), r8_(gauss_legendre(8)), r16_(gauss_legendre(16)) {}

  // Each half of the edge as dyadic pieces towards its end (half()).
  EdgeResult integrate(int patch, int j, double tol) const {
    EdgeResult r;
    for (int end = 0; end < 2; ++end) r.value += half(patch, j, end, tol / 2, r);
    return r;
  }

 private:
  // The half of the edge at t = 0 (end 0) or t = 1 (end 1), as the pieces at distance x in
  // [2^-(k+1), 2^-k] from the end, k = 1, 2, ..., each by adaptive quadrature. The integrand is
  // smooth inside each piece (the edge's sub-patches next to an irregular vertex are exactly
  // these; within a regular sub-patch it is one rational function), so bisection at midpoints
  // never straddles a knot; intervals that did (the pieces used to start at 2^-26 from the
  // ends) carried kinks that G8 and G16 both missed by up to 1e-9 next to a dart. The pieces
  // decay like 2^-k at a regular end and like 2^-k(1 - beta) where the integrand grows like
  // x^-beta (beta = 0.29 next to catmark_inf_crease1's dart, where a value t0 f(t0) for the
  // last 2^-26 missed 1.3e-6): the rest of the half is Shanks' e_2 of the partial sums once it
  // settles (its error the change since a piece earlier), at most 44 pieces deep (nodes
  // 1 - x of end 1 keep about 53 - k bits of x). Beyond 2^-26 each piece is one 16-point rule:
  // closer than about 1e-9 to an irregular vertex the evaluations lose digits (10 % at 1e-12
  // from a crease vertex of catmark_fvar_project0), which bisection would chase; there the
  // partial sums' limit is taken where it agrees best.
  double half(int patch, int j, int end, double tol, EdgeResult& r) const {
    constexpr int kMaxPieces = 44, kAdaptivePieces = 26;
    double partial[kMaxPieces], sum = 0, piece = 0, best = NAN, best_error = INFINITY;
    // A piece whose bisection stops at its limit is not a failure by itself: the half is judged
    // by its total error (the pieces' differences plus the tail's), so that the digits lost
    // next to an irregular vertex count where they matter only.
    const bool ok_before = r.ok;
    const double error_before = r.error;
    for (int k = 1; k <= kMaxPieces; ++k) {
      const double hi = std::ldexp(1.0, -k), lo = hi / 2, previous = piece;
      const double a = end == 0 ? lo : 1 - hi, b = end == 0 ? hi : 1 - lo;
      // Nodes 1 - x hold x to 2^-53: a relative error 2^-53 / lo in x, and about that in f.
      const double floor = end == 0 ? 1e-13 : std::max(1e-13, 64 * std::ldexp(1.0, -53) / lo);
      piece = k <= kAdaptivePieces ? interval(patch, j, a, b, tol, 0, r, floor) : fixed_rule(patch, j, a, b, r);
      sum += piece;
      partial[k - 1] = sum;
      if (!std::isfinite(sum)) return sum;
      // Shrinking pieces, ratio at most 0.9: the rest is below 9 times the last one.
      if (k >= 3 && std::abs(piece) <= std::abs(previous) && 9 * std::abs(piece) < best_error)
        best = sum, best_error = 9 * std::abs(piece);
      if (k >= 7) {
        const double now = internal::shanks2(&partial[k - 5]), before = internal::shanks2(&partial[k - 6]);
        const double err = std::abs(now - before);
        if (std::isfinite(now) && std::isfinite(err) && err < best_error) best = now, best_error = err;
      }
      if (best_error <= tol / 4) break;
    }
    if (!std::isfinite(best)) {  // the pieces do not settle
      r.ok = false;
      r.error += 10 * std::abs(piece);
      return sum;
    }
    r.error += best_error;
    r.ok = ok_before && std::isfinite(r.error) && r.error - error_before <= 100 * tol;
    return best;
  }

  double fixed_rule(int patch, int j, double a, double b, EdgeResult& r) const {
    double absval = 0;
    return rule(patch, j, a, b, r16_, absval, r);
  }

  double rule(int patch, int j, double a, double b, const QuadratureRule& q, double& absval, EdgeResult& r) const {
    double sum = 0;
    absval = 0;
    for (size_t i = 0; i < q.nodes.size(); ++i) {
      // A node that rounds onto a folding corner has no normal: it counts only on an interval
      // above 2^-30 (below, (b - a) sup |f| is far under the tolerance).
      bool bad = false;
      const double f = kg_integrand(s_, patch, j, a + (b - a) * q.nodes[i], bad);
      if (bad && b - a > 1.0 / (1u << 30)) r.bad_point = true;
      sum += q.weights[i] * f;
      absval += q.weights[i] * std::abs(f);
    }
    r.evaluations += static_cast<long>(q.nodes.size());
    return sum * (b - a);
  }

  // Orders 8 and 16 compared; bisection where they differ by more than tol * (b - a).
  // `floor`: the relative rounding floor of the integrand there.
  double interval(int patch, int j, double a, double b, double tol, int depth, EdgeResult& r,
                  double floor = 1e-13) const {
    double abs8, abs16;
    const double i8 = rule(patch, j, a, b, r8_, abs8, r), i16 = rule(patch, j, a, b, r16_, abs16, r);
    const double diff = std::abs(i16 - i8);
    if (!std::isfinite(i16)) {
      r.ok = false;
      r.error = INFINITY;
      return i16;
    }
    // Accepted: within tol per unit length; at the rounding floor (`floor` of int |f|); or below
    // tol / 1000 in absolute terms (next to a folding corner the normal, from du x dv with du
    // and dv nearly parallel, carries a rounding error ~ eps / t that no bisection removes;
    // at most 2 max_split such intervals per edge, so their sum stays below the tolerance).
    if (diff <= std::max({tol * (b - a), floor * abs16 * (b - a), 1e-3 * tol})) {
      r.error += diff;
      return i16;
    }
    if (depth >= o_.max_split || r.evaluations >= o_.max_evaluations) {
      r.ok = false;
      r.error += diff;
      return i16;
    }
    const double m = 0.5 * (a + b);
    return interval(patch, j, a, m, tol, depth + 1, r, floor) + interval(patch, j, m, b, tol, depth + 1, r, floor);
  }

  const PatchSurface& s_;
  const GaussBonnetOptions& o_;
  QuadratureRule r8_, r16_;
};

Topology build_topology(const Mesh& mesh, const LimitEvaluator& eval, const std::vector<LimitPatch>& patches) {
  Topology t;
  t.L = level_from_mesh(mesh, &t.options);
  t.vf.build(t.L);
  t.P = mesh_points(mesh);
  const Level& L = t.L;
  t.nf.assign(L.n_edges(), 0);
  for (int f = 0; f < L.n_faces(); ++f) {
    if (L.is_hole(f) || eval.face_method(f) == FaceMethod::Hole) continue;
    for (int i = L.face_begin(f), e = i + L.face_size(f); i < e; ++i) ++t.nf[L.face_edges[i]];
  }
  t.in_g.assign(L.n_edges(), 0);
  for (int e = 0; e < L.n_edges(); ++e) t.in_g[e] = t.nf[e] == 1 || (t.nf[e] == 2 && is_infinite(L.edge_sharp(e)));
  t.first_patch.assign(L.n_faces(), -1);
  for (int p = static_cast<int>(patches.size()) - 1; p >= 0; --p) t.first_patch[patches[p].face] = p;
  return t;
}

// The sides of the edges of G, as patch edges.
std::vector<EdgeSide> edge_sides(const Topology& t) {
  const Level& L = t.L;
  std::vector<EdgeSide> sides;
  for (int f = 0; f < L.n_faces(); ++f) {
    const int p0 = t.first_patch[f], n = L.face_size(f);
    if (p0 < 0) continue;
    for (int i = 0; i < n; ++i) {
      const int e = L.face_edges[L.face_begin(f) + i];
      if (!t.in_g[e]) continue;
      const bool boundary = t.nf[e] == 1;
      if (n == 4) {
        sides.push_back({p0, i, f, i, boundary});
      } else {  // sub-face i: vertex i to the edge midpoint; sub-face i + 1: midpoint to vertex i + 1
        sides.push_back({p0 + i, 0, f, i, boundary});
        sides.push_back({p0 + (i + 1) % n, 3, f, i, boundary});
      }
    }
  }
  return sides;
}

void integrate_edges(const Topology& t, const PatchSurface& s, const GaussBonnetOptions& o, GaussBonnetTerms& out) {
  const std::vector<EdgeSide> sides = edge_sides(t);
  std::vector<EdgeResult> res(sides.size());
  EdgeQuadrature quad(s, o);
  const double tol = o.tol / std::max<size_t>(sides.size(), 1);
  auto body = [&](size_t k) { res[k] = quad.integrate(sides[k].patch, sides[k].patch_edge, tol); };
  if (o.parallel)
    tbb::parallel_for(size_t(0), sides.size(), body);
  else
    for (size_t k = 0; k < sides.size(); ++k) body(k);
  for (size_t k = 0; k < sides.size(); ++k) {  // fixed order: deterministic sums
    const EdgeResult& r = res[k];
    (sides[k].boundary ? out.kg_boundary : out.kg_creases) += r.value;
    (sides[k].boundary ? out.kg_boundary_error : out.kg_creases_error) += r.error;
    out.evaluations += r.evaluations;
    if (!r.ok || r.bad_point) {
      out.converged = false;
      char buf[200];
      std::snprintf(buf, sizeof buf, "face %d edge %d (%s): geodesic curvature %s", sides[k].face, sides[k].face_edge,
                    sides[k].boundary ? "boundary" : "crease",
                    r.bad_point ? "undefined at some point (degenerate tangent)"
                                : "quadrature did not meet its tolerance within the bisection limit");
      out.unconverged.push_back(buf);
    }
  }
}

// Unit limit tangent at patch corner c along the patch edge towards corner c + step (1 or 3).
Vec3 corner_tangent(const PatchSurface& s, int patch, int c, int step, double tau, long& evals) {
  const int o = (c + step) % 4;
  const double du = kCorner[o][0] - kCorner[c][0], dv = kCorner[o][1] - kCorner[c][1];
  const LimitPoint lp = s.evaluate(patch, kCorner[c][0] + tau * du, kCorner[c][1] + tau * dv);
  ++evals;
  const Vec3 d1 = du * lp.du + dv * lp.dv;
  const Vec3 d2 = du * du * lp.duu + 2 * du * dv * lp.duv + dv * dv * lp.dvv;
  Vec3 tangent = d1 - std::ldexp(tau, lp.depth) * d2;  // c'(0) = c'(tau) - tau c''(tau) + O(tau^2)
  const double len = tangent.norm();
  return len > 0 ? tangent / len : tangent;
}

double angle_between(const Vec3& a, const Vec3& b) {
  return std::atan2(OpenMesh::cross(a, b).norm(), OpenMesh::dot(a, b));
}

// Angle of face f at its corner i: between the limit tangents of its out-edge (to the next
// corner) and in-edge. The tangents c'(tau) - tau c''(tau) at tau_k = 2^-(20+k) give angles
// a_k that converge geometrically (exactly at once along B-spline pieces; like (mu/lambda)^k
// along smooth edges at an irregular corner, lambda, mu its leading eigenvalues): Aitken's
// delta-squared of a_0..a_2 and of a_3..a_5, the second returned, their difference the error.
double face_corner_angle(const Topology& t, const PatchSurface& s, int f, int i, double& error, long& evals) {
  const bool quad = t.L.face_size(f) == 4;
  const int patch = t.first_patch[f] + (quad ? 0 : i), c = quad ? i : 0;
  double a[6];
  for (int k = 0; k < 6; ++k) {
    const double tau = std::ldexp(1.0, -20 - k);
    a[k] = angle_between(corner_tangent(s, patch, c, 1, tau, evals), corner_tangent(s, patch, c, 3, tau, evals));
  }
  auto aitken = [](double x0, double x1, double x2) {
    const double d1 = x2 - x1, d2 = x2 - 2 * x1 + x0;
    return std::abs(d2) > 1e-300 && std::abs(d1) < std::abs(x1 - x0) ? x2 - d1 * d1 / d2 : x2;
  };
  const double first = aitken(a[0], a[1], a[2]), second = aitken(a[3], a[4], a[5]);
  error = std::abs(second - first);
  if (error <= 1e-10) return second;
  // Not geometric: at corners where creases meet, a sector whose leading eigenvalue is not
  // simple (a Jordan block) makes the edge directions converge like 1/m in the depth
  // m = log2(1/tau) (catmark_inf_crease1, vertex 26: the angle still moves by 4e-5 a halving at
  // tau = 2^-50). There the angles at m = 8, 10, ..., 50 are fitted by a + sum_{j=1..3} c_j / (m + m0)^j
  // over m = 30..50 and over m = 20..40; the first is returned, their difference the error
  // (unless the deep Aitken below agrees better).
  double b[22], m[22];
  for (int k = 0; k < 22; ++k) {
    m[k] = 8.0 + 2.0 * k;
    const double tau = std::ldexp(1.0, -8 - 2 * k);
    b[k] = angle_between(corner_tangent(s, patch, c, 1, tau, evals), corner_tangent(s, patch, c, 3, tau, evals));
  }
  // The series is in 1/(m + m0) for an offset m0 the sector sets (the depth the patch's own level
  // adds); m0 in 0, 0.5, ..., 6 is chosen where the two windows agree best (catmark_inf_crease1
  // face 14: 1.5e-5 apart at m0 = 0, 2.6e-7 at m0 = 3).
  auto fit = [&](int lo, int hi, double m0) {
    Eigen::MatrixXd X(hi - lo + 1, 4);
    Eigen::VectorXd y(hi - lo + 1);
    for (int k = lo; k <= hi; ++k) {
      for (int j = 0; j < 4; ++j) X(k - lo, j) = std::pow(m[k] + m0, -j);
      y(k - lo) = b[k];
    }
    return X.colPivHouseholderQr().solve(y)(0);
  };
  double late = NAN, late_error = INFINITY;
  for (int step = 0; step <= 12; ++step) {
    const double m0 = 0.5 * step, l = fit(11, 21, m0), e = std::abs(l - fit(6, 16, m0));
    if (std::isfinite(l) && e < late_error) late = l, late_error = e;
  }
  // Geometric but slow (ratio about 0.86 a halving, e.g. faces 12 and 16 there): Aitken on the
  // deepest samples (m = 46, 48, 50), its error the difference with m = 40, 42, 44.
  const double deep = aitken(b[19], b[20], b[21]), deep_error = std::abs(deep - aitken(b[16], b[17], b[18]));
  double best = second;
  if (std::isfinite(deep) && deep_error < error) best = deep, error = deep_error;
  if (std::isfinite(late) && late_error < error) best = late, error = late_error;
  return best;
}

// The wedges (pieces' corners) at the measured vertices: interior angle the sum of the face
// angles. (Not the angle between the wedge's two crease tangents: at a corner vertex a wedge of
// several faces need not have one tangent plane; on catmark_inf_crease1 that angle misses the
// identity by 0.17 where the face sum closes it.)
void wedge_terms(const Topology& t, const std::vector<int>& corners, const std::vector<int>& corner_face,
                 const std::vector<double>& angle, const std::vector<double>& error, std::vector<int>& parent,
                 const std::vector<int>& n_g, const GaussBonnetOptions& o, GaussBonnetTerms& out) {
  const Level& L = t.L;
  struct Wedge {
    double sum = 0, error = 0;
    int faces = 0, face = -1;
  };
  std::vector<Wedge> w(L.face_verts.size());
  std::vector<int> roots;
  for (size_t k = 0; k < corners.size(); ++k) {
    const int r = find(parent, corners[k]);
    Wedge& x = w[r];
    if (x.faces++ == 0) roots.push_back(r), x.face = corner_face[k];
    x.sum += angle[k];
    x.error += error[k];
  }
  for (int r : roots) {
    Wedge& x = w[r];
    const int v = L.face_verts[r];
    double wedge_angle = x.sum, wedge_error = x.error, exact = 0;
    // The sector's eigen-analysis gives the angle exactly where it applies; the extrapolated
    // face angles must agree with it to their accuracy (a safeguard against a wrong branch).
    if (sector_wedge_angle(L, t.vf, t.options, t.P.data(), v, x.face, exact)) {
      if (std::abs(exact - wedge_angle) <= 1e-3 + 10 * wedge_error) {
        wedge_angle = exact;
        wedge_error = 1e-15 * (x.faces + 1);
        ++out.sector_wedges;
      } else {
        out.converged = false;
        char buf[240];
        std::snprintf(buf, sizeof buf,
                      "vertex %d: the sector eigen-analysis gives corner angle %.12g, the extrapolated face angles "
                      "%.12g (error estimate %.2g); kept the latter",
                      v, exact, wedge_angle, wedge_error);
        out.unconverged.push_back(buf);
      }
    }
    out.corner_angles += (n_g[v] == 0 ? 2 * M_PI : M_PI) - wedge_angle;
    out.corner_error += wedge_error;
    if (!(wedge_error <= 100 * o.tol) || !std::isfinite(wedge_angle)) {
      out.converged = false;
      char buf[200];
      std::snprintf(buf, sizeof buf,
                    "vertex %d: corner angle %.12g not converged (extrapolations from 2^-20..2^-22 and 2^-23..2^-25 "
                    "differ by %.2g)",
                    v, wedge_angle, wedge_error);
      out.unconverged.push_back(buf);
    }
  }
}

// Corner and cone terms; also counts chi(G)'s vertices.
void corner_terms(const Topology& t, const PatchSurface& s, const GaussBonnetOptions& o, GaussBonnetTerms& out) {
  const Level& L = t.L;
  const int nc = static_cast<int>(L.face_verts.size());
  std::vector<int> parent(nc);
  std::iota(parent.begin(), parent.end(), 0);
  // Join the corners at each end of a smooth (non-G) edge shared by two faces: wedges.
  std::vector<std::vector<std::pair<int, int>>> edge_corners(L.n_edges());  // (corner index, vertex)
  for (int f = 0; f < L.n_faces(); ++f) {
    if (t.first_patch[f] < 0) continue;
    const int b = L.face_begin(f), n = L.face_size(f);
    for (int i = 0; i < n; ++i) {
      edge_corners[L.face_edges[b + i]].push_back({b + i, L.face_verts[b + i]});
      edge_corners[L.face_edges[b + i]].push_back({b + (i + 1) % n, L.face_verts[b + (i + 1) % n]});
    }
  }
  for (int e = 0; e < L.n_edges(); ++e) {
    if (t.in_g[e]) continue;
    const auto& ec = edge_corners[e];
    for (size_t x = 0; x < ec.size(); ++x)
      for (size_t y = x + 1; y < ec.size(); ++y)
        if (ec[x].second == ec[y].second) parent[find(parent, ec[x].first)] = find(parent, ec[y].first);
  }
  std::vector<int> n_g(L.n_vertices, 0), n_inf(L.n_vertices, 0);
  for (int e = 0; e < L.n_edges(); ++e) {
    if (!t.in_g[e]) continue;
    for (int k = 0; k < 2; ++k) {
      ++n_g[L.edge_verts[2 * e + k]];
      n_inf[L.edge_verts[2 * e + k]] += is_infinite(L.edge_sharp(e));
    }
  }
  std::vector<char> measured(L.n_vertices, 0);
  for (int v = 0; v < L.n_vertices; ++v) {
    const bool corner = is_infinite(L.vertex_sharp(v));
    out.chi_crease_graph += n_g[v] > 0;                     // V_G (the caller subtracts E_G)
    if (!corner && n_g[v] == 0) continue;                   // smooth: angles sum to 2 pi
    if (!corner && n_g[v] == 2 && n_inf[v] == 2) continue;  // crease vertex: interior angles pi
    if (!corner && n_g[v] == 1 && n_inf[v] == 1) {          // dart: one corner of angle 2 pi
      out.corner_angles -= M_PI;
      ++out.dart_vertices;
      continue;
    }
    measured[v] = 1;
    ++out.corner_vertices;
    out.cone_vertices += n_g[v] == 0;
  }
  // Sum the face angles of every wedge at the measured vertices.
  std::vector<int> corners;
  for (int f = 0; f < L.n_faces(); ++f)
    if (t.first_patch[f] >= 0)
      for (int i = 0; i < L.face_size(f); ++i)
        if (measured[L.face_verts[L.face_begin(f) + i]]) corners.push_back(L.face_begin(f) + i);
  std::vector<double> angle(corners.size()), error(corners.size());
  std::vector<long> evals(corners.size(), 0);
  std::vector<int> corner_face(corners.size());
  for (size_t k = 0; k < corners.size(); ++k)
    corner_face[k] = L.face_offsets.empty()
                         ? corners[k] / 4
                         : static_cast<int>(std::upper_bound(L.face_offsets.begin(), L.face_offsets.end(), corners[k]) -
                                            L.face_offsets.begin()) -
                               1;
  auto body = [&](size_t k) {
    const int f = corner_face[k];
    angle[k] = face_corner_angle(t, s, f, corners[k] - L.face_begin(f), error[k], evals[k]);
  };
  if (o.parallel)
    tbb::parallel_for(size_t(0), corners.size(), body);
  else
    for (size_t k = 0; k < corners.size(); ++k) body(k);
  wedge_terms(t, corners, corner_face, angle, error, parent, n_g, o, out);
  for (long e : evals) out.evaluations += e;
}

// Interior smooth vertices of valence 2: the limit surface is not regular there (docs/ACCURACY.md:
// the K dA of each ring is about the same, int K dA diverges like log 1/r), so the identity does
// not hold whatever the quadrature does; said once per vertex.
void interior_valence2_notes(const Topology& t, GaussBonnetTerms& out) {
  const Level& L = t.L;
  std::vector<int> smooth(L.n_vertices, 0);  // edges with two non-hole faces and no sharpness
  for (int e = 0; e < L.n_edges(); ++e)
    for (int k = 0; k < 2; ++k) smooth[L.edge_verts[2 * e + k]] += t.nf[e] == 2 && !(L.edge_sharp(e) > 0);
  for (int v = 0; v < L.n_vertices; ++v) {
    if (L.vertex_n_edges[v] != 2 || smooth[v] != 2 || L.vertex_sharp(v) > 0) continue;
    out.converged = false;
    char buf[200];
    std::snprintf(buf, sizeof buf,
                  "vertex %d: interior valence 2, where the limit surface is not regular (int K dA diverges like "
                  "log 1/r): the identity does not apply",
                  v);
    out.unconverged.push_back(buf);
  }
}

}  // namespace

GaussBonnetTerms gauss_bonnet_terms(const Mesh& mesh, const LimitEvaluator& eval, const GaussBonnetOptions& opts) {
  GaussBonnetTerms out;
  const std::vector<LimitPatch> patches = limit_patches(mesh, eval);
  const Topology t = build_topology(mesh, eval, patches);
  const Level& L = t.L;
  long faces = 0, edges = 0, vertices = 0;
  std::vector<char> used(L.n_vertices, 0);
  for (int f = 0; f < L.n_faces(); ++f) {
    if (t.first_patch[f] < 0) continue;
    ++faces;
    for (int i = L.face_begin(f), e = i + L.face_size(f); i < e; ++i) used[L.face_verts[i]] = 1;
  }
  for (char u : used) vertices += u;
  for (int e = 0; e < L.n_edges(); ++e) {
    edges += t.nf[e] > 0;
    if (t.nf[e] > 2) {
      out.applicable = false;
      out.not_applicable = "non-manifold edge (more than two faces): the surface has no consistent sides there";
    }
    if (t.in_g[e]) {
      --out.chi_crease_graph;
      ++(t.nf[e] == 1 ? out.boundary_edges : out.crease_edges);
    }
  }
  out.chi_surface = static_cast<int>(vertices - edges + faces);
  if (!out.applicable) return out;
  const PatchSurface s = limit_patch_surface(mesh, eval);
  integrate_edges(t, s, opts, out);
  corner_terms(t, s, opts, out);
  out.chi_pieces = out.chi_surface - out.chi_crease_graph;
  interior_valence2_notes(t, out);
  return out;
}

}  // namespace subdiv
