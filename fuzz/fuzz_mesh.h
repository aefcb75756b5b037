// Checks shared by the mesh-reader fuzz targets (OFF, PLY): a write/read round trip keeps the
// geometry, and build_mesh either builds a mesh or refuses with one line naming the file.
#pragma once

#include "fuzz/fuzz_check.h"
#include "mesh/mesh_io.h"

#include <string>

namespace subdiv::fuzz {

// Points bit for bit and faces of `again` (read back from what the writer wrote) equal `p`'s.
inline void check_same_geometry(const Polygons& p, const Polygons& again, const std::string& format) {
  check(p.points == again.points, "points changed in the " + format + " round trip");
  check(p.face_offsets == again.face_offsets && p.face_vertices == again.face_vertices,
        "faces changed in the " + format + " round trip");
}

// build_mesh with and without --split-nonmanifold: a mesh, or a one-line refusal naming `name`.
inline void check_builds_or_refuses(const Polygons& p, const std::string& name, ReadOptions opts) {
  for (bool split : {false, true}) {
    opts.split_nonmanifold = split;
    try {
      build_mesh(p, name, opts);
    } catch (const MeshError& e) {
      check_message(e.what(), name);
    }
  }
}

}  // namespace subdiv::fuzz
