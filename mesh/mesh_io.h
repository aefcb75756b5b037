// mesh_io: reading and writing control meshes.
//
// Readers: OBJ (with OpenSubdiv's `t` tag lines) and OFF (OFF/COFF/NOFF). Writers: OBJ
// (with tags), OFF, PLY (ASCII or binary, optional per-vertex scalars and colours).
// Bad input throws MeshError whose what() is one line "FILE:LINE: what is wrong"
// (LINE omitted when it does not apply). Writers write to a temporary file in the same
// directory and rename it, so a failure never leaves a partial output file.
#pragma once

#include "mesh/mesh.h"

#include <cstdint>
#include <functional>
#include <iosfwd>
#include <stdexcept>
#include <string>
#include <vector>

namespace subdiv {

class MeshError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Vertex coordinates larger than this in magnitude are refused by the readers (their cubes,
// volumes, must stay finite); read_mesh also refuses meshes whose extent is 0 (all vertices at
// one point) or below kMinExtent (curvature, 1/length, would overflow its squares).
inline constexpr double kMaxCoordinate = 1e100;
inline constexpr double kMinExtent = 1e-100;

struct ReadOptions {
  // Non-manifold edges/vertices and faces repeating a vertex are errors by default.
  // With split_nonmanifold they are made manifold by duplicating vertices; each change
  // is reported through `warn` (what exactly is done: mesh/polygon_manifold.h).
  bool split_nonmanifold = false;
  // Receives warnings (unknown tags, ignored elements, repairs). Default: stderr.
  std::function<void(const std::string&)> warn;
};

// Parse only (no topology validation beyond indices, counts and finite numbers).
Polygons read_polygons(const std::string& path, const ReadOptions& opts = {});
Polygons read_obj_polygons(std::istream& in, const std::string& name, const ReadOptions& opts = {});
Polygons read_off_polygons(std::istream& in, const std::string& name, const ReadOptions& opts = {});

// Validate and build the half-edge mesh (manifoldness, repeated vertices, crease edges exist).
// Errors name the line of the offending face or tag (Polygons::lines) and give vertex
// indices 0-based. Isolated vertices are kept. After a split_nonmanifold repair, new vertex
// copies follow the input vertices, and tags apply to every copy of their vertex, edge or face.
Mesh build_mesh(const Polygons& polys, const std::string& name, const ReadOptions& opts = {});

// read_polygons + build_mesh; format by extension (.obj, .off, .ply), case-insensitive.
Mesh read_mesh(const std::string& path, const ReadOptions& opts = {});

struct PlyScalar {
  std::string name;            // e.g. "K", "H", "nx"
  std::vector<double> values;  // one per vertex
  bool as_float = true;        // float32 in the file (else double)
};
struct WriteOptions {
  bool binary = false;                                     // PLY only
  std::vector<PlyScalar> vertex_scalars;                   // PLY only
  std::vector<std::array<std::uint8_t, 3>> vertex_colors;  // PLY (red green blue), OFF ignores
  bool skip_holes = true;  // OFF, PLY: hole faces are not written (OBJ keeps them, with `t hole`)
};

// Format by extension: .obj, .off, .ply. Atomic (temp file + rename). Refuses (MeshError,
// no file) out-of-range indices, faces of < 3 vertices, non-finite points, and PLY scalars
// or colours whose count is not the vertex count. Numbers are written in the shortest
// form that reads back to the same double. OBJ writes the tags, OFF and PLY cannot.
void write_polygons(const Polygons& polys, const std::string& path, const WriteOptions& opts = {});
//! \brief What of `data` the format of `path` cannot hold, for a warning ("" when nothing): OBJ holds
//! the "uv" (vt, 1-3 components) and "normal" (vn) channels but no vertex attributes; PLY the vertex
//! attributes and a "uv" channel of 2 components (or 3 with every third one 0) as texcoord lists;
//! OFF none of it.
std::string data_not_written(const MeshData& data, const std::string& path);
void write_mesh(const Mesh& mesh, const std::string& path, const WriteOptions& opts = {});

}  // namespace subdiv
