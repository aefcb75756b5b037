//! \file
//! fvar_common: what the level-0 analysis (fvar_base.cpp) and the refinement (fvar_refine.cpp) of
//! face-varying channels share: Far's value and edge tag bits, the interpolation mode's flags, corner
//! navigation in faces and Far's vertex tags (internal to subdiv/refine).
#pragma once

#include "subdiv/refine/topology.h"

#include <cstdint>
#include <vector>

namespace subdiv::internal {

// Value tags (Vtr::FVarLevel::ValueTag): a mismatched value without kCrease is a corner.
constexpr std::uint8_t kMismatch = 1, kCrease = 2, kSemiSharp = 4, kDepSharp = 8;
// Edge tags (Vtr::FVarLevel::ETag).
constexpr std::uint8_t kSeam = 1, kLinear = 2;

inline bool is_corner_tag(std::uint8_t t) { return !(t & kCrease); }
inline bool is_inf_sharp_tag(std::uint8_t t) { return !(t & (kCrease | kSemiSharp)); }

struct ModeFlags {
  bool linear, linear_boundaries, dependent, smooth_corners_sharp, corners_sharp, sharpen_both, sharpen_darts;
  ModeFlags(FVarInterpolation m, BoundaryInterpolation b) {
    linear = m == FVarInterpolation::All;
    linear_boundaries = linear || m == FVarInterpolation::Boundaries;
    dependent = m == FVarInterpolation::CornersPlus1 || m == FVarInterpolation::CornersPlus2;
    corners_sharp = m != FVarInterpolation::None;
    smooth_corners_sharp = b != BoundaryInterpolation::EdgeAndCorner && corners_sharp;
    sharpen_both = m == FVarInterpolation::CornersPlus2;
    sharpen_darts = sharpen_both || linear_boundaries;
  }
};

// Corner navigation within faces (level 0 may hold any polygons; refined levels hold quads).
struct CornerNav {
  const Level& L;
  std::vector<int> face_of;
  explicit CornerNav(const Level& level) : L(level) {
    if (L.all_quads()) return;
    face_of.resize(L.face_verts.size());
    for (int f = 0; f < L.n_faces(); ++f)
      for (int i = L.face_begin(f), e = i + L.face_size(f); i < e; ++i) face_of[i] = f;
  }
  int face(int k) const { return face_of.empty() ? k >> 2 : face_of[k]; }
  int next(int k) const {
    if (face_of.empty()) return (k & ~3) | ((k + 1) & 3);
    const int f = face_of[k];
    return k + 1 < L.face_begin(f) + L.face_size(f) ? k + 1 : L.face_begin(f);
  }
  int prev(int k) const {
    if (face_of.empty()) return (k & ~3) | ((k + 3) & 3);
    const int f = face_of[k];
    return k > L.face_begin(f) ? k - 1 : L.face_begin(f) + L.face_size(f) - 1;
  }
  bool quad(int k) const { return L.face_size(face(k)) == 4; }
  int local(int k) const { return k - L.face_begin(face(k)); }
};

// Far's Level::VTag bits we need, per vertex of a level: boundary, inf-sharp, semi-sharp
// (the vertex), semi-sharp edges.
constexpr std::uint8_t kVBoundary = 1, kVInfSharp = 2, kVSemiSharp = 4, kVSemiEdges = 8;
inline void vertex_flags(const Level& L, std::vector<std::uint8_t>& out) {
  out.assign(L.n_vertices, 0);
  for (int v = 0; v < L.n_vertices; ++v) {
    const Sharpness s = L.vertex_sharp(v);
    out[v] = static_cast<std::uint8_t>((L.vertex_n_faces[v] < L.vertex_n_edges[v] ? kVBoundary : 0) |
                                       (is_infinite(s) ? kVInfSharp : 0) | (is_semi_sharp(s) ? kVSemiSharp : 0));
  }
  if (!L.edge_sharpness.empty())
    for (int e = 0; e < L.n_edges(); ++e)
      if (is_semi_sharp(L.edge_sharpness[e])) out[L.edge_verts[2 * e]] |= kVSemiEdges, out[L.edge_verts[2 * e + 1]] |= kVSemiEdges;
}

}  // namespace subdiv::internal
