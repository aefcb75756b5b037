// libFuzzer target: the OBJ reader with OpenSubdiv's tag lines, then mesh validation.
// An accepted file must survive a write/read round trip unchanged (points bit for bit, faces,
// tags), and build_mesh (with and without the non-manifold repair) either builds a mesh (losing
// faces only with a warning) or refuses with one line naming the file.
#include "fuzz/fuzz_check.h"
#include "mesh/mesh_format.h"
#include "mesh/mesh_io.h"

#include <cstdint>
#include <sstream>

using namespace subdiv;

namespace {

void check_same(const Polygons& a, const Polygons& b) {
  fuzz::check(a.points == b.points, "points changed in the OBJ round trip");
  fuzz::check(a.face_offsets == b.face_offsets && a.face_vertices == b.face_vertices,
              "faces changed in the round trip");
  fuzz::check(a.creases == b.creases && a.corners == b.corners && a.holes == b.holes, "tags changed in the round trip");
  fuzz::check(a.boundary == b.boundary && a.crease_method == b.crease_method &&
                  a.triangle_subdivision == b.triangle_subdivision,
              "options changed in the round trip");
  // Texture coordinates and normals (vt, vn) come back with the same values and indices.
  fuzz::check(a.data.fvar.size() == b.data.fvar.size(), "face-varying channels changed in the round trip");
  for (size_t i = 0; i < a.data.fvar.size() && i < b.data.fvar.size(); ++i)
    fuzz::check(a.data.fvar[i].values == b.data.fvar[i].values && a.data.fvar[i].corners == b.data.fvar[i].corners,
                "face-varying values or indices changed in the round trip");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string name = "fuzz.obj";
  ReadOptions opts;
  opts.warn = [](const std::string&) {};
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  Polygons p;
  try {
    p = read_obj_polygons(in, name, opts);
  } catch (const MeshError& e) {
    fuzz::check_message(e.what(), name);
    return 0;
  }
  std::stringstream text;
  write_obj(p, text);
  try {
    check_same(p, read_obj_polygons(text, "again.obj", opts));
  } catch (const MeshError& e) {
    fuzz::fail(std::string("the reader refuses what the writer wrote: ") + e.what());
  }
  for (bool split : {false, true}) {
    opts.split_nonmanifold = split;
    int warnings = 0;
    opts.warn = [&](const std::string&) { ++warnings; };
    try {
      const Mesh m = build_mesh(p, name, opts);
      // The repair may drop a degenerate face ("f 1 1 3"), never silently.
      fuzz::check(m.n_faces() >= p.n_faces() || warnings > 0, "faces lost without a warning");
    } catch (const MeshError& e) {
      fuzz::check_message(e.what(), name);
    }
  }
  return 0;
}
