// local_level: a cropped neighbourhood of one face of a Level, for local refinement (the
// refined neighbourhood evolves exactly like the full mesh near the face).
#pragma once

#include "subdiv/refine/topology.h"

#include <vector>

namespace subdiv {

// The faces within `rings` vertex rings of face g of L, as a new level `out` (face 0 = g,
// same corner order; vertices renumbered in order of first use) with the sharpness tags
// and holes carried over, and their points Q (from P, which may be empty: then Q is too).
void crop_level(const Level& L, const VertexFaces& vf, const std::vector<Vec3>& P, int g, int rings, Level& out,
                std::vector<Vec3>& Q);

}  // namespace subdiv
