//! \file
//! limit_mask: exact limit positions of the vertices of a refined level, the points where the
//! Catmull-Clark limit surface passes through the vertices (what `subdiv refine --limit` and
//! RefineOptions::limit give: a mesh whose vertices lie on the limit surface). Positions only;
//! for derivatives, normals or points inside faces use eval/limit_eval.h.
//!
//! Where a vertex's neighbourhood is stationary (all its edges and itself smooth or
//! infinitely sharp, all incident faces quads) its limit is a closed-form mask, the same
//! masks as OpenSubdiv's Sdc::Scheme<CATMARK> limit masks:
//!   smooth, valence n:  (n^2 V + 4 sum(edge neighbours) + sum(face diagonals)) / (n (n+5))
//!                        (M. Halstead, M. Kass & T. DeRose, "Efficient, fair interpolation
//!                        using Catmull-Clark surfaces", SIGGRAPH 1993; n = 4 gives the
//!                        bicubic B-spline corner mask (1,4,1)x(1,4,1)/36)
//!   crease (2 sharp):   (4 V + a + b) / 6, the cubic B-spline limit along the crease
//!   corner:             V.
//! Elsewhere (semi-sharp creases or corners not yet decayed, non-quad faces at level 0,
//! darts, interior valence-2 vertices) the vertex is followed through further local
//! refinement of a cropped neighbourhood, which evolves exactly like the full mesh near
//! the vertex, until it becomes stationary (then the mask applies) or, for darts and
//! valence 2 where no closed form is used, until its one-ring has shrunk to rounding level.
//! Vertex indices are those of the level (Far's order, see refine.h).
#pragma once

#include "subdiv/refine/topology.h"

#include <vector>

namespace subdiv {

//! How limit_positions reached its answers (for tests and reports).
struct LimitStats {
  int closed_form = 0;  // vertices given a closed-form mask at their own level
  int followed = 0;     // vertices followed through local refinement
  int max_steps = 0;    // most local refinement steps any vertex needed
};

//! \brief out[v] = limit position of vertex v of `level` (isolated vertices stay where they are).
//! \param level    any level (level 0 of level_from_mesh or a refined one), with its tags.
//! \param options  the scheme options the level was built with (the followed vertices are
//!                 refined further with them).
//! \param points   level.n_vertices control points.
//! \param out      resized to level.n_vertices and overwritten.
//! \param stats    if not null, receives the counts of closed-form and followed vertices.
//! \pre `points` and `out` are different vectors; `level` is complete (build_edges() done).
void limit_positions(const Level& level, const SchemeOptions& options, const std::vector<Vec3>& points,
                     std::vector<Vec3>& out, LimitStats* stats = nullptr);

}  // namespace subdiv
