// refine: uniform Catmull-Clark refinement, our own implementation, matching OpenSubdiv
// Far (TopologyRefiner::RefineUniform + PrimvarRefiner::Interpolate) for the options the
// mesh's tags ask for: n-gons, boundary interpolation, infinitely sharp and semi-sharp
// creases (uniform and Chaikin), corners, holes.
#pragma once

#include "mesh/mesh.h"

namespace subdiv {

struct RefineOptions {
  bool limit = false;  // move the last level's vertices to their exact limit positions
};

// Refine `levels` times (0 allowed: with limit=true that gives the control vertices' limit
// positions). Returns the last level as Polygons: hole faces omitted, the remaining
// sharpness of creases/corners carried as tags. Throws std::runtime_error (one line) when
// the output would not fit in available memory.
Polygons refine_uniform(const Mesh& mesh, int levels, const RefineOptions& opts = {});

}  // namespace subdiv
