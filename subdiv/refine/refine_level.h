// refine_level: one step of uniform Catmull-Clark refinement on the CSR Level (Catmull &
// Clark 1978, with the sharpness rules of DeRose, Kass & Truong 1998 as OpenSubdiv's Sdc
// defines them). Child components are numbered as Far numbers them: child vertices from
// vertices, then from faces, then from edges; child edges from faces (one per face
// corner), then two per parent edge; child faces by parent face and corner.
//
// Points are computed by scattering over faces and edges into the child slots (no vertex
// adjacency is built): a face point is added to the slots of its edges and corners, an
// edge adds each end to the other end's slot, then each slot is turned into its point by
// the rule the sharpness tags select.
#pragma once

#include "subdiv/refine/topology.h"

#include <vector>

namespace subdiv {

// Per-vertex crease bookkeeping, reused between levels.
struct RefineScratch {
  struct VertexCrease {
    int parent_sharp = 0;      // incident edges sharp at the parent level
    int child_sharp = 0;       // ... whose child edge at this vertex stays sharp
    int transitions = 0;       // sharp edges that become smooth (fractional weight)
    float transition_sum = 0;
    Vec3 parent_sum{0, 0, 0};  // sum of the far ends of parent-sharp edges
    Vec3 child_sum{0, 0, 0};   // ... of child-sharp edges
  };
  std::vector<VertexCrease> crease;
  std::vector<float> semi_sum;  // Chaikin: sum of semi-sharp sharpness at each vertex
  std::vector<int> semi_count;
  std::vector<std::uint8_t> edge_triangles;  // smooth-triangle rule: triangles on each edge
};

// Child topology and subdivided sharpness (Sdc::Crease rules, uniform or Chaikin):
// refine_connectivity (face-vertex, face-edge, edge-vertex lists, counts) and refine_tags
// (holes, sharpness) write disjoint parts of `child`; refine_points needs only the tags,
// so it may run concurrently with refine_connectivity.
void refine_topology(const Level& parent, const SchemeOptions& options, Level& child,
                     RefineScratch& scratch);
void refine_connectivity(const Level& parent, Level& child);
void refine_tags(const Level& parent, const SchemeOptions& options, Level& child, RefineScratch& scratch);

// Child points; `child` must come from refine_topology(parent). Q gets child.n_vertices.
void refine_points(const Level& parent, const SchemeOptions& options, const Vec3* P,
                   const Level& child, Vec3* Q, RefineScratch& scratch);

// Sdc's vertex rule from a vertex sharpness and the number of sharp incident edges.
enum class VertexRule { Smooth, Dart, Crease, Corner };
inline VertexRule vertex_rule(Sharpness vertex_sharpness, int sharp_edges) {
  if (is_sharp(vertex_sharpness)) return VertexRule::Corner;
  return sharp_edges == 0 ? VertexRule::Smooth
       : sharp_edges == 1 ? VertexRule::Dart
       : sharp_edges == 2 ? VertexRule::Crease
                          : VertexRule::Corner;
}

// Sharpness after one level: uniform decrement (Sdc::Crease::decrementSharpness).
inline Sharpness decrement_sharpness(Sharpness s) {
  if (s <= 0.0f) return 0.0f;
  if (is_infinite(s)) return kSharpnessInfinite;
  return s > 1.0f ? s - 1.0f : 0.0f;
}

}  // namespace subdiv
