// sharp_patch: regular Catmull-Clark patches at boundaries and at infinitely sharp creases
// and corners, as bicubic B-splines with phantom control points.
//
// A quad face f of a Level is a regular sharp patch when no edge at its corners and none of
// its corners is semi-sharp, and every corner is one of
//   smooth:  interior, four quads around it, no sharp edge, not sharp;
//   crease:  not sharp, exactly two infinitely sharp incident edges (boundary edges count,
//            the Level tags them infinite), one of them an edge of f, and the sector of f
//            between them two quads (the crease runs straight through the corner);
//   corner:  both edges of f at it infinitely sharp, f alone in its sector, and the vertex
//            rule Corner (infinitely sharp vertex, or three or more sharp edges).
// Then the limit over f is the uniform bicubic B-spline of a 4x4 grid whose points beyond
// a sharp edge of f are the linear extrapolations 2 P(on edge) - P(inner) (beyond a corner:
// extrapolated both ways). Proof sketch: on such a grid the tensor B-spline rules reduce
// to the crease rules on the sharp row (curve rule (1, 6, 1)/8, edge midpoints; a corner
// stays fixed), and B-spline subdivision keeps the extrapolated rows linear, so the grid
// refines into the same kind of grids forever. This is how OpenSubdiv builds its regular
// boundary patches (Far::PatchTableFactory, boundary masks of the regular B-spline basis).
// Only the rules at f's corners and the edges at them enter, so sharpness further out
// does not matter; hole faces around f do not change the refinement of its points.
#pragma once

#include "subdiv/refine/topology.h"

#include <array>

namespace subdiv {

// If face f of L (with vf = L's vertex-face map) is a regular sharp patch (or a regular
// smooth one), fills `grid` (bspline_patch.h order: row j along v, column i along u; f's
// corners 0, 1, 2, 3 at grid points 5, 6, 10, 9) from the points P and returns true.
bool regular_sharp_grid(const Level& L, const VertexFaces& vf, int f, const Vec3* P, std::array<Vec3, 16>& grid);

// Corner vertex `v` of a quad face f of L (corner index k) never becomes regular under
// refinement: all faces around it are quads, every edge at it and the vertex itself are
// smooth or infinitely sharp, and its configuration is not one of the three regular ones
// above (an extraordinary vertex of the limit surface). Semi-sharp tags still decaying
// return false.
bool stationary_irregular_corner(const Level& L, const VertexFaces& vf, int f, int k);

// Corner k of quad f is one of the three regular configurations (smooth, crease, corner).
bool regular_corner(const Level& L, const VertexFaces& vf, int f, int k);

}  // namespace subdiv
