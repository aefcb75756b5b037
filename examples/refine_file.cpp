// Refine a control mesh uniformly and write the result: the library version of
// `subdiv refine IN -l LEVEL -o OUT [--limit]`.
//   refine_file IN LEVEL OUT [--limit]
#include <subdiv/subdiv.h>

#include <cstdio>
#include <cstring>
#include <exception>
#include <string>

int main(int argc, char** argv) {
  if (argc < 4) {
    std::fprintf(stderr, "usage: %s IN LEVEL OUT [--limit]\n", argv[0]);
    return 2;
  }
  try {
    const subdiv::Mesh mesh = subdiv::read_mesh(argv[1]);  // OBJ (with tags), OFF or PLY
    const int level = std::stoi(argv[2]);
    subdiv::RefineOptions opts;
    opts.limit = argc > 4 && std::strcmp(argv[4], "--limit") == 0;  // exact limit positions
    const subdiv::Polygons out = subdiv::refine_uniform(mesh, level, opts);
    subdiv::write_polygons(out, argv[3]);  // atomic: a temp file, then rename
    std::printf("%s: %zu vertices, %zu faces\n", argv[3], out.points.size(), out.n_faces());
  } catch (const std::exception& e) {  // bad file, level, memory budget: one line
    std::fprintf(stderr, "refine_file: %s\n", e.what());
    return 1;
  }
  return 0;
}
