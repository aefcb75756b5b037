// primitives: control meshes generated in code, for benchmarks and examples.
#pragma once

#include "mesh/mesh.h"

namespace subdiv {

// Quad sphere: the cube [-1,1]^3 with each face split k x k, every vertex projected to the
// unit sphere; 6 k^2 quads, closed, counter-clockwise seen from outside, 8 extraordinary
// vertices of valence 3 at the cube corners. k = 64 gives the 24,576-face benchmark sphere.
// Vertices are numbered in the order the faces (axis x, y, z; side -, +; rows) first use them.
Mesh make_quad_sphere(int k);

}  // namespace subdiv
