// mesh_format: the per-format readers and writers behind mesh_io.h's dispatching entry
// points (internal to the mesh library).
#pragma once

#include "mesh/mesh_io.h"

#include <ostream>

namespace subdiv {

// Tag indices against the element counts (crease/corner vertices, hole faces), with the
// tag's line in the message.
void check_tag_indices(const Polygons& p, const std::string& name);
// Face indices in range, finite points: what every writer needs.
void check_writable(const Polygons& p, const std::string& name);

// Face-varying channels (corner counts, value indices, finite values, dim 1..4) and vertex
// attributes (one finite value per vertex, names unique) against the polygons.
void check_mesh_data(const Polygons& p, const std::string& name);

// The channel a PLY file can hold as texcoord lists: "uv" with 2 components, or 3 with every third 0.
bool ply_holds_uv(const FaceVarying& c);

// Shortest text that reads back to the same double.
void write_number(std::ostream& out, double x);

// PLY (ASCII and binary): positions and faces; every other property and element read past.
Polygons read_ply_polygons(std::istream& in, const std::string& name, const ReadOptions& opts);

void write_obj(const Polygons& p, std::ostream& out);
void write_off(const Polygons& p, std::ostream& out, const WriteOptions& opts);
void write_ply(const Polygons& p, std::ostream& out, const WriteOptions& opts, const std::string& name);

}  // namespace subdiv
