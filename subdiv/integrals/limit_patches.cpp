// limit_patches: the limit surface as patches for integration (integrate.h: limit_patches,
// limit_patch_surface, semi_sharp_must_split): one patch per quad, n per n-gon, each with its
// extraordinary corners (their ring ratios, from Stam's eigenvalues or the sector analysis after
// semi-sharp tags are spent) and the levels to which semi-sharp tags shape its sides and corners.
// Apart from integrate.cpp's quadrature, which takes any PatchSurface.
#include "subdiv/integrals/integrate.h"

#include "subdiv/eval/limit_eval.h"
#include "subdiv/eval/internal/sector_eigen.h"
#include "subdiv/eval/internal/stam_eigen.h"
#include "subdiv/refine/topology.h"

#include <algorithm>
#include <cmath>
#include <memory>

namespace subdiv {

std::vector<LimitPatch> limit_patches(const Mesh& mesh, const LimitEvaluator& eval) {
  SchemeOptions scheme;
  const Level level = level_from_mesh(mesh, &scheme);
  VertexFaces vf;
  vf.build(level);
  // Smooth interior vertices: valence != 4 makes them EVs.
  std::vector<char> smooth_interior(static_cast<size_t>(level.n_vertices), 1);
  for (int e = 0; e < level.n_edges(); ++e)
    if (level.edge_n_faces[e] != 2 || is_sharp(level.edge_sharp(e)))
      smooth_interior[level.edge_verts[2 * e]] = smooth_interior[level.edge_verts[2 * e + 1]] = 0;
  for (int v = 0; v < level.n_vertices; ++v)
    if (is_sharp(level.vertex_sharp(v))) smooth_interior[v] = 0;
  auto ev_corner = [&](int valence, bool smooth) {
    EvCorner c;
    if (!smooth || valence == 4 || valence < 3) return c;
    const StamEigen& e = stam_eigen(valence);
    c.is_ev = true;
    c.lambda = e.lambda;
    c.mu = e.mu;
    return c;
  };
  // The largest semi-sharp tag at vertex v: its own and that of the edges of the faces around v;
  // `at_v`: only the edges at v (they set v's rules), else all of them (they move the points of
  // its 2-ring, so ring integrals follow the vertex's eigenvalues only once these are spent too).
  auto semi_sharpness_around = [&](int v, bool at_v) {
    double s = is_semi_sharp(level.vertex_sharp(v)) ? level.vertex_sharp(v) : 0.0;
    for (int j = vf.begin(v); j < vf.end(v); ++j) {
      const int g = vf.faces[j];
      for (int a = level.face_begin(g), b = a + level.face_size(g); a < b; ++a) {
        const int e = level.face_edges[a];
        const Sharpness es = level.edge_sharp(e);
        if (is_semi_sharp(es) && (!at_v || level.edge_verts[2 * e] == v || level.edge_verts[2 * e + 1] == v))
          s = std::max(s, double(es));
      }
    }
    return s;
  };
  // Levels a semi-sharp sharpness s shapes its neighbourhood: ceil(s) sharp levels (the fractional
  // part blended at the last) and one level of margin.
  auto depth_of = [](double s) { return s > 0 ? static_cast<int>(std::ceil(s)) + 1 : 0; };
  // Levels of semi-sharp refinement that reach into face f: the tags at its corners and at the
  // edges there decay by at least 1 a level (Chaikin averages never exceed the largest), and
  // once they are spent every sub-face away from the corners is a polynomial patch. One more
  // level for a fractional sharpness (blended at the last sharp level).
  auto structure_depth = [&](int f) {
    double s = 0;
    for (int i = level.face_begin(f), e = i + level.face_size(f); i < e; ++i)
      s = std::max(s, semi_sharpness_around(level.face_verts[i], false));
    return depth_of(s);
  };
  // Corner k of face f: Stam's eigenvalues at smooth interior vertices; elsewhere (faces
  // evaluated by iteration: boundaries, creases, darts, valence 2) the sector's own
  // eigenvalues where it is irregular, and conservative ratios while semi-sharp tags decay.
  auto corner_of_face = [&](int f, int k) {
    const int v = level.face_verts[level.face_begin(f) + k];
    const int valence = level.vertex_n_edges[v];
    if (smooth_interior[v] && valence >= 3) return ev_corner(valence, true);
    EvCorner c;
    if (eval.face_method(f) != FaceMethod::Iterated) return c;
    double lambda = 0.5, mu = 0.25;
    int decay = 0;
    const CornerKind kind = classify_corner_after_decay(level, vf, scheme, f, k, lambda, mu, decay);
    if (kind == CornerKind::Regular && decay == 0) return c;
    c.is_ev = true;
    c.decay_rings = std::max(kind == CornerKind::Decaying ? 12 : decay, depth_of(semi_sharpness_around(v, false)));
    if (kind == CornerKind::Irregular) {
      c.lambda = lambda;
      c.mu = mu;
    }
    return c;
  };
  auto side_depth = [&](int f, int i) {
    const Sharpness es = level.edge_sharp(level.face_edges[level.face_begin(f) + i]);
    return is_semi_sharp(es) ? depth_of(es) : 0;
  };
  auto corner_depth = [&](int f, int i) {
    return depth_of(semi_sharpness_around(level.face_verts[level.face_begin(f) + i], true));
  };
  std::vector<LimitPatch> patches;
  for (int f = 0; f < level.n_faces(); ++f) {
    if (level.is_hole(f) || eval.face_method(f) == FaceMethod::Hole) continue;
    const int n = level.face_size(f);
    if (n == 4) {
      LimitPatch p{f, -1, 0, 0, {}, structure_depth(f)};
      for (int c = 0; c < 4; ++c) {
        p.corners[c] = corner_of_face(f, c);
        p.corner_depth[c] = corner_depth(f, c);
      }
      // A semi-sharp side's sharpness follows its neighbours along the crease under Chaikin's
      // rule: its band lasts as long as the longest-lived tag at either end.
      for (int c = 0; c < 4; ++c)
        if ((p.side_depth[c] = side_depth(f, c)) > 0)
          p.side_depth[c] = std::max({p.side_depth[c], p.corner_depth[c], p.corner_depth[(c + 1) % 4]});
      patches.push_back(p);
      continue;
    }
    // n-gon: sub-face k has corner 0 at vertex k and corner 2 at the face centre, an EV of
    // valence n (Ptex / Bfr QUAD_SUBFACES), udim = 1 + isqrt(n - 1) sub-faces per row.
    const int udim = 1 + static_cast<int>(std::sqrt(static_cast<double>(n - 1)) + 1e-9);
    for (int k = 0; k < n; ++k) {
      LimitPatch p{f, k, static_cast<double>(k % udim), static_cast<double>(k / udim), {},
                   std::max(0, structure_depth(f) - 1)};  // the sub-face is the face's level 1
      p.corners[0] = corner_of_face(f, k);
      p.corners[2] = ev_corner(n, true);
      // Sub-face k: side 0 is half of face edge k, side 3 half of edge k - 1, corner 0 vertex k
      // (one level down already).
      p.side_depth[0] = std::max(0, side_depth(f, k) - 1);
      p.side_depth[3] = std::max(0, side_depth(f, (k + n - 1) % n) - 1);
      p.corner_depth[0] = std::max(0, corner_depth(f, k) - 1);
      patches.push_back(p);
    }
  }
  return patches;
}

namespace {

// A point evaluated in an n-gon's face coordinates, re-expressed in its quad sub-face's own
// parameter (u, v) in [0,1]^2, which is half the face's: D' = D/2, so depth - 1.
LimitPoint in_subface_parameter(LimitPoint lp) {
  lp.Du *= 0.5, lp.Dv *= 0.5, lp.Duu *= 0.25, lp.Duv *= 0.25, lp.Dvv *= 0.25;
  lp.depth -= 1;
  return lp;
}

}  // namespace

bool semi_sharp_must_split(const LimitPatch& p, double u0, double v0, double sz) {
  const int level = -std::ilogb(sz);  // squares are dyadic: side 2^-level
  // Only squares touching the tagged side or corner: a sub-face one row further out has the
  // tagged points in its stencil, but they enter its later levels through smooth rules only
  // (face points, edge points of untagged edges, vertex points of untagged vertices), which are
  // the B-spline's: its limit is the B-spline of its own stencil.
  const double near = sz * 0.5;
  const double lo[2] = {u0, v0}, hi[2] = {1 - (u0 + sz), 1 - (v0 + sz)};  // distances to the sides
  // side i: 0 v = 0, 1 u = 1, 2 v = 1, 3 u = 0
  const double side_dist[4] = {lo[1], hi[0], hi[1], lo[0]};
  for (int k = 0; k < 4; ++k)
    if (p.side_depth[k] > level && side_dist[k] <= near) return true;
  // corner c at (0,0), (1,0), (1,1), (0,1): Chebyshev distance of the square
  const double corner_dist[4] = {std::max(lo[0], lo[1]), std::max(hi[0], lo[1]), std::max(hi[0], hi[1]),
                                 std::max(lo[0], hi[1])};
  for (int c = 0; c < 4; ++c)
    if (p.corner_depth[c] > level && corner_dist[c] <= near) return true;
  return false;
}

PatchSurface limit_patch_surface(const Mesh& mesh, const LimitEvaluator& eval) {
  auto patches = std::make_shared<std::vector<LimitPatch>>(limit_patches(mesh, eval));
  PatchSurface s;
  s.n_patches = static_cast<int>(patches->size());
  s.evaluate = [patches, &eval](int i, double u, double v) {
    const LimitPatch& p = (*patches)[i];
    if (p.sub < 0) return eval.evaluate(p.face, u, v);
    return in_subface_parameter(eval.evaluate(p.face, p.u0 + 0.5 * u, p.v0 + 0.5 * v));
  };
  s.corners = [patches](int i) { return (*patches)[i].corners; };
  s.structure_depth = [patches](int i) { return (*patches)[i].structure_depth; };
  s.must_split = [patches](int i, double u0, double v0, double sz) {
    return semi_sharp_must_split((*patches)[i], u0, v0, sz);
  };
  s.near_exact = [patches, &eval](int i) { return eval.face_method((*patches)[i].face) == FaceMethod::Iterated; };
  s.evaluate_near = [patches, &eval](int i, int corner, double x, double y) {
    const LimitPatch& p = (*patches)[i];
    if (p.sub < 0) return eval.evaluate_near_corner(p.face, corner, x, y);
    return in_subface_parameter(eval.evaluate_near_corner(p.face, corner, x, y, p.sub));
  };
  return s;
}

}  // namespace subdiv
