// primitives: control meshes generated in code, for benchmarks and examples.
#pragma once

#include "mesh/mesh.h"

namespace subdiv {

// Quad sphere: the cube [-1,1]^3 with each face split k x k, every vertex projected to the
// unit sphere; 6 k^2 quads, closed, counter-clockwise seen from outside, 8 extraordinary
// vertices of valence 3 at the cube corners. k = 64 gives the 24,576-face benchmark sphere.
// Vertices are numbered in the order the faces (axis x, y, z; side -, +; rows) first use them.
Mesh make_quad_sphere(int k);

// A disk of quads around one interior vertex of valence n: n sectors, each a k x k grid,
// sector j spanned by the spokes at angles 2 pi j/n and 2 pi (j+1)/n. All other interior
// vertices have valence 4. Face 0 is the sector-0 face at the centre, corner 0 the EV.
// Generic adds a non-symmetric height field and deterministic noise (every eigenmode is
// excited); the planar shapes lie in the plane spanned by `ex`, `ey`.
// (The EV tests and the accuracy sweep, bench/accuracy_chart_bench, use the same disks.)
enum class StarDiskShape { PlanarJittered, Generic };
Mesh make_star_disk(int n, int k, StarDiskShape shape, const Vec3& ex = Vec3(1, 0, 0), const Vec3& ey = Vec3(0, 1, 0));

// Fairing cages (optimize/ tests, benchmarks and examples).
// Open tube: `around` x `along` quads on the cylinder of radius `radius` about the z axis
// between z = -half_height and z = +half_height; vertex (i around, j along) is j * around + i,
// so ring j = 0 is the bottom boundary and ring `along` the top one. Faces face outwards.
Mesh make_tube(int around, int along, double radius, double half_height);
// Torus about the z axis: `major` x `minor` quads, centre-line radius R, tube radius r;
// vertex (i along the centre line, j around the tube) is i * minor + j; every vertex valence 4.
Mesh make_torus(int major, int minor, double R, double r);
// The cube [-1,1]^3 with each face split k x k, not projected (make_quad_sphere's topology and
// vertex order): 6 k^2 flat quads, 8 EVs of valence 3.
Mesh make_box_grid(int k);

}  // namespace subdiv
