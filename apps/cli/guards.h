// guards: what a command estimates before it starts a loop whose length comes from an option
// (levels, grids): element counts with saturating arithmetic (mesh/resource.h), the memory
// the run needs against memory_budget() (--max-memory or MemAvailable) and the output file's
// size against the free disk space. Each check throws CliError with the estimate in the message.
#pragma once

#include "mesh/mesh.h"

#include <cstdint>
#include <string>

namespace subdiv::cli {

// Patches a per-face grid covers: 1 per quad, n per n-gon (hole faces are not evaluated).
std::int64_t grid_patches(const Mesh& mesh);

// `eval --grid N`: N^2 samples per patch; memory for the sample list, output ~600 bytes a row.
void check_eval_grid(const Mesh& mesh, int n, const std::string& output);
std::int64_t eval_grid_samples(const Mesh& mesh, int n);

// `tessellate --grid N` (and curvature's): (N+1)^2 vertices and 2 N^2 triangles per patch.
void check_tessellate_grid(const Mesh& mesh, int n, const std::string& output, bool ply);

// `refine -l K`: the refined level's file (the memory is checked by refine_uniform itself).
void check_refine_output(const Mesh& mesh, int level, const std::string& output, bool binary_ply);

}  // namespace subdiv::cli
