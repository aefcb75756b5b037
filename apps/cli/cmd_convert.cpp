// `subdiv convert IN -o OUT [--binary] [--split-nonmanifold]`: read a mesh (validating it
// like every command does) and write it in the format OUT's extension names (.obj keeps
// the tags; .off, .ply cannot: convert says which it drops, and leaves hole faces out). Texture
// coordinates, normals and vertex attributes are kept where OUT's format holds them (a warning
// names what it cannot).
#include "apps/cli/commands.h"
#include "mesh/mesh_io.h"

#include <nlohmann/json.hpp>

#include <iostream>
#include <memory>
#include <string>
#include <vector>

namespace subdiv::cli {
namespace {

// What OUT's format cannot hold of the mesh's OpenSubdiv tags ("" for .obj or a mesh without
// tags): "x.ply: .ply cannot hold OpenSubdiv's tags: 12 crease edges, ... not written; write .obj to keep them".
std::string tags_lost(const Mesh& mesh, const std::string& output) {
  const std::string ext = lower_extension(output);
  if (ext == ".obj") return "";
  const Polygons p = to_polygons(mesh);
  std::vector<std::string> parts;
  auto count = [&](size_t n, const char* what) {
    if (n) parts.push_back(std::to_string(n) + " " + what + (n == 1 ? "" : "s"));
  };
  count(p.creases.size(), "crease edge");
  count(p.corners.size(), "corner");
  count(p.holes.size(), "hole face");
  if (p.boundary != BoundaryInterpolation::EdgeOnly) parts.push_back("the boundary interpolation rule");
  if (p.crease_method != CreaseMethod::Uniform) parts.push_back("the Chaikin crease method");
  if (p.triangle_subdivision != TriangleSubdivision::Catmark) parts.push_back("the smooth-triangle rule");
  if (parts.empty()) return "";
  std::string list;
  for (size_t i = 0; i < parts.size(); ++i) list += (i ? ", " : "") + parts[i];
  return output + ": " + ext + " cannot hold OpenSubdiv's tags: " + list + " not written; write .obj to keep them";
}

struct ConvertArgs {
  std::string input, output;
  bool binary = false, split = false, quiet = false, json = false;
};

SUBDIV_REGISTER_COMMAND(convert, "convert", "Validate a mesh and write it as .obj, .off or .ply", [](CLI::App& sub) {
  auto a = std::make_shared<ConvertArgs>();
  sub.add_option("input", a->input, "Input mesh (.obj, .off, .ply)")->required();
  sub.add_option("-o,--output", a->output, "Output mesh (.obj, .off, .ply)")->required();
  sub.add_flag("--binary", a->binary, "Binary PLY");
  sub.add_flag("--split-nonmanifold", a->split, "Make non-manifold input manifold by duplicating vertices");
  sub.add_flag("-q,--quiet", a->quiet, "No 'wrote' line (warnings stay)");
  sub.add_flag("--json", a->json, "Print what was written as JSON (output, vertices, faces, tags_dropped)");
  return [a]() {
    check_binary_applies(a->binary, a->output);
    ReadOptions ro;
    ro.split_nonmanifold = a->split;
    Mesh mesh = read_mesh(a->input, ro);
    WriteOptions wo;
    wo.binary = a->binary;
    ensure_parent_dir(a->output);
    write_mesh(mesh, a->output, wo);
    const std::string lost = tags_lost(mesh, a->output);
    if (!lost.empty()) std::cerr << "subdiv: convert: warning: " << lost << "\n";
    const std::string data = data_not_written(mesh.data, a->output);
    if (!data.empty()) std::cerr << "subdiv: convert: warning: " << data << "\n";
    if (a->json) {
      nlohmann::json j;
      j["output"] = a->output;
      j["vertices"] = mesh.n_vertices();
      j["faces"] = mesh.n_faces();
      j["tags_dropped"] = lost;
      j["data_dropped"] = data;
      std::cout << j.dump(2) << "\n";
      return 0;
    }
    if (!a->quiet)
      std::cout << "wrote " << a->output << ": " << mesh.n_vertices() << " vertices, " << mesh.n_faces() << " faces\n";
    return 0;
  };
});

}  // namespace
}  // namespace subdiv::cli
