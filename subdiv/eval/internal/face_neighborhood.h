// face_neighborhood: a light polygon topology (faces + twin half-edges) for gathering the
// control points that define the limit surface over a face, and one step of local
// Catmull-Clark refinement on it (smooth interior rules, as weights on the parent
// vertices) so that n-gons and quads with several extraordinary vertices can be split
// into quads with at most one.
//
// Half-edge h of face f is slot h of the flat face-vertex list: it runs from
// face_verts[h] to the next vertex of f. A face's corner k is its half-edge
// face_offsets[f] + k; refinement makes child face number h the quad at that corner.
#pragma once

#include "mesh/mesh.h"

#include <utility>
#include <vector>

namespace subdiv {

// The accessors shared by PolygonTopology (owning vectors) and TopologyView (pointers into
// storage owned elsewhere, e.g. the evaluator's arena). D provides face_offsets, face_verts,
// face_of, twin (indexable) and n_faces().
template <class D>
struct TopologyAccess {
  int face_size(int f) const { return d().face_offsets[f + 1] - d().face_offsets[f]; }
  int from(int h) const { return d().face_verts[h]; }
  int to(int h) const { return d().face_verts[next(h)]; }
  int next(int h) const {
    const int f = d().face_of[h];
    return h + 1 < d().face_offsets[f + 1] ? h + 1 : d().face_offsets[f];
  }
  int prev(int h) const {
    const int f = d().face_of[h];
    return h > d().face_offsets[f] ? h - 1 : d().face_offsets[f + 1] - 1;
  }
  // Next outgoing half-edge counter-clockwise around from(h); -1 at a boundary.
  int rotate_ccw(int h) const { return d().twin[prev(h)]; }

 private:
  const D& d() const { return static_cast<const D&>(*this); }
};

// A read-only PolygonTopology whose arrays live elsewhere.
struct TopologyView : TopologyAccess<TopologyView> {
  int n_vertices = 0;
  int face_count = 0;
  const int* face_offsets = nullptr;  // face_count + 1
  const int* face_verts = nullptr;    // by half-edge
  const int* face_of = nullptr;       // by half-edge
  const int* twin = nullptr;          // by half-edge, -1 on a boundary
  int n_faces() const { return face_count; }
};

struct PolygonTopology : TopologyAccess<PolygonTopology> {
  int n_vertices = 0;
  std::vector<int> face_offsets{0};
  std::vector<int> face_verts;
  std::vector<int> face_of;  // by half-edge
  std::vector<int> twin;     // by half-edge, -1 on a boundary

  int n_faces() const { return static_cast<int>(face_offsets.size()) - 1; }

  void add_face(const std::vector<int>& vs);
  void build_twins();  // after all faces were added

  TopologyView view() const {
    TopologyView v;
    v.n_vertices = n_vertices;
    v.face_count = n_faces();
    v.face_offsets = face_offsets.data();
    v.face_verts = face_verts.data();
    v.face_of = face_of.data();
    v.twin = twin.data();
    return v;
  }
  operator TopologyView() const { return view(); }  // NOLINT: the functions below take views
};

// Topology of a mesh's faces (hole faces included; their tags are handled by the caller).
PolygonTopology topology_of(const PolyMesh& mesh);

// Valence of from(h) if it is interior (a closed ring of faces), else -1.
int interior_valence(const TopologyView& t, int h);

// Control points of the quad whose corner half-edge is h0 (from(h0) = corner vertex c0),
// in the order used by stam_eigen: c0, then for i = 0..N-1 the edge neighbour e_i and the
// diagonal vertex f_i of the i-th face counter-clockwise around c0 (face 0 the quad itself),
// then the 7 vertices beyond the quad's far edges (P[0][3], P[1][3], P[2][3], P[3][3],
// P[3][2], P[3][1], P[3][0] in the 4x4 grid, see bspline_patch.h). Requires c0 interior with
// all faces around it quads, and the other three corners interior, valence 4, all quads.
// Returns false (out untouched) otherwise. For N = 4 grid_from_corner_patch() reorders it.
bool gather_corner_patch(const TopologyView& t, int h0, std::vector<int>& out);

// The 4x4 grid (grid_from_corner_patch order) of the regular quad whose corner half-edge is
// h0, without allocating: the same indices as gather_corner_patch + grid_from_corner_patch.
// Returns false (grid untouched) unless all four corners are interior, valence 4, all quads.
bool gather_regular_grid(const TopologyView& t, int h0, int grid[16]);

// The 4x4 grid order of a regular (N = 4) corner patch gathered above.
void grid_from_corner_patch(const int* patch, int grid[16]);

// One Catmull-Clark step. Child vertices: face points [0, F), edge points [F, F + E), vertex
// points [F + E, F + E + V); child face h is the quad (vertex point of from(h), edge point
// of h, face point, edge point of prev(h)). weights[c] lists (parent vertex, weight) pairs;
// it is empty where the parent neighbourhood is incomplete (a boundary of the local patch).
using WeightRows = std::vector<std::vector<std::pair<int, double>>>;
PolygonTopology refine_local_topology(const PolygonTopology& t, WeightRows& weights);

// Faces of `t` that share a vertex with face f (f included), as a new topology whose
// vertex i is vertex `local_to_global[i]` of t; face 0 is f with the same corner order.
PolygonTopology vertex_ring_faces(const TopologyView& t, int f, std::vector<int>& local_to_global);

}  // namespace subdiv
