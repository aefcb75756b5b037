// libFuzzer target: the OFF reader (OFF, COFF, NOFF), then mesh validation. An accepted file
// must survive a write/read round trip (points bit for bit, faces); build_mesh either builds a
// mesh or refuses with one line naming the file.
#include "fuzz/fuzz_check.h"
#include "fuzz/fuzz_mesh.h"
#include "mesh/mesh_format.h"
#include "mesh/mesh_io.h"

#include <cstdint>
#include <sstream>

using namespace subdiv;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string name = "fuzz.off";
  ReadOptions opts;
  opts.warn = [](const std::string&) {};
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  Polygons p;
  try {
    p = read_off_polygons(in, name, opts);
  } catch (const MeshError& e) {
    fuzz::check_message(e.what(), name);
    return 0;
  }
  std::stringstream text;
  WriteOptions wo;
  wo.skip_holes = false;
  write_off(p, text, wo);
  try {
    fuzz::check_same_geometry(p, read_off_polygons(text, "again.off", opts), "OFF");
  } catch (const MeshError& e) {
    fuzz::fail(std::string("the reader refuses what the writer wrote: ") + e.what());
  }
  fuzz::check_builds_or_refuses(p, name, opts);
  return 0;
}
