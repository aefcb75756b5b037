//! \file
//! topology: the compact CSR form of one subdivision level (Level), the representation that
//! uniform Catmull-Clark refinement (refine_level.h, refine.h) and the exact limit masks
//! (limit_mask.h) work on. No half-edges: face-vertex and face-edge lists, edge end vertices,
//! per-component counts and the OpenSubdiv-style sharpness tags (Sdc::Crease, DeRose, Kass &
//! Truong 1998), cheap to build, copy and refine. What a user gets: level_from_mesh() turns a
//! Mesh (mesh/mesh.h, half-edge) into level 0 with its boundary, corner and hole tags, as
//! OpenSubdiv's Far::TopologyRefinerFactory would.
//!
//! Conventions:
//! - Component order and the base-level edge order follow OpenSubdiv Far (Vtr::Level): edges
//!   are created while walking the faces in order, edge i of face f joins corners i and i+1,
//!   and an edge's first vertex is its first vertex in the first face that uses it. So a
//!   Level built from a Mesh indexes vertices, edges and faces exactly like Far's level 0
//!   (vertex i and face f are the Mesh's vertex i and face f).
//! - Face corners are in the Mesh's counter-clockwise order.
//! - Sharpness is in OpenSubdiv's units: 0 smooth, (0, 10) semi-sharp (decays under refinement:
//!   by 1 per level, or by Chaikin's rule), >= 10 (kSharpnessInfinite) infinitely sharp;
//!   boundary edges are tagged infinitely sharp.
#pragma once

#include "mesh/mesh.h"

#include <cstdint>
#include <vector>

namespace subdiv {

//! Edge or vertex sharpness. OpenSubdiv keeps sharpness in float (Sdc::Crease); we do the same
//! so that fractional sharpness blends use bit-identical weights.
using Sharpness = float;
//! Sharpness at or above this is infinitely sharp (Sdc::Crease::SHARPNESS_INFINITE).
inline constexpr Sharpness kSharpnessInfinite = 10.0f;
//! \brief Any sharpness above zero (semi-sharp or infinite).
inline bool is_sharp(Sharpness s) { return s > 0.0f; }
//! \brief Infinitely sharp: never decays under refinement.
inline bool is_infinite(Sharpness s) { return s >= kSharpnessInfinite; }
//! \brief Semi-sharp: sharp now, smooth after some levels (ceil(s) with the uniform decrement).
inline bool is_semi_sharp(Sharpness s) { return s > 0.0f && s < kSharpnessInfinite; }

//! The refinement options that the Mesh tags select (Sdc::Options).
struct SchemeOptions {
  CreaseMethod crease_method = CreaseMethod::Uniform;                       //!< uniform or Chaikin decay
  TriangleSubdivision triangle_subdivision = TriangleSubdivision::Catmark;  //!< Catmark or smooth-triangle rule
};

//! \brief One subdivision level in CSR form (vertices, edges, faces, sharpness tags).
//!
//! Level 0 may hold any polygons (face_offsets set); every refined level holds quads only and
//! leaves face_offsets empty. Vertex positions are kept apart (a std::vector<Vec3> indexed
//! like the vertices), so one topology serves any number of point sets.
struct Level {
  int n_vertices = 0;  //!< vertices, isolated ones included
  // Face f uses face_verts[face_begin(f) .. face_begin(f) + face_size(f)). An empty
  // face_offsets means every face is a quad (all levels after the first).
  std::vector<int> face_offsets;
  std::vector<int> face_verts;
  std::vector<int> face_edges;             // edge between corners i and i+1, parallel to face_verts
  std::vector<int> edge_verts;             // 2 per edge
  std::vector<std::uint8_t> edge_n_faces;  // 1 (boundary) or 2; more only when non-manifold
  std::vector<int> vertex_n_edges;         // valence
  std::vector<int> vertex_n_faces;
  // Empty vectors mean "all zero": smooth meshes carry no sharpness arrays at all.
  std::vector<Sharpness> edge_sharpness;  // boundary edges are infinitely sharp
  std::vector<Sharpness> vertex_sharpness;
  std::vector<char> face_hole;

  //! \brief Number of faces (hole faces included).
  int n_faces() const {
    return face_offsets.empty() ? static_cast<int>(face_verts.size() / 4) : static_cast<int>(face_offsets.size()) - 1;
  }
  //! \brief Number of edges.
  int n_edges() const { return static_cast<int>(edge_verts.size() / 2); }
  //! \brief True when every face is a quad stored without offsets (every refined level).
  bool all_quads() const { return face_offsets.empty(); }
  //! \brief Index into face_verts / face_edges of face f's first corner.
  //! \pre 0 <= f < n_faces().
  int face_begin(int f) const { return face_offsets.empty() ? 4 * f : face_offsets[f]; }
  //! \brief Number of corners of face f. \pre 0 <= f < n_faces().
  int face_size(int f) const { return face_offsets.empty() ? 4 : face_offsets[f + 1] - face_offsets[f]; }
  //! \brief Sharpness of edge e (0 when the level carries no sharpness). \pre 0 <= e < n_edges().
  Sharpness edge_sharp(int e) const { return edge_sharpness.empty() ? 0.0f : edge_sharpness[e]; }
  //! \brief Sharpness of vertex v (0 when the level carries no sharpness). \pre 0 <= v < n_vertices.
  Sharpness vertex_sharp(int v) const { return vertex_sharpness.empty() ? 0.0f : vertex_sharpness[v]; }
  //! \brief Face f is a hole (not part of the surface). \pre 0 <= f < n_faces().
  bool is_hole(int f) const { return !face_hole.empty() && face_hole[f]; }
  //! \brief The level carries sharpness arrays (some edge or vertex tag, boundary edges included).
  bool has_sharpness() const { return !edge_sharpness.empty() || !vertex_sharpness.empty(); }

  //! \brief Fill face_edges, edge_verts, edge_n_faces, vertex_n_edges and vertex_n_faces from
  //! face_offsets / face_verts, numbering the edges in Far's order (see the file comment).
  //! \pre n_vertices, face_verts (and face_offsets for non-quad levels) are set and every
  //! face vertex index is in [0, n_vertices).
  void build_edges();
  //! \brief Bytes held by the arrays (their capacities), for the memory estimate and the
  //! benchmark notes.
  size_t bytes() const;
};

//! \brief Level 0 of `mesh` with Far's base-level tagging (TopologyRefinerFactory).
//!
//! Boundary (and non-manifold) edges become infinitely sharp; BoundaryInterpolation::EdgeAndCorner
//! makes vertices with one face and two edges infinitely sharp corners; BoundaryInterpolation::None
//! turns every face at a boundary vertex with a not explicitly infinitely sharp boundary edge
//! into a hole; isolated vertices are infinitely sharp corners. Explicit tags are clamped to
//! kSharpnessInfinite. A closed mesh without tags gets empty sharpness arrays, a mesh without
//! holes an empty face_hole.
//! \param mesh     the control mesh (its crease, corner and hole tags are read).
//! \param options  if not null, receives scheme_options(mesh).
//! \throw std::runtime_error if an edge of a face is missing from the half-edge mesh (an
//!        inconsistent Mesh; does not happen for a Mesh built by mesh/).
Level level_from_mesh(const Mesh& mesh, SchemeOptions* options = nullptr);
//! \brief The scheme options (crease method, triangle rule) that `mesh`'s tags select.
SchemeOptions scheme_options(const Mesh& mesh);
//! \brief The control points of `mesh`, in vertex order (the points of level_from_mesh(mesh)).
std::vector<Vec3> mesh_points(const Mesh& mesh);

//! \brief Vertex -> incident faces (CSR), built on demand for the few places that need it.
//! Faces of vertex v are faces[begin(v) .. end(v)), in increasing face order (a face appears
//! once per corner at v).
struct VertexFaces {
  std::vector<int> offsets, faces;  //!< offsets has n_vertices + 1 entries
  //! \brief (Re)build from `level`'s face-vertex lists.
  void build(const Level& level);
  //! \pre build() was called and 0 <= v < n_vertices.
  int begin(int v) const { return offsets[v]; }
  //! \pre build() was called and 0 <= v < n_vertices.
  int end(int v) const { return offsets[v + 1]; }
};

}  // namespace subdiv
