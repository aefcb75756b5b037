// Level 0 of a face-varying channel (fvar_refine.h, fvar_base_level): the rules of OpenSubdiv's
// Vtr::FVarLevel::completeTopologyFromFaceValues (seams, mismatched vertices, value tags and crease
// spans), our implementation on the CSR Level with vertex rings walked through the edges' corners.
#include "subdiv/refine/fvar_refine.h"
#include "subdiv/refine/internal/fvar_common.h"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace subdiv {
using namespace internal;
namespace {

// A vertex's faces in Far's rotation: face i+1 lies across face i's trailing edge; ring edge i
// is face i's leading edge (from the vertex to the next corner), plus, at a boundary, the last
// face's trailing edge. A boundary ring starts at the face whose leading edge is the boundary,
// an interior one at the vertex's first corner (in face order, as Far's vertex-face lists).
struct Ring {
  std::vector<int> corners, edges;
  bool boundary = false;
};

struct BaseBuilder {
  const Level& L;
  CornerNav nav;
  std::vector<int> edge_corners;  // 2 per edge (-1 when absent)
  std::vector<int> first_corner;  // per vertex: its first corner in face order
  std::vector<int> boundary_corner;  // per vertex: the corner whose leading edge is a boundary, or -1

  explicit BaseBuilder(const Level& level) : L(level), nav(level) {
    edge_corners.assign(2 * size_t(L.n_edges()), -1);
    first_corner.assign(L.n_vertices, -1);
    boundary_corner.assign(L.n_vertices, -1);
    for (int k = 0; k < static_cast<int>(L.face_verts.size()); ++k) {
      const int e = L.face_edges[k];
      edge_corners[2 * e + (edge_corners[2 * e] >= 0)] = k;
      if (first_corner[L.face_verts[k]] < 0) first_corner[L.face_verts[k]] = k;
    }
    for (int k = 0; k < static_cast<int>(L.face_verts.size()); ++k)
      if (L.edge_n_faces[L.face_edges[k]] == 1) boundary_corner[L.face_verts[k]] = k;
  }
  // The corner at the same vertex across corner k's trailing edge, or -1 at a boundary.
  int across_trailing(int k) const {
    const int p = nav.prev(k), e = L.face_edges[p];
    const int a = edge_corners[2 * e], b = edge_corners[2 * e + 1];
    return a == p ? b : a;
  }
  void ring(int v, Ring& r) const {
    r.corners.clear(), r.edges.clear();
    r.boundary = boundary_corner[v] >= 0;
    const int start = r.boundary ? boundary_corner[v] : first_corner[v];
    if (start < 0) return;
    int k = start;
    do {
      r.corners.push_back(k);
      r.edges.push_back(L.face_edges[k]);
      const int n = across_trailing(k);
      if (n < 0) {
        r.edges.push_back(L.face_edges[nav.prev(k)]);
        break;
      }
      k = n;
    } while (k != start && r.corners.size() <= L.face_verts.size());
  }
};

// Far's ValueSpan: the faces (ring positions) of one value and what interrupts them.
struct Span {
  int size = 0, start = 0, disjoint = 0, semi = 0;
};

void gather_spans(const Level& L, const Ring& r, const std::vector<int>& sib, int n_values,
                  const LevelArray<std::uint8_t>& edge_tag, std::vector<Span>& spans) {
  spans.assign(n_values, Span{});
  const int nf = static_cast<int>(r.corners.size());
  auto inf = [&](int e) { return is_infinite(L.edge_sharp(e)); };
  auto semi = [&](int e) { return is_semi_sharp(L.edge_sharp(e)); };
  if (n_values == 1) {
    for (size_t i = 0; i < r.edges.size(); ++i) {
      const int e = r.edges[i];
      if (edge_tag[e] & kSeam) {
        if (spans[0].size) {
          spans[0].disjoint = 1;
          break;
        }
        spans[0].size = nf, spans[0].start = static_cast<int>(i);
      } else if (inf(e)) {
        spans[0].disjoint = 1;
        break;
      } else if (semi(e)) {
        ++spans[0].semi;
      }
    }
    return;
  }
  spans[0].size = 1, spans[0].start = 0;
  const bool wraps = !r.boundary && sib[nf - 1] == 0;
  if (wraps) {
    const int e = r.edges[0];
    if (edge_tag[e] & kSeam) spans[0].disjoint = 1;
    else if (inf(e)) spans[0].disjoint = 1;
    else if (semi(e)) ++spans[0].semi;
  }
  for (int i = 1; i < nf; ++i) {
    Span& s = spans[sib[i]];
    const int e = r.edges[i];
    if (sib[i] == sib[i - 1]) {
      if (edge_tag[e] & kSeam) ++s.disjoint;
      else if (inf(e)) s.disjoint = 1;  // Far assigns (not adds) here
      else if (semi(e)) ++s.semi;
    } else {
      if (s.size > 0) ++s.disjoint;
      s.start = i;
    }
    ++s.size;
  }
  if (wraps) --spans[0].disjoint;
}


}  // namespace

FVarLevel fvar_base_level(const Level& L, BoundaryInterpolation boundary, FVarInterpolation mode,
                          const std::vector<int>& corners, const std::vector<double>& values, int dim) {
  FVarLevel F;
  fvar_base_level(L, boundary, mode, corners, values, dim, F);
  return F;
}

void fvar_base_level(const Level& L, BoundaryInterpolation boundary, FVarInterpolation mode,
                     const std::vector<int>& corners, const std::vector<double>& values, int dim, FVarLevel& F) {
  if (dim < 1 || dim > 4) throw std::runtime_error("refine: face-varying data of dimension " + std::to_string(dim) +
                                                    " (1 to 4 supported)");
  const ModeFlags m(mode, boundary);
  BaseBuilder B(L);
  const int nV = L.n_vertices;
  F.special.clear();
  F.multi_corners.clear();
  F.interior_edges.clear();
  F.mode = mode;
  F.dim = dim;
  F.edge_tag.assign(L.n_edges(), 0);
  F.corner_sibling.assign(L.face_verts.size(), 0);
  std::vector<char> mismatch(nV, 0);
  std::vector<int> count(nV, 1);
  Ring r;
  // Pass 1.
  std::vector<std::vector<int>> uniq(nV);
  for (int v = 0; v < nV; ++v) {
    B.ring(v, r);
    const int nf = static_cast<int>(r.corners.size());
    if (nf == 0) {
      uniq[v].push_back(-1);
      continue;
    }
    for (int i = r.boundary ? 1 : 0; i < nf; ++i) {
      const int prev = i ? i - 1 : nf - 1;
      if (corners[r.corners[i]] != corners[r.corners[prev]]) {
        const int e = r.edges[i];
        mismatch[L.edge_verts[2 * e]] = mismatch[L.edge_verts[2 * e + 1]] = 1;
        F.edge_tag[e] = static_cast<std::uint8_t>(kSeam | (m.linear_boundaries ? kLinear : 0));
      }
    }
    if (r.boundary && !mismatch[v]) {
      if (m.linear_boundaries) {
        mismatch[v] = 1;
        F.edge_tag[r.edges.front()] |= kLinear;
        F.edge_tag[r.edges.back()] |= kLinear;
      } else if (nf == 1 && m.smooth_corners_sharp) {
        mismatch[v] = 1;
      }
    }
    for (int i = 0; i < nf; ++i) {
      const int val = corners[r.corners[i]];
      auto it = std::find(uniq[v].begin(), uniq[v].end(), val);
      F.corner_sibling[r.corners[i]] = static_cast<std::uint8_t>(it - uniq[v].begin());
      if (it == uniq[v].end()) uniq[v].push_back(val);
    }
    count[v] = static_cast<int>(uniq[v].size());
    if (count[v] > 255)
      throw std::runtime_error("refine: vertex " + std::to_string(v) + " has " + std::to_string(count[v]) +
                               " different face-varying values around it (at most 255 are supported)");
  }
  F.value_offset.assign(nV + 1, 0);
  for (int v = 0; v < nV; ++v) F.value_offset[v + 1] = F.value_offset[v] + count[v];
  const int nvals = F.value_offset[nV];
  F.values.assign(size_t(nvals) * dim, 0.0);
  for (int v = 0; v < nV; ++v)
    for (int s = 0; s < count[v]; ++s)
      if (uniq[v][s] >= 0)
        std::copy_n(values.begin() + size_t(uniq[v][s]) * dim, dim, F.values.begin() + size_t(F.value_offset[v] + s) * dim);
  F.value_tag.assign(nvals, 0);
  F.span_start.assign(nvals, -1);
  F.span_end.assign(nvals, -1);
  F.interior_offset.assign(nvals + 1, 0);
  std::vector<std::vector<int>> interior(nvals);

  // Pass 2: tags of the mismatched vertices' values.
  std::vector<std::uint8_t> vf;
  vertex_flags(L, vf);
  std::vector<Span> spans;
  std::vector<int> sib;
  for (int v = 0; v < nV; ++v) {
    if (!mismatch[v]) continue;
    const int off = F.value_offset[v], nval = count[v];
    for (int s = 0; s < nval; ++s) F.value_tag[off + s] = kMismatch;
    const bool all_sharp = m.linear_boundaries || (vf[v] & kVInfSharp) || (m.dependent && nval > 2) ||
                           (m.sharpen_darts && nval == 1 && !(vf[v] & kVBoundary));
    if (all_sharp) continue;
    B.ring(v, r);
    const int nf = static_cast<int>(r.corners.size());
    sib.resize(nf);
    for (int i = 0; i < nf; ++i) sib[i] = F.corner_sibling[r.corners[i]];
    gather_spans(L, r, sib, nval, F.edge_tag, spans);
    bool sharp = false, dep = false;
    if (m.dependent && nval == 2) {
      sharp = spans[0].disjoint || spans[1].disjoint;
      if (m.sharpen_both) sharp = sharp || spans[0].size == 1 || spans[1].size == 1;
      dep = spans[0].semi != spans[1].semi;
    }
    if (sharp) continue;
    for (int s = 0; s < nval; ++s) {
      const Span& sp = spans[s];
      if (sp.disjoint || (sp.size == 1 && m.corners_sharp)) continue;
      std::uint8_t t = kMismatch;
      if (sp.semi > 0 || (vf[v] & kVSemiSharp)) t |= kSemiSharp;
      else if (dep) t |= kSemiSharp | kDepSharp;
      else t |= kCrease;
      F.value_tag[off + s] = t;
      F.span_start[off + s] = r.corners[sp.start % nf];
      F.span_end[off + s] = r.corners[(sp.start + sp.size - 1) % nf];
      for (int i = 1; i < sp.size; ++i) interior[off + s].push_back(r.edges[(sp.start + i) % nf]);
    }
  }
  for (int k = 0; k < static_cast<int>(L.face_verts.size()); ++k) {
    if (F.edge_tag[L.face_edges[k]]) F.special.push_back(k);
    if (count[L.face_verts[k]] > 1) F.multi_corners.push_back(k);
  }
  for (int i = 0; i < nvals; ++i) F.interior_offset[i + 1] = F.interior_offset[i] + static_cast<int>(interior[i].size());
  F.interior_edges.reserve(F.interior_offset[nvals]);
  for (const auto& e : interior) F.interior_edges.insert(F.interior_edges.end(), e.begin(), e.end());
}

}  // namespace subdiv
