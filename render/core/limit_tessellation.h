// limit_tessellation: the exact limit surface as render draws it, built by
// subdiv::tessellate (subdiv/tessellate/tessellate.h): Uniform (N x N per base face / n-gon sub-face)
// or Adaptive (to a tolerance), exact normals and, optionally, one curvature field per vertex
// (any of subdiv/tessellate/curvature_field.h's CurvatureField).
//
// One tessellate() call in TessPrimitive::Quads: its polygons (regular cells as quads,
// transition cells as triangle fans) are the wireframe `grid`; the surface splits every quad
// along its shorter diagonal (as TessPrimitive::Triangles does). Vertices are shared between
// neighbouring faces (evaluated once, crack-free by construction).
//
// At an extraordinary vertex the curvature is undefined (NaN in the Tessellation); render
// gives such a vertex the mean of the finite values of its neighbours in the output
// triangles (0 when none is finite), so the colour there continues its surroundings.
#pragma once

#include "mesh/mesh.h"
#include "render/core/surface_mesh.h"
#include "subdiv/tessellate/curvature_field.h"

#include <string>

namespace subdiv::render {

struct LimitTessellation {
  SurfaceMesh surface;            // field = the chosen curvature (empty when none was asked)
  Polygons grid;                  // the same vertices as quads / transition fans (wireframe overlay)
  size_t ev_vertices_filled = 0;  // vertices whose undefined field value was filled
};

struct LimitTessOptions {
  // > 0: adaptive tessellation to this deviation, relative to the control bounding-box
  // diagonal; otherwise uniform with samples_per_edge (>= 1) segments per base-face edge.
  double tolerance = 0.0;
  int samples_per_edge = 8;
  bool curvature = true;  // fill surface.field with `field`
  CurvatureField field = CurvatureField::Mean;
  ProgressFn progress{};  // the tessellation's (TessellateOptions::progress, per mille)
};

LimitTessellation tessellate_limit(const Mesh& mesh, const LimitTessOptions& opts);
// Uniform, with the curvature field.
LimitTessellation tessellate_limit(const Mesh& mesh, int samples_per_edge, CurvatureField field);

// Fill the NaN entries of `field` (one value per vertex of `triangles`) with the mean of
// the finite values of their triangle neighbours (0 when none); returns how many were filled.
size_t fill_undefined_from_neighbours(std::vector<float>& field, const std::vector<std::uint32_t>& triangles);

}  // namespace subdiv::render
