// topology_stats: counts and invariants of a control mesh, for `subdiv info` and tests.
//
// Per connected component (isolated vertices excluded and counted apart):
// chi = V - E + F and, for an orientable surface with b boundary loops, chi = 2 - 2g - b.
#pragma once

#include "mesh/mesh.h"

#include <array>
#include <map>
#include <vector>

namespace subdiv {

struct ComponentStats {
  int vertices = 0, edges = 0, faces = 0, boundary_loops = 0;
  int euler() const { return vertices - edges + faces; }
  int genus() const { return (2 - euler() - boundary_loops) / 2; }
  bool closed() const { return boundary_loops == 0; }
};

struct TopologyStats {
  int vertices = 0, edges = 0, faces = 0;
  int isolated_vertices = 0;
  std::map<int, int> face_degrees;     // degree -> number of faces
  std::map<int, int> vertex_valences;  // valence (edges at the vertex) -> vertices, isolated excluded
  int extraordinary_interior = 0;      // interior vertices of valence != 4
  int extraordinary_boundary = 0;      // boundary vertices of valence != 3
  int boundary_edges = 0, boundary_loops = 0;
  std::vector<ComponentStats> components;            // in order of their first face
  int crease_edges = 0, infinitely_sharp_edges = 0;  // sharpness > 0, >= kInfiniteSharpness
  int corners = 0, holes = 0;
  std::array<double, 3> bbox_min{0, 0, 0}, bbox_max{0, 0, 0};  // over all vertices
  int euler() const { return vertices - edges + faces; }
};

TopologyStats topology_stats(const Mesh& mesh);

}  // namespace subdiv
