//! \file
//! refine_level: one step of uniform Catmull-Clark refinement on the CSR Level of topology.h,
//! the kernel that refine.h's UniformRefiner repeats and limit_mask.h's local refinement uses.
//! Split into topology (refine_connectivity, refine_tags) and points (refine_points) so that a
//! caller can refine one topology for several point sets, or compute a level's connectivity and
//! points concurrently.
//!
//! Algorithm: E. Catmull & J. Clark, "Recursively generated B-spline surfaces on arbitrary
//! topological meshes", CAD 10(6), 1978, with the sharpness rules (semi-sharp creases, corners,
//! Chaikin decay) of T. DeRose, M. Kass & T. Truong, "Subdivision Surfaces in Character
//! Animation", SIGGRAPH 1998, exactly as OpenSubdiv's Sdc::Scheme<CATMARK> and Sdc::Crease
//! define them (including the smooth-triangle rule and Far's boundary tagging).
//!
//! Conventions (OpenSubdiv Far's numbering, so level K here is Far's level K index for index):
//! - child vertices: first one per parent vertex (same index), then one per parent face, then
//!   one per parent edge;
//! - child edges: first one per parent face corner (face point to edge point), then two per
//!   parent edge (the half at its first vertex, then the half at its second);
//! - child faces: one per parent face corner, by parent face and corner; every child face is a quad.
//!
//! Points are computed by scattering over faces and edges into the child slots (no vertex
//! adjacency is built): a face point is added to the slots of its edges and corners, an edge
//! adds each end to the other end's slot, then each slot is turned into its point by the rule
//! the sharpness tags select.
#pragma once

#include "subdiv/refine/topology.h"

#include <vector>

namespace subdiv {

//! \brief Working memory of refine_tags / refine_points, kept by the caller so that repeated
//! refinements reuse it. Its contents between calls are of no meaning to the caller.
//! \pre One RefineScratch is used by one refinement at a time (refine_tags and refine_points
//! both write it; refine_connectivity does not touch it).
struct RefineScratch {
  //! Per-vertex crease bookkeeping of one level.
  struct VertexCrease {
    int parent_sharp = 0;  // incident edges sharp at the parent level
    int child_sharp = 0;   // ... whose child edge at this vertex stays sharp
    int transitions = 0;   // sharp edges that become smooth (fractional weight)
    float transition_sum = 0;
    Vec3 parent_sum{0, 0, 0};  // sum of the far ends of parent-sharp edges
    Vec3 child_sum{0, 0, 0};   // ... of child-sharp edges
  };
  std::vector<VertexCrease> crease;
  std::vector<float> semi_sum;  // Chaikin: sum of semi-sharp sharpness at each vertex
  std::vector<int> semi_count;
  std::vector<std::uint8_t> edge_triangles;  // smooth-triangle rule: triangles on each edge
};

//! \brief Child topology and subdivided sharpness of one refinement step: refine_connectivity
//! followed by refine_tags.
//! \param parent   the level to refine (any polygons at level 0, quads after).
//! \param options  crease method (uniform or Chaikin sharpness decay) and triangle rule.
//! \param child    overwritten with the child level (all quads; its arrays are reused).
//! \param scratch  working memory (see RefineScratch).
//! \pre `parent` is complete (build_edges() done) and `child` is not `parent`.
void refine_topology(const Level& parent, const SchemeOptions& options, Level& child, RefineScratch& scratch);
//! \brief The child's connectivity: face-vertex, face-edge and edge-vertex lists, edge face
//! counts and vertex valences (Far's numbering, see the file comment).
//!
//! Writes only those arrays of `child`, disjoint from what refine_tags writes, so the two may
//! run in either order or concurrently; refine_points does not read them, so it may run
//! concurrently with this function too (UniformRefiner's two_tasks mode).
//! \pre `parent` is complete and `child` is not `parent`.
void refine_connectivity(const Level& parent, Level& child);
//! \brief The child's n_vertices, hole flags and subdivided sharpness (Sdc::Crease rules:
//! uniform decrement or Chaikin), empty arrays when the parent has none.
//! \pre `parent` is complete and `child` is not `parent`.
void refine_tags(const Level& parent, const SchemeOptions& options, Level& child, RefineScratch& scratch);

//! \brief The child points of one refinement step: Q[i] is the point of child vertex i.
//! \param parent   the refined level.
//! \param options  the options `child` was refined with.
//! \param P        parent.n_vertices points, indexed like the parent's vertices.
//! \param child    the child level; only its edge and vertex sharpness are read.
//! \param Q        output, room for child.n_vertices points (vertex, then face, then edge points).
//! \param scratch  working memory (see RefineScratch).
//! \pre refine_tags(parent, options, child, scratch) (or refine_topology) has run; P and Q do
//! not overlap.
void refine_points(const Level& parent, const SchemeOptions& options, const Vec3* P, const Level& child, Vec3* Q,
                   RefineScratch& scratch);

//! Sdc's vertex rule (Sdc::Crease::Rule): which mask a vertex gets.
enum class VertexRule { Smooth, Dart, Crease, Corner };
//! \brief Sdc's vertex rule from a vertex sharpness and the number of sharp incident edges:
//! a sharp vertex, or one with three or more sharp edges, is a Corner; two sharp edges make a
//! Crease, one a Dart, none Smooth.
inline VertexRule vertex_rule(Sharpness vertex_sharpness, int sharp_edges) {
  if (is_sharp(vertex_sharpness)) return VertexRule::Corner;
  return sharp_edges == 0   ? VertexRule::Smooth
         : sharp_edges == 1 ? VertexRule::Dart
         : sharp_edges == 2 ? VertexRule::Crease
                            : VertexRule::Corner;
}

//! \brief Sdc::Crease::ComputeFractionalWeightAtVertex from its tallies: `transitions` sharp edges
//! that become smooth, with sharpness summing to `transition_sum`, plus the vertex itself when its
//! sharpness `parent` decays to `child` <= 0; the weight of the parent rule when a vertex's rule
//! changes between levels, in [0, 1] (float arithmetic as OpenSubdiv's).
inline float fractional_weight(int transitions, float transition_sum, Sharpness parent, Sharpness child) {
  if (parent > 0.0f && child <= 0.0f) ++transitions, transition_sum += parent;
  if (!transitions) return 0.0f;
  const float w = transition_sum / static_cast<float>(transitions);
  return w > 1.0f ? 1.0f : w;
}

//! \brief Sharpness after one level, uniform decrement (Sdc::Crease::decrementSharpness):
//! infinite stays infinite, s > 1 becomes s - 1, anything else 0.
inline Sharpness decrement_sharpness(Sharpness s) {
  if (s <= 0.0f) return 0.0f;
  if (is_infinite(s)) return kSharpnessInfinite;
  return s > 1.0f ? s - 1.0f : 0.0f;
}

}  // namespace subdiv
