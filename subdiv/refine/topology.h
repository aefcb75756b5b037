// topology: the compact CSR form of one subdivision level, the representation uniform
// refinement works on (no half-edges): face-vertex and face-edge lists, edge end vertices,
// per-component counts and the OpenSubdiv-style sharpness tags.
//
// Component order and the base-level edge order follow OpenSubdiv Far (Vtr::Level): edges
// are created while walking the faces in order, edge i of face f joins corners i and i+1,
// and an edge's first vertex is its first vertex in the first face that uses it. So a
// Level built from a Mesh indexes vertices, edges and faces exactly like Far's level 0.
#pragma once

#include "mesh/mesh.h"

#include <cstdint>
#include <vector>

namespace subdiv {

// OpenSubdiv keeps sharpness in float (Sdc::Crease); we do the same so that fractional
// sharpness blends use bit-identical weights.
using Sharpness = float;
inline constexpr Sharpness kSharpnessInfinite = 10.0f;
inline bool is_sharp(Sharpness s) { return s > 0.0f; }
inline bool is_infinite(Sharpness s) { return s >= kSharpnessInfinite; }
inline bool is_semi_sharp(Sharpness s) { return s > 0.0f && s < kSharpnessInfinite; }

// The refinement options that the Mesh tags select (Sdc::Options).
struct SchemeOptions {
  CreaseMethod crease_method = CreaseMethod::Uniform;
  TriangleSubdivision triangle_subdivision = TriangleSubdivision::Catmark;
};

struct Level {
  int n_vertices = 0;
  // Face f uses face_verts[face_begin(f) .. face_begin(f) + face_size(f)). An empty
  // face_offsets means every face is a quad (all levels after the first).
  std::vector<int> face_offsets;
  std::vector<int> face_verts;
  std::vector<int> face_edges;       // edge between corners i and i+1, parallel to face_verts
  std::vector<int> edge_verts;       // 2 per edge
  std::vector<std::uint8_t> edge_n_faces;     // 1 (boundary) or 2; more only when non-manifold
  std::vector<int> vertex_n_edges;   // valence
  std::vector<int> vertex_n_faces;
  // Empty vectors mean "all zero": smooth meshes carry no sharpness arrays at all.
  std::vector<Sharpness> edge_sharpness;    // boundary edges are infinitely sharp
  std::vector<Sharpness> vertex_sharpness;
  std::vector<char> face_hole;

  int n_faces() const {
    return face_offsets.empty() ? static_cast<int>(face_verts.size() / 4)
                                : static_cast<int>(face_offsets.size()) - 1;
  }
  int n_edges() const { return static_cast<int>(edge_verts.size() / 2); }
  bool all_quads() const { return face_offsets.empty(); }
  int face_begin(int f) const { return face_offsets.empty() ? 4 * f : face_offsets[f]; }
  int face_size(int f) const { return face_offsets.empty() ? 4 : face_offsets[f + 1] - face_offsets[f]; }
  Sharpness edge_sharp(int e) const { return edge_sharpness.empty() ? 0.0f : edge_sharpness[e]; }
  Sharpness vertex_sharp(int v) const { return vertex_sharpness.empty() ? 0.0f : vertex_sharpness[v]; }
  bool is_hole(int f) const { return !face_hole.empty() && face_hole[f]; }
  bool has_sharpness() const { return !edge_sharpness.empty() || !vertex_sharpness.empty(); }

  // Fill edges, counts and edge_n_faces from face_offsets/face_verts (Far's edge order).
  void build_edges();
  // Bytes held by the arrays (for the memory estimate and the benchmark notes).
  size_t bytes() const;
};

// Level 0 of `mesh` with Far's base-level tagging (TopologyRefinerFactory): boundary edges
// infinitely sharp; EdgeAndCorner makes vertices with one face and two edges infinitely
// sharp corners; None turns every face at a boundary vertex with a not explicitly
// infinitely sharp boundary edge into a hole; isolated vertices are corners.
Level level_from_mesh(const Mesh& mesh, SchemeOptions* options = nullptr);
SchemeOptions scheme_options(const Mesh& mesh);
std::vector<Vec3> mesh_points(const Mesh& mesh);

// Vertex -> incident faces (CSR), built on demand for the few places that need it.
struct VertexFaces {
  std::vector<int> offsets, faces;
  void build(const Level& level);
  int begin(int v) const { return offsets[v]; }
  int end(int v) const { return offsets[v + 1]; }
};

}  // namespace subdiv
