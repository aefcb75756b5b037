// `subdiv info IN [--json] [--split-nonmanifold]`: counts, histograms and topological
// invariants of a control mesh (see mesh/topology_stats.h).
#include "apps/cli/commands.h"
#include "apps/cli/report_json.h"
#include "mesh/mesh_io.h"
#include "mesh/topology_stats.h"

#include <nlohmann/json.hpp>

#include <iostream>
#include <memory>
#include <sstream>

namespace subdiv::cli {
namespace {

struct InfoArgs {
  std::string input;
  bool json = false;
  bool split = false;
  bool quiet = false;  // validate only: the exit status says whether the mesh reads
};

std::string histogram_text(const std::map<int, int>& h) {
  std::ostringstream out;
  for (auto [k, n] : h) out << (out.tellp() > 0 ? ", " : "") << k << ":" << n;
  return out.str();
}

int run_info(const InfoArgs& a) {
  std::vector<std::string> repairs;
  ReadOptions opts;
  opts.split_nonmanifold = a.split;
  opts.warn = [&](const std::string& w) { repairs.push_back(w); };
  Mesh mesh = read_mesh(a.input, opts);
  TopologyStats s = topology_stats(mesh);
  if (a.quiet) return 0;
  if (a.json) {
    const nlohmann::json j = info_json(a.input, s, repairs, a.split);
    std::cout << j.dump(2) << "\n";
    return 0;
  }
  for (const auto& w : repairs) std::cerr << "warning: " << w << "\n";
  std::ostream& o = std::cout;
  o << "file: " << a.input << "\n";
  o << "vertices: " << s.vertices << " (isolated " << s.isolated_vertices << ")\n";
  o << "edges: " << s.edges << " (boundary " << s.boundary_edges << ")\n";
  o << "faces: " << s.faces << "\n";
  o << "face degrees: " << histogram_text(s.face_degrees) << "\n";
  o << "vertex valences: " << histogram_text(s.vertex_valences) << "\n";
  o << "extraordinary vertices: " << s.extraordinary_interior + s.extraordinary_boundary
    << " (interior valence != 4: " << s.extraordinary_interior
    << ", boundary valence != 3: " << s.extraordinary_boundary << ")\n";
  o << "boundary loops: " << s.boundary_loops << "\n";
  o << "euler characteristic: " << s.euler() << "\n";
  o << "components: " << s.components.size() << "\n";
  for (size_t i = 0; i < s.components.size(); ++i) {
    const auto& c = s.components[i];
    o << "  component " << i << ": V " << c.vertices << " E " << c.edges << " F " << c.faces << ", chi " << c.euler()
      << ", " << (c.closed() ? "closed" : std::to_string(c.boundary_loops) + " boundary loops") << ", genus "
      << c.genus() << "\n";
  }
  o << "creases: " << s.crease_edges << " edges (" << s.infinitely_sharp_edges
    << " infinitely sharp), corners: " << s.corners << ", holes: " << s.holes << "\n";
  o << "manifold: yes" << (a.split ? " (after --split-nonmanifold)" : "") << "\n";
  o << "bounding box: [" << s.bbox_min[0] << ", " << s.bbox_min[1] << ", " << s.bbox_min[2] << "] - [" << s.bbox_max[0]
    << ", " << s.bbox_max[1] << ", " << s.bbox_max[2] << "]\n";
  return 0;
}

SUBDIV_REGISTER_COMMAND(info, "info", "Print mesh statistics: counts, histograms, genus, tags", [](CLI::App& sub) {
  auto args = std::make_shared<InfoArgs>();
  sub.add_option("input", args->input, "Input mesh (.obj, .off, .ply)")->required();
  sub.add_flag("--json", args->json, "Print JSON instead of text");
  sub.add_flag("--split-nonmanifold", args->split, "Make non-manifold input manifold by duplicating vertices");
  sub.add_flag("-q,--quiet", args->quiet, "Print nothing: validate only (exit 0 when the mesh reads)");
  return [args]() { return run_info(*args); };
});

}  // namespace
}  // namespace subdiv::cli
