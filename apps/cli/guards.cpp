#include "apps/cli/guards.h"

#include "apps/cli/commands.h"
#include "mesh/resource.h"
#include "subdiv/refine/refine.h"
#include "subdiv/refine/topology.h"

#include <iostream>
#include <stdexcept>

namespace subdiv::cli {
namespace {

// Memory and disk checks with the command's name in front of the library's message.
void guard(const std::string& what, std::int64_t memory, std::int64_t file_bytes, const std::string& output) {
  try {
    check_memory(memory, what);
    check_output_size(file_bytes, output);
  } catch (const std::runtime_error& e) {
    throw CliError(e.what());
  }
  // Not silent: a large output is announced before the work starts.
  if (file_bytes > (std::int64_t(256) << 20))
    std::cerr << "subdiv: " << what << ": writing " << about_bytes(file_bytes) << " to " << output << "\n";
}

std::string grid_text(const char* option, int n) { return std::string(option) + " " + std::to_string(n); }

}  // namespace

std::int64_t grid_patches(const Mesh& mesh) {
  std::int64_t patches = 0;
  for (auto f : mesh.poly.faces()) {
    if (f.idx() < static_cast<int>(mesh.face_hole.size()) && mesh.face_hole[f.idx()]) continue;
    const int n = static_cast<int>(mesh.poly.valence(f));
    patches += n == 4 ? 1 : n;
  }
  return patches;
}

std::int64_t eval_grid_samples(const Mesh& mesh, int n) { return sat_mul(grid_patches(mesh), sat_mul(n, n)); }

void check_eval_grid(const Mesh& mesh, int n, const std::string& output) {
  const std::int64_t samples = eval_grid_samples(mesh, n);
  // Each sample is 16 bytes in memory and one CSV row of 29 numbers (about 600 bytes) on disk.
  guard("eval " + grid_text("--grid", n) + " (" + std::to_string(samples) + " samples)", sat_mul(samples, 16),
        sat_mul(samples, 600), output);
}

void check_tessellate_grid(const Mesh& mesh, int n, const std::string& output, bool ply) {
  const std::int64_t patches = grid_patches(mesh);
  const std::int64_t vertices = sat_mul(patches, sat_mul(n + 1, n + 1));
  const std::int64_t triangles = sat_mul(patches, sat_mul(2, sat_mul(n, n)));
  // Measured peak: about 330 bytes a vertex and 80 a triangle (tessellation, PLY fields, writer).
  const std::int64_t memory = sat_add(sat_mul(vertices, 400), sat_mul(triangles, 100));
  const std::int64_t file = sat_add(sat_mul(vertices, ply ? 100 : 70), sat_mul(triangles, 30));
  guard("tessellate " + grid_text("--grid", n) + " (" + std::to_string(triangles) + " triangles)", memory, file,
        output);
}

void check_refine_output(const Mesh& mesh, int level, const std::string& output, bool binary_ply) {
  const LevelCounts c = level_counts(level_from_mesh(mesh), level);
  // Text: up to 3 x 24 characters a vertex, "f a b c d" a face; binary PLY: 24 and 17 bytes.
  const std::int64_t file = binary_ply ? sat_add(sat_mul(c.vertices, 24), sat_mul(c.faces, 17))
                                       : sat_add(sat_mul(c.vertices, 75), sat_mul(c.face_vertices, 12));
  try {
    check_output_size(file, output);
  } catch (const std::runtime_error& e) {
    throw CliError(e.what() + std::string(" (refine -l ") + std::to_string(level) + ")");
  }
}

}  // namespace subdiv::cli
