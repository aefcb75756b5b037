//! \file
//! fvar_refine: uniform refinement of face-varying data (texture coordinates) with seams, exactly
//! as OpenSubdiv Far refines a face-varying channel (Vtr::FVarLevel / Vtr::FVarRefinement for
//! the topology of the values, Far::PrimvarRefiner::InterpolateFaceVarying for the values), for
//! every Sdc::Options::FVarLinearInterpolation mode, on the CSR Level of topology.h.
//!
//! Model (Far's): each vertex has one or more values ("siblings": the distinct value indices of
//! the face corners around it). An edge whose two faces disagree on the value at either end is a
//! seam ("mismatched"); a vertex at a seam, or at a boundary the mode makes linear, does not
//! match the vertex topology. Matching vertices and edges take the vertex (position) masks,
//! applied to the values; at mismatched ones each value is a corner (kept), a crease (the crease
//! rule along the seam: 3/4 itself + 1/8 each end), or semi-sharp (a corner blended into a
//! crease as the mesh's semi-sharp features around it decay). Which is which follows the mode:
//! NONE smooth everywhere, CORNERS_ONLY sharp corners, CORNERS_PLUS1 also junctions of 3 or more
//! regions, CORNERS_PLUS2 also darts and concave corners, BOUNDARIES linear along boundaries and
//! seams, ALL linear everywhere (bilinear).
//!
//! Conventions: values of level K+1 are numbered as Far numbers them (child values of parent
//! vertices, then of faces, then of edges, each vertex's siblings together); the face corners
//! follow Level::face_verts. Manifold levels only (what level_from_mesh builds).
#pragma once

#include "subdiv/refine/refine_level.h"
#include "subdiv/refine/topology.h"

#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace subdiv {

//! std::allocator that default-initialises (leaves scalars uninitialised) on resize: the large
//! per-level arrays below are written in full by the refinement, so zero-filling them first would
//! only cost a pass over memory.
template <class T>
struct DefaultInitAllocator : std::allocator<T> {
  using std::allocator<T>::allocator;
  template <class U>
  struct rebind {
    using other = DefaultInitAllocator<U>;
  };
  template <class U>
  void construct(U* p) noexcept {
    ::new (static_cast<void*>(p)) U;
  }
  template <class U, class... A>
  void construct(U* p, A&&... a) {
    ::new (static_cast<void*>(p)) U(std::forward<A>(a)...);
  }
};
template <class T>
using LevelArray = std::vector<T, DefaultInitAllocator<T>>;

//! \brief One face-varying channel at one level, in Far's form.
struct FVarLevel {
  FVarInterpolation mode = FVarInterpolation::All;
  int dim = 2;
  LevelArray<int> value_offset;              //!< n_vertices + 1: values of v are [value_offset[v], value_offset[v+1])
  LevelArray<std::uint8_t> corner_sibling;   //!< per face corner: which value of its vertex
  LevelArray<std::uint8_t> value_tag;        //!< per value: internal tag bits (fvar_refine.cpp)
  std::vector<int> span_start, span_end;     //!< per value with crease ends: first and last corner of its faces
  LevelArray<std::uint8_t> edge_tag;         //!< per edge: seam / linear bits
  LevelArray<double> values;                 //!< dim per value
  //! Level-0 vertices' values (their indices are the same at every level): the span's interior
  //! edges at this level (for semi-sharp creases), CSR over those values.
  std::vector<int> interior_offset, interior_edges;
  //! Face corners whose leading edge is a seam or linear boundary, and face corners at vertices
  //! with more than one value (both sparse: where the channel is not simply per vertex).
  std::vector<int> special, multi_corners;

  int n_values() const { return value_offset.empty() ? 0 : value_offset.back(); }
  //! \brief The value index of face corner k (k indexes Level::face_verts).
  int corner_value(const Level& level, int k) const { return value_offset[level.face_verts[k]] + corner_sibling[k]; }
};

//! \brief Level 0 of a face-varying channel: the seams, value tags and crease spans that Far's
//! FVarLevel::completeTopologyFromFaceValues finds.
//! \param level     level_from_mesh() of the mesh (its sharpness tags are read).
//! \param boundary  the mesh's boundary interpolation (EdgeAndCorner makes corners sharp already).
//! \param corners   value index per face corner (parallel to level.face_verts).
//! \param values    dim numbers per value; \param dim components (1..4).
//! \pre every corners[k] indexes a value; the level is manifold.
//! \throw std::runtime_error when dim is not 1..4 or a vertex has more than 255 distinct values around it.
FVarLevel fvar_base_level(const Level& level, BoundaryInterpolation boundary, FVarInterpolation mode,
                          const std::vector<int>& corners, const std::vector<double>& values, int dim);
//! \brief fvar_base_level into `out`, reusing its memory.
void fvar_base_level(const Level& level, BoundaryInterpolation boundary, FVarInterpolation mode,
                     const std::vector<int>& corners, const std::vector<double>& values, int dim, FVarLevel& out);

//! Working memory of refine_fvar (reused between calls).
struct FVarScratch {
  std::vector<std::uint8_t> multi;      // per parent vertex: more than one value
  std::vector<double> sharp_acc;        // per parent vertex: sharp-edge end sums (2 * dim each)
  std::vector<int> sharp_count;         // per parent vertex: parent-sharp, child-sharp, transitions
  std::vector<float> transition_sum;    // per parent vertex
  std::vector<std::uint8_t> edge_triangles;
};

//! \brief One refinement step of a face-varying channel: the child's value topology (Far's
//! FVarRefinement) and values (PrimvarRefiner::InterpolateFaceVarying).
//! \pre child = refine_topology(parent, options) (connectivity and tags); `cf` is not `pf`.
void refine_fvar(const Level& parent, const FVarLevel& pf, const SchemeOptions& options, const Level& child,
                 FVarLevel& cf, FVarScratch& scratch);

//! \brief Vertex data other than positions, refined as positions are (`smooth`) or linearly
//! (Far's InterpolateVarying), for one refinement step: dim numbers per vertex in P, child's in Q.
//! \pre as refine_points (refine_level.h); Q has room for child.n_vertices * dim numbers.
void refine_vertex_data(const Level& parent, const SchemeOptions& options, const double* P, int dim, bool smooth,
                        const Level& child, double* Q, RefineScratch& scratch);

//! \brief The data refined along with the positions: face-varying channels and vertex data.
struct RefineData {
  std::vector<FVarLevel> channels;  //!< in: level 0 (fvar_base_level); out: the last level
  //! Vertex data: dim numbers per vertex, refined as positions (smooth) or linearly (varying).
  struct Block {
    int dim = 1;
    bool smooth = true;
    std::vector<std::string> names;  //!< the attribute of each of the dim columns
    std::vector<double> values;  //!< in: level 0; out: the last level
  };
  std::vector<Block> vertex;
  bool empty() const { return channels.empty() && vertex.empty(); }
};

}  // namespace subdiv
