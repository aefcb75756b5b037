// `subdiv refine IN -l K -o OUT [--limit] [--binary] [--split-nonmanifold]`: uniform
// Catmull-Clark refinement to level K with our own engine (subdiv/refine/refine.h), matching
// OpenSubdiv Far; --limit moves the last level's vertices to their limit positions
// (-l 0 --limit: limit positions of the control vertices). OUT's extension picks the
// format (.obj keeps the remaining crease/corner tags; .off/.ply drop them). Hole faces
// are not written; vertices keep Far's numbering, so vertices only holes used remain. Texture
// coordinates (OBJ vt, PLY texcoord) are refined as Far's face-varying data (--fvar-interp),
// vertex attributes (PLY properties) as vertex data or, named by --varying, linearly; with
// --limit they are the last level's refined values.
#include "apps/cli/commands.h"
#include "apps/cli/progress_bar.h"
#include "apps/cli/guards.h"
#include "mesh/mesh_io.h"
#include "subdiv/refine/refine.h"
#include "subdiv/refine/topology.h"

#include <nlohmann/json.hpp>

#include <iostream>
#include <memory>
#include <vector>

namespace subdiv::cli {
namespace {

struct RefineArgs {
  std::string input, output;
  int level = 1;
  bool limit = false, binary = false, split = false, quiet = false, json = false;
  std::string fvar_interp;  // "" = the file's tag, else OpenSubdiv's default (all)
  std::vector<std::string> varying;
};

FVarInterpolation parse_fvar_interp(const std::string& s) {
  static const char* names[] = {"none", "corners-only", "corners-plus1", "corners-plus2", "boundaries", "all"};
  for (int i = 0; i < 6; ++i)
    if (s == names[i]) return static_cast<FVarInterpolation>(i);
  throw CliError("--fvar-interp must be none, corners-only, corners-plus1, corners-plus2, boundaries or all, got '" +
                 s + "'");
}

int run_refine(const RefineArgs& a) {
  const std::string ext = lower_extension(a.output);
  if (ext != ".obj" && ext != ".off" && ext != ".ply")
    throw CliError(a.output + ": unsupported output format '" + ext + "' (use .obj, .off or .ply)");
  if (a.level < 0) throw CliError("-l/--level must be >= 0, got " + std::to_string(a.level));
  check_binary_applies(a.binary, a.output);
  RefineOptions opts;
  DataOptions data;
  if (!a.fvar_interp.empty()) data.fvar_interpolation = parse_fvar_interp(a.fvar_interp);
  std::vector<std::string> repairs;
  ReadOptions ro;
  ro.split_nonmanifold = a.split;
  ro.warn = [&](const std::string& w) { repairs.push_back(w); };
  Mesh mesh = read_mesh(a.input, ro);
  for (const auto& w : repairs) std::cerr << "warning: " << w << "\n";
  // Memory (counts saturate, so -l 99 is refused too) and output size, before any refinement.
  check_refine_memory(level_from_mesh(mesh), a.level);
  check_refine_output(mesh, a.level, a.output, ext == ".ply" && a.binary);
  for (const auto& name : a.varying)
    if (!mesh.data.attribute(name))
      throw CliError("--varying: '" + name + "' is not a vertex attribute of " + a.input +
                     (mesh.data.vertex_attributes.empty() ? std::string(" (it has none)") : std::string()));
  data.varying = a.varying;
  opts.limit = a.limit;
  ProgressBar bar = ProgressBar::for_terminal("refine", "faces", a.quiet);
  opts.progress = bar.callback();
  const Polygons out = refine_uniform(mesh, a.level, opts, data);
  bar.finish();
  std::vector<char> used(out.points.size(), 0);
  for (int v : out.face_vertices) used[v] = 1;
  size_t unused = 0;
  for (char u : used) unused += !u;
  WriteOptions wo;
  wo.binary = a.binary;
  ensure_parent_dir(a.output);
  write_polygons(out, a.output, wo);
  const std::string lost = data_not_written(out.data, a.output);
  if (!lost.empty()) std::cerr << "subdiv: refine: warning: " << lost << "\n";
  if (a.json) {
    nlohmann::json j;
    j["output"] = a.output;
    j["level"] = a.level;
    j["limit"] = a.limit;
    j["vertices"] = out.points.size();
    j["faces"] = out.n_faces();
    j["crease_edges"] = out.creases.size();
    j["corners"] = out.corners.size();
    j["hole_only_vertices"] = unused;
    std::cout << j.dump(2) << "\n";
    return 0;
  }
  std::cout << "wrote " << a.output << ": level " << a.level << (a.limit ? " limit positions" : "") << ", "
            << out.points.size() << " vertices, " << out.n_faces() << " faces";
  if (!out.creases.empty() || !out.corners.empty())
    std::cout << ", " << out.creases.size() << " crease edges, " << out.corners.size() << " corners";
  if (unused) std::cout << " (" << unused << " vertices used only by hole faces, kept for Far's numbering)";
  for (const auto& c : out.data.fvar)
    std::cout << ", face-varying '" << c.name << "' (" << c.n_values() << " values)";
  if (!out.data.vertex_attributes.empty()) std::cout << ", " << out.data.vertex_attributes.size() << " vertex attributes";
  std::cout << "\n";
  return 0;
}

SUBDIV_REGISTER_COMMAND(
    refine, "refine", "Uniform Catmull-Clark refinement (optionally to limit positions)", [](CLI::App& sub) {
      auto a = std::make_shared<RefineArgs>();
      sub.add_option("input", a->input, "Input mesh (.obj, .off, .ply)")->required();
      sub.add_option("-l,--level", a->level,
                     "Refinement level K, 0..64 (default 1; refused when it cannot fit in memory)")
          ->check(CLI::Range(0, 64));
      sub.add_option("-o,--output", a->output, "Output mesh (.obj, .off, .ply)")->required();
      sub.add_flag("--limit", a->limit, "Move the last level's vertices to their exact limit positions");
      sub.add_flag("--binary", a->binary, "Binary PLY");
      sub.add_flag("--split-nonmanifold", a->split, "Make non-manifold input manifold by duplicating vertices");
      sub.add_flag("-q,--quiet", a->quiet, "No progress bar (the 'wrote' line stays)");
      sub.add_flag("--json", a->json, "Print what was written as JSON instead of the 'wrote' line");
      sub.add_option("--fvar-interp", a->fvar_interp,
                     "Face-varying (texture coordinate) interpolation: none|corners-only|corners-plus1|"
                     "corners-plus2|boundaries|all (default: the file's facevaryinginterpolateboundary tag, else all)");
      sub.add_option("--varying", a->varying,
                     "Vertex attributes (PLY property names) refined linearly; the others are refined like positions")
          ->delimiter(',');
      return [a]() { return run_refine(*a); };
    });

}  // namespace
}  // namespace subdiv::cli
