// Face-varying refinement as OpenSubdiv Far does it (see fvar_refine.h). The rules are Far's
// (Vtr::FVarRefinement, PrimvarRefiner::interpFVarFrom{Faces,Edges,Verts}); the implementation is
// ours, on the CSR Level: the value topology is carried as per-corner sibling numbers, per-value
// crease spans given by corner indices, and sparse lists of the corners at seams and at vertices
// with several values, so no vertex rings are needed after level 0 (fvar_base.cpp).
#include "subdiv/refine/fvar_refine.h"
#include "subdiv/refine/internal/fvar_common.h"

#include "subdiv/refine/refine_level.h"

#include <algorithm>
#include <cstring>

namespace subdiv {
using namespace internal;
namespace {

// Sdc::Crease::ComputeFractionalWeightAtVertex over the interior edges of a value's span
// (FVarRefinement::getFractionalWeight): parent edges pe, their child halves ce.
float span_fractional_weight(Sharpness pv, Sharpness cv, const int* pe, const int* ce, int n, const Level& P,
                             const Level& C) {
  int count = 0;
  float sum = 0.0f;
  for (int i = 0; i < n; ++i) {
    const Sharpness a = P.edge_sharp(pe[i]), b = C.edge_sharp(ce[i]);
    if (a > 0.0f && b <= 0.0f) ++count, sum += a;
  }
  return fractional_weight(count, sum, pv, cv);
}

// Which side of edge fe[k] face corner k is on: 0 when its face runs along the edge from the
// edge's first vertex (each face of a manifold edge runs it one way), 1 otherwise. The child
// values of a seam's edge vertex are numbered by side.
inline int side_of(const int* fv, const int* fe, const int* ev, int k) { return fv[k] != ev[2 * fe[k]]; }

// The child's value topology: counts, corner siblings, edge and value tags, crease spans,
// interior edges, semi-sharp reclassification (Vtr::FVarRefinement::applyRefinement). Only the
// corners on seams (and linear boundaries) are visited one by one (S.special).
void refine_fvar_topology(const Level& p, const FVarLevel& pf, const Level& c, FVarLevel& cf, const CornerNav& nav,
                          FVarScratch& S) {
  const ModeFlags m(pf.mode, BoundaryInterpolation::EdgeOnly);
  const bool smooth = !m.linear_boundaries;
  const int nV = p.n_vertices, nF = p.n_faces(), nE = p.n_edges();
  const int nFV = static_cast<int>(p.face_verts.size());
  const int VF = nV, VE = nV + nF;
  const int* fv = p.face_verts.data();
  const int* fe = p.face_edges.data();
  const int* ev = p.edge_verts.data();
  const int* poff = pf.value_offset.data();
  cf.mode = pf.mode;
  cf.dim = pf.dim;
  S.multi.resize(nV);
  for (int v = 0; v < nV; ++v) S.multi[v] = poff[v + 1] - poff[v] > 1;
  // Counts: vertex-vertices (a parent vertex's values, so the same offsets), face-vertices,
  // edge-vertices (one a face of a seam).
  cf.value_offset.resize(size_t(c.n_vertices) + 1);
  int* off = cf.value_offset.data();
  std::memcpy(off, poff, (size_t(nV) + 1) * sizeof(int));
  for (int f = 0; f < nF; ++f) off[VF + f + 1] = off[VF + f] + 1;
  for (int e = 0; e < nE; ++e) off[VE + e + 1] = off[VE + e] + ((pf.edge_tag[e] & kSeam) ? p.edge_n_faces[e] : 1);
  const int nvals = off[c.n_vertices];
  auto child_corner = [&](int k, int shift) {
    const int r = nav.face_of.empty() || nav.quad(k) ? nav.local(k) : 0;
    return 4 * k + ((r + shift) & 3);
  };
  // Corner siblings: the vertex's own, 0 elsewhere but at the edge vertices of seams.
  std::uint8_t* cs;
  if (nav.face_of.empty()) {
    cf.corner_sibling.resize(4 * size_t(nFV));
    cs = cf.corner_sibling.data();
    for (int k = 0; k < nFV; ++k) {
      const std::uint32_t word = std::uint32_t(pf.corner_sibling[k]) << (8 * (k & 3));
      std::uint8_t b[4];
      for (int i = 0; i < 4; ++i) b[i] = static_cast<std::uint8_t>(word >> (8 * i));  // byte order independent
      std::memcpy(cs + 4 * size_t(k), b, 4);
    }
  } else {
    cf.corner_sibling.assign(4 * size_t(nFV), 0);
    cs = cf.corner_sibling.data();
    for (int k = 0; k < nFV; ++k) cs[child_corner(k, 0)] = pf.corner_sibling[k];
  }
  // The child's sparse corner lists (their edge and vertex counterparts in the child).
  cf.special.clear();
  cf.multi_corners.clear();
  for (int k : pf.special) cf.special.push_back(child_corner(k, 0)), cf.special.push_back(child_corner(nav.next(k), 3));
  for (int k : pf.multi_corners) cf.multi_corners.push_back(child_corner(k, 0));
  for (int k : pf.special)
    if ((pf.edge_tag[fe[k]] & kSeam) && p.edge_n_faces[fe[k]] == 2)
      cf.multi_corners.push_back(child_corner(k, 1)), cf.multi_corners.push_back(child_corner(nav.next(k), 3));
  for (int k : pf.special)
    if (pf.edge_tag[fe[k]] & kSeam) {
      const auto sd = static_cast<std::uint8_t>(side_of(fv, fe, ev, k));
      cs[child_corner(k, 1)] = sd;
      cs[child_corner(nav.next(k), 3)] = sd;
    }
  // Edge tags: face edges continuous, edge halves inherit.
  cf.edge_tag.resize(c.n_edges());
  std::memset(cf.edge_tag.data(), 0, size_t(nFV));
  for (int e = 0; e < nE; ++e) cf.edge_tag[nFV + 2 * e] = cf.edge_tag[nFV + 2 * e + 1] = pf.edge_tag[e];
  // Value tags (vertex values inherit) and crease spans.
  cf.value_tag.resize(nvals);
  std::memcpy(cf.value_tag.data(), pf.value_tag.data(), size_t(poff[nV]));
  std::memset(cf.value_tag.data() + poff[nV], 0, size_t(nvals - poff[nV]));
  if (smooth) {
    cf.span_start.assign(nvals, -1);
    cf.span_end.assign(nvals, -1);
    for (int i = 0; i < poff[nV]; ++i)
      if ((pf.value_tag[i] & kMismatch) && !is_inf_sharp_tag(pf.value_tag[i])) {
        cf.span_start[i] = child_corner(pf.span_start[i], 0);
        cf.span_end[i] = child_corner(pf.span_end[i], 0);
      }
  } else {
    cf.span_start.clear();
    cf.span_end.clear();
  }
  const std::uint8_t split = smooth ? (kMismatch | kCrease) : kMismatch;
  for (int k : pf.special) {
    const int e = fe[k];
    const int i = off[VE + e] + ((pf.edge_tag[e] & kSeam) ? side_of(fv, fe, ev, k) : 0);
    cf.value_tag[i] = split;
    if (!smooth) continue;
    cf.span_start[i] = child_corner(nav.next(k), 3);
    cf.span_end[i] = child_corner(k, 1);
  }
  // Interior edges of the level-0 vertices' spans: the child halves at the vertex.
  const int nint = static_cast<int>(pf.interior_offset.size()) - 1;
  cf.interior_offset = pf.interior_offset;
  cf.interior_edges.resize(pf.interior_edges.size());
  for (int v = 0; v < nV && poff[v] < nint; ++v)
    for (int i = pf.interior_offset[poff[v]]; i < pf.interior_offset[poff[v + 1]]; ++i) {
      const int e = pf.interior_edges[i];
      cf.interior_edges[i] = nFV + 2 * e + (ev[2 * e] != v);
    }
  if (!smooth || !p.has_sharpness() || pf.interior_edges.empty()) return;
  // Semi-sharp values that became creases (FVarRefinement::reclassifySemisharpValues).
  std::vector<std::uint8_t> pflag, cflag;
  vertex_flags(p, pflag);
  vertex_flags(c, cflag);
  for (int v = 0; v < nV && poff[v] < nint; ++v) {
    if (!(pf.value_tag[poff[v]] & kMismatch) || !(pflag[v] & (kVSemiSharp | kVSemiEdges)) ||
        (cflag[v] & (kVSemiSharp | kVInfSharp)))
      continue;
    std::uint8_t* t = cf.value_tag.data() + off[v];
    const int n = off[v + 1] - off[v];
    if (!(cflag[v] & kVSemiEdges)) {
      for (int s = 0; s < n; ++s)
        if (t[s] & kSemiSharp) t[s] = kMismatch | kCrease;
      continue;
    }
    for (int s = 0; s < n; ++s) {
      if (!(t[s] & kSemiSharp) || (t[s] & kDepSharp)) continue;
      bool still = false;
      for (int i = cf.interior_offset[off[v] + s]; i < cf.interior_offset[off[v] + s + 1] && !still; ++i)
        still = is_semi_sharp(c.edge_sharp(cf.interior_edges[i]));
      if (!still) t[s] = kMismatch | kCrease;
    }
    if (n == 2 && m.dependent) {
      if ((t[0] & kDepSharp) && !(t[1] & kSemiSharp)) t[0] &= ~kDepSharp;
      else if ((t[1] & kDepSharp) && !(t[0] & kSemiSharp)) t[1] &= ~kDepSharp;
    }
  }
}

// Child values of the parent's edges (PrimvarRefiner::interpFVarFromEdges) and, in the smooth
// modes, the sums the vertex rules need (refine_fvar_vertices); the face values (dst) must be done. Matching vertices and edges take the
// position masks; their neighbours' values are gathered by scattering faces and edges into
// per-vertex and per-edge sums, as refine_points does. An edge's end values are its vertices'
// only value where they have one; at vertices with several, they are read from a face corner.
void refine_fvar_edges(const Level& p, const FVarLevel& pf, const SchemeOptions& options, const Level& c,
                                FVarLevel& cf, const CornerNav& nav, const ModeFlags& m, FVarScratch& S) {
  const int D = pf.dim;
  const int nV = p.n_vertices, nF = p.n_faces(), nE = p.n_edges();
  const int nFV = static_cast<int>(p.face_verts.size());
  const int VF = nV, VE = nV + nF;
  const int* fv = p.face_verts.data();
  const int* fe = p.face_edges.data();
  const int* ev = p.edge_verts.data();
  const int* poff = pf.value_offset.data();
  const int* coff = cf.value_offset.data();
  const double* src = pf.values.data();
  double* dst = cf.values.data();
  const std::uint8_t* multi = S.multi.data();
  auto pval = [&](int k) { return src + size_t(poff[fv[k]] + pf.corner_sibling[k]) * D; };
  auto face_value = [&](int k) { return dst + size_t(coff[VF + nav.face(k)]) * D; };
  const bool sharp = p.has_sharpness();
  const bool tri_rule = options.triangle_subdivision == TriangleSubdivision::Smooth && !p.all_quads();

  // Smooth modes gather in place, as refine_points does: the sums of a vertex's faces and edge ends
  // in its (first) child value, the sums of an edge's faces in its (first) child value; every slot
  // that is not a matched vertex or a continuous edge is overwritten afterwards.
  auto vslot = [&](int v) { return dst + size_t(coff[v]) * D; };
  auto eslot = [&](int e) { return dst + size_t(coff[VE + e]) * D; };
  if (!m.linear) {
    std::fill(dst, dst + size_t(coff[nV]) * D, 0.0);
    std::fill(dst + size_t(coff[VE]) * D, dst + size_t(cf.n_values()) * D, 0.0);
    for (int k = 0; k < nFV; ++k) {
      const double* F = face_value(k);
      double* ea = eslot(fe[k]);
      double* va = vslot(fv[k]);
      for (int d = 0; d < D; ++d) ea[d] += F[d], va[d] += F[d];
    }
    if (sharp) {
      S.sharp_acc.assign(2 * size_t(nV) * D, 0.0);
      S.sharp_count.assign(3 * size_t(nV), 0);
      S.transition_sum.assign(nV, 0.0f);
    }
    if (tri_rule) {
      S.edge_triangles.assign(nE, 0);
      for (int f = 0; f < nF; ++f)
        if (p.face_size(f) == 3)
          for (int i = p.face_begin(f); i < p.face_begin(f) + 3; ++i) ++S.edge_triangles[fe[i]];
    }
  }
  // One continuous edge e from x (value vx) to y (value vy): its child value and, smooth, the
  // ends' contributions to the vertex masks.
  auto continuous_edge = [&](int e, int x, const double* vx, int y, const double* vy) {
    double* q = dst + size_t(coff[VE + e]) * D;
    if (m.linear) {
      for (int d = 0; d < D; ++d) q[d] = 0.5 * (vx[d] + vy[d]);
      return;
    }
    double* ax = vslot(x);
    double* ay = vslot(y);
    for (int d = 0; d < D; ++d) ax[d] += vy[d], ay[d] += vx[d];
    const Sharpness s = sharp ? p.edge_sharp(e) : 0.0f;
    double FS[4];
    std::copy_n(q, D, FS);  // the face sums gathered in place
    const int nf = p.edge_n_faces[e];
    if (s > 0.0f) {
      for (int end = 0; end < 2; ++end) {
        const int v = end ? y : x;
        const double* o = end ? vx : vy;
        const Sharpness chs = c.edge_sharp(nFV + 2 * e + (ev[2 * e] != v));
        ++S.sharp_count[3 * size_t(v)];
        for (int d = 0; d < D; ++d) S.sharp_acc[2 * size_t(v) * D + d] += o[d];
        if (chs > 0.0f) {
          ++S.sharp_count[3 * size_t(v) + 1];
          for (int d = 0; d < D; ++d) S.sharp_acc[(2 * size_t(v) + 1) * D + d] += o[d];
        } else {
          ++S.sharp_count[3 * size_t(v) + 2];
          S.transition_sum[v] += s;
        }
      }
    }
    if (s <= 0.0f && nf == 2 && !tri_rule) {
      for (int d = 0; d < D; ++d) q[d] = 0.25 * (vx[d] + vy[d] + FS[d]);
      return;
    }
    if (s > 0.0f && c.edge_sharp(nFV + 2 * e) > 0.0f && c.edge_sharp(nFV + 2 * e + 1) > 0.0f) {
      for (int d = 0; d < D; ++d) q[d] = 0.5 * (vx[d] + vy[d]);
      return;
    }
    double vw = 0.25, fw = nf == 2 ? 0.25 : 0.5 / nf;
    if (tri_rule && nf == 2 && S.edge_triangles[e] > 0) {
      const double kTri = 0.470;  // Sdc CATMARK_SMOOTH_TRI_EDGE_WEIGHT
      const double f0 = kTri, f1 = S.edge_triangles[e] == 2 ? kTri : 0.25;
      fw = 0.5 * (f0 + f1);
      vw = 0.5 * (1.0 - 2.0 * fw);
    }
    if (s > 0.0f) {
      const double pw = s, cw = 1.0 - pw;
      vw = pw * 0.5 + cw * vw;
      fw *= cw;
    }
    for (int d = 0; d < D; ++d) q[d] = vw * (vx[d] + vy[d]) + fw * FS[d];
  };
  if (m.linear) {  // the common case, inline: midpoints of the ends' only values
    for (int e = 0; e < nE; ++e) {
      const int x = ev[2 * e], y = ev[2 * e + 1];
      if (pf.edge_tag[e] || multi[x] || multi[y]) continue;
      const double *a = src + size_t(poff[x]) * D, *b = src + size_t(poff[y]) * D;
      double* q = dst + size_t(coff[VE + e]) * D;
      for (int d = 0; d < D; ++d) q[d] = 0.5 * (a[d] + b[d]);
    }
  } else {
    for (int e = 0; e < nE; ++e) {
      const int x = ev[2 * e], y = ev[2 * e + 1];
      if (pf.edge_tag[e] || multi[x] || multi[y]) continue;
      continuous_edge(e, x, src + size_t(poff[x]) * D, y, src + size_t(poff[y]) * D);
    }
  }
  // Continuous edges at vertices with several values, from the corners there: corner j's
  // leading edge, seen from the face on side 0 (or the only face), once.
  auto from_corner = [&](int j) {
    const int jn = nav.next(j), e = fe[j];
    if (pf.edge_tag[e] || (side_of(fv, fe, ev, j) && p.edge_n_faces[e] == 2)) return;
    continuous_edge(e, fv[j], pval(j), fv[jn], pval(jn));
  };
  for (int k : pf.multi_corners) {
    from_corner(k);                                    // the edge leaving the vertex
    const int kp = nav.prev(k);
    if (!multi[fv[kp]]) from_corner(kp);               // the edge arriving (else its start has it)
  }
  // Seams and linear boundaries: each value the midpoint of its face's edge.
  for (int k : pf.special) {
    const int e = fe[k];
    double* q = dst + size_t(coff[VE + e] + ((pf.edge_tag[e] & kSeam) ? side_of(fv, fe, ev, k) : 0)) * D;
    const double *a = pval(k), *b = pval(nav.next(k));
    for (int d = 0; d < D; ++d) q[d] = 0.5 * (a[d] + b[d]);
  }

}

// Child values of the parent's vertices (PrimvarRefiner::interpFVarFromVerts): matched vertices
// by the position rules on the sums gathered in place (refine_fvar_edges), mismatched ones value
// by value (corner kept; crease 3/4 + 1/8 + 1/8 along its span; semi-sharp blended).
void refine_fvar_vertices(const Level& p, const FVarLevel& pf, const Level& c, FVarLevel& cf, const CornerNav& nav,
                          const ModeFlags& m, const FVarScratch& S) {
  const int D = pf.dim;
  const int nV = p.n_vertices;
  const int* fv = p.face_verts.data();
  const int* poff = pf.value_offset.data();
  const int* coff = cf.value_offset.data();
  const double* src = pf.values.data();
  double* dst = cf.values.data();
  const bool sharp = p.has_sharpness();
  auto pval = [&](int k) { return src + size_t(poff[fv[k]] + pf.corner_sibling[k]) * D; };
  auto matched = [&](int v) { return (pf.value_tag[poff[v]] & kMismatch) == 0; };
  for (int v = 0; v < nV; ++v) {
    const double* P = src + size_t(poff[v]) * D;
    double* Q = dst + size_t(coff[v]) * D;
    if (matched(v)) {
      if (m.linear) {
        std::copy_n(P, D, Q);
        continue;
      }
      const double n = p.vertex_n_edges[v];
      const double* A = Q;  // gathered in place
      auto smooth = [&](double* out) {
        for (int d = 0; d < D; ++d) out[d] = ((n - 2.0) / n) * P[d] + (1.0 / (n * n)) * A[d];
      };
      if (!sharp) {
        smooth(Q);
        continue;
      }
      const int* cnt = S.sharp_count.data() + 3 * size_t(v);
      const Sharpness vs = p.vertex_sharp(v);
      const VertexRule pr = vertex_rule(vs, cnt[0]);
      if (pr == VertexRule::Smooth || pr == VertexRule::Dart) {
        smooth(Q);
        continue;
      }
      double pp[4], cp[4];
      const double* ps = S.sharp_acc.data() + 2 * size_t(v) * D;
      for (int d = 0; d < D; ++d) pp[d] = pr == VertexRule::Crease ? 0.75 * P[d] + 0.125 * ps[d] : P[d];
      const VertexRule cr = vertex_rule(c.vertex_sharp(v), cnt[1]);
      if (cr == pr) {
        std::copy_n(pp, D, Q);
        continue;
      }
      if (cr == VertexRule::Smooth || cr == VertexRule::Dart) smooth(cp);
      else
        for (int d = 0; d < D; ++d) cp[d] = cr == VertexRule::Crease ? 0.75 * P[d] + 0.125 * ps[D + d] : P[d];
      const double pw = fractional_weight(cnt[2], S.transition_sum[v], vs, c.vertex_sharp(v)), cw = 1.0 - pw;
      for (int d = 0; d < D; ++d) Q[d] = pw * pp[d] + cw * cp[d];
      continue;
    }
    // Mismatched: each value by its own tag (corner, crease, semi-sharp crease).
    const int n = poff[v + 1] - poff[v];
    for (int s = 0; s < n; ++s) {
      const int pv = poff[v] + s, cv = coff[v] + s;
      const double* Ps = src + size_t(pv) * D;
      double* Qs = dst + size_t(cv) * D;
      if (m.linear || is_corner_tag(cf.value_tag[cv])) {
        std::copy_n(Ps, D, Qs);
        continue;
      }
      const double* e0 = pval(nav.next(pf.span_start[pv]));
      const double* e1 = pval(nav.prev(pf.span_end[pv]));
      double vw = 0.75, ew = 0.125;
      if (pf.value_tag[pv] & kSemiSharp) {
        const int w = (pf.value_tag[pv] & kDepSharp) ? poff[v] + (1 - s) : pv;
        const int b = pf.interior_offset[w], len = pf.interior_offset[w + 1] - b;
        const double corner = span_fractional_weight(p.vertex_sharp(v), c.vertex_sharp(v),
                                                     pf.interior_edges.data() + b, cf.interior_edges.data() + b, len, p, c);
        const double crease = 1.0 - corner;
        vw = crease * 0.75 + corner;
        ew = crease * 0.125;
      }
      for (int d = 0; d < D; ++d) Qs[d] = ew * e0[d] + ew * e1[d] + vw * Ps[d];
    }
  }
}

}  // namespace

void refine_fvar(const Level& p, const FVarLevel& pf, const SchemeOptions& options, const Level& c, FVarLevel& cf,
                 FVarScratch& S) {
  const CornerNav nav(p);
  refine_fvar_topology(p, pf, c, cf, nav, S);
  const ModeFlags m(pf.mode, BoundaryInterpolation::EdgeOnly);
  const int D = pf.dim;
  const int nV = p.n_vertices, nF = p.n_faces();
  const int* fv = p.face_verts.data();
  const int* poff = pf.value_offset.data();
  const int* coff = cf.value_offset.data();
  const double* src = pf.values.data();
  cf.values.resize(size_t(cf.n_values()) * D);
  double* dst = cf.values.data();
  // Face values: the average of the corners'.
  const std::uint8_t* sib = pf.corner_sibling.data();
  if (p.all_quads()) {
    for (int f = 0; f < nF; ++f) {
      const int b = 4 * f;
      const double* a0 = src + size_t(poff[fv[b]] + sib[b]) * D;
      const double* a1 = src + size_t(poff[fv[b + 1]] + sib[b + 1]) * D;
      const double* a2 = src + size_t(poff[fv[b + 2]] + sib[b + 2]) * D;
      const double* a3 = src + size_t(poff[fv[b + 3]] + sib[b + 3]) * D;
      double* q = dst + size_t(coff[nV + f]) * D;
      for (int d = 0; d < D; ++d) q[d] = 0.25 * (a0[d] + a1[d] + a2[d] + a3[d]);
    }
  } else {
    for (int f = 0; f < nF; ++f) {
      const int b = p.face_begin(f), n = p.face_size(f);
      double* q = dst + size_t(coff[nV + f]) * D;
      const double w = 1.0 / n;
      for (int d = 0; d < D; ++d) q[d] = 0.0;
      for (int i = 0; i < n; ++i) {
        const double* a = src + size_t(poff[fv[b + i]] + sib[b + i]) * D;
        for (int d = 0; d < D; ++d) q[d] += w * a[d];
      }
    }
  }
  refine_fvar_edges(p, pf, options, c, cf, nav, m, S);
  refine_fvar_vertices(p, pf, c, cf, nav, m, S);
}

}  // namespace subdiv
