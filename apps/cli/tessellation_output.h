// tessellation_output: what the commands that write a limit tessellation (`tessellate`,
// `curvature`) share: their options turned into TessellateOptions, and the per-vertex PLY
// fields (unit normals, curvatures, principal directions, where each vertex was evaluated,
// and the `flags` column of point_flags.h).
#pragma once

#include "apps/cli/point_flags.h"
#include "mesh/mesh_io.h"
#include "subdiv/tessellate/tessellate.h"

#include <vector>

namespace subdiv::cli {

//! \brief TessellateOptions from the command-line values.
//! \param tolerance adaptive mode: the deviation bound (used when grid <= 0)
//! \param grid      uniform mode: N x N quads per base face (or n-gon sub-face) when > 0
//! \param quads     quads instead of triangles
//! \param max_level adaptive refinement depth limit, in [1, 14]
//! \param order     samples per edge for the measured deviation, in [2, 16]
//! \throw CliError naming the option that is out of range
TessellateOptions tessellate_options(double tolerance, int grid, bool quads, int max_level, int order);

//! \brief Unit normals of a tessellation: the evaluated one, or where that is not a unit
//! vector (degenerate control geometry) the area-weighted normal of the polygons around the
//! vertex, else +z. \param degenerate set to 1 for the vertices that got a fallback.
std::vector<Vec3> unit_normals(const Tessellation& t, std::vector<char>& degenerate);

//! \brief The PLY vertex scalars nx ny nz K H k1 k2 d1x..d2z face u v flags (curvatures
//! clamped to the float range; nan only where flagged). \param counts if given, the flags
//! are counted into it.
std::vector<PlyScalar> tessellation_fields(const Tessellation& t, FlagCounts* counts = nullptr);

}  // namespace subdiv::cli
