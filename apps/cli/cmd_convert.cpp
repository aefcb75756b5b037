// `subdiv convert IN -o OUT [--binary] [--split-nonmanifold]`: read a mesh (validating it
// like every command does) and write it in the format OUT's extension names (.obj keeps
// the tags; .off, .ply drop them, and hole faces).
#include "apps/cli/commands.h"
#include "mesh/mesh_io.h"

#include <iostream>
#include <memory>

namespace subdiv::cli {
namespace {

struct ConvertArgs {
  std::string input, output;
  bool binary = false, split = false;
};

SUBDIV_REGISTER_COMMAND(convert, "convert", "Validate a mesh and write it as .obj, .off or .ply", [](CLI::App& sub) {
  auto a = std::make_shared<ConvertArgs>();
  sub.add_option("input", a->input, "Input mesh (.obj, .off)")->required();
  sub.add_option("-o,--output", a->output, "Output mesh (.obj, .off, .ply)")->required();
  sub.add_flag("--binary", a->binary, "Binary PLY");
  sub.add_flag("--split-nonmanifold", a->split, "Make non-manifold input manifold by duplicating vertices");
  return [a]() {
    ReadOptions ro;
    ro.split_nonmanifold = a->split;
    Mesh mesh = read_mesh(a->input, ro);
    WriteOptions wo;
    wo.binary = a->binary;
    ensure_parent_dir(a->output);
    write_mesh(mesh, a->output, wo);
    std::cout << "wrote " << a->output << ": " << mesh.n_vertices() << " vertices, " << mesh.n_faces() << " faces\n";
    return 0;
  };
});

}  // namespace
}  // namespace subdiv::cli
