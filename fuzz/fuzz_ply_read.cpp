// libFuzzer target: the PLY reader (ASCII, binary little- and big-endian), then mesh validation.
// An accepted file must survive a write/read round trip through write_ply, ASCII and binary
// (points bit for bit, faces); build_mesh either builds a mesh or refuses with one line naming
// the file. (fuzz_ply fuzzes the writer against an independent reader.)
#include "fuzz/fuzz_check.h"
#include "mesh/mesh_format.h"
#include "mesh/mesh_io.h"

#include <cstdint>
#include <sstream>

using namespace subdiv;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string name = "fuzz.ply";
  ReadOptions opts;
  opts.warn = [](const std::string&) {};
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  Polygons p;
  try {
    p = read_ply_polygons(in, name, opts);
  } catch (const MeshError& e) {
    fuzz::check_message(e.what(), name);
    return 0;
  }
  for (bool binary : {false, true}) {
    std::stringstream out;
    WriteOptions wo;
    wo.binary = binary;
    write_ply(p, out, wo, "again.ply");
    try {
      const Polygons q = read_ply_polygons(out, "again.ply", opts);
      fuzz::check(p.points == q.points, "points changed in the PLY round trip");
      fuzz::check(p.face_offsets == q.face_offsets && p.face_vertices == q.face_vertices,
                  "faces changed in the PLY round trip");
    } catch (const MeshError& e) {
      fuzz::fail(std::string("the reader refuses what the writer wrote: ") + e.what());
    }
  }
  for (bool split : {false, true}) {
    opts.split_nonmanifold = split;
    try {
      build_mesh(p, name, opts);
    } catch (const MeshError& e) {
      fuzz::check_message(e.what(), name);
    }
  }
  return 0;
}
