//! \file
//! cage_tags: the subdivision tags of a control mesh as line sets to draw over its cage, so that
//! creases and corners can be seen: semi-sharp crease edges (0 < sharpness < 10),
//! infinitely sharp ones (sharpness >= kInfiniteSharpness, mesh/mesh.h) and corner vertices
//! (vertex sharpness > 0) as small axis-aligned crosses. No GL: the viewer hands them to the
//! renderer (Renderer::set_marks) in colours of its own.
#pragma once

#include "mesh/mesh.h"
#include "render/core/surface_mesh.h"

namespace subdiv::render {

//! \brief The tagged edges and vertices of a control mesh, as segments.
struct CageTagLines {
  LineSet semi_sharp;        //!< edges with 0 < sharpness < kInfiniteSharpness
  LineSet infinitely_sharp;  //!< edges with sharpness >= kInfiniteSharpness
  LineSet corners;           //!< three axis-aligned segments through every corner vertex
  int n_semi_sharp = 0, n_infinitely_sharp = 0, n_corners = 0;
};

//! \brief The tag lines of `mesh` (in its current coordinates).
//! \param corner_size  length of each segment of a corner's cross (world units).
CageTagLines cage_tag_lines(const Mesh& mesh, double corner_size);

}  // namespace subdiv::render
