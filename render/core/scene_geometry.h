// scene_geometry: what to draw for a control mesh: the surface at a refinement level (or
// its limit positions, or the exact limit tessellation with curvature), the control cage
// and the wireframe of the drawn polygons.
#pragma once

#include "mesh/mesh.h"
#include "render/core/limit_tessellation.h"
#include "render/core/surface_mesh.h"

#include <string>

namespace subdiv::render {

struct SceneOptions {
  int level = 2;           // uniform Catmull-Clark refinement steps (0 = the cage itself)
  bool limit = false;      // move the level's vertices to their limit positions
  bool curvature = false;  // exact limit tessellation with a curvature field instead
  CurvatureField field = CurvatureField::Mean;
  int grid = 0;  // curvature: samples per face edge (0: max(8, 2^level))
  // Curvature: also the field's distribution over the limit surface by area
  // (SurfaceMesh::field_by_area), for the automatic colour range.
  bool field_by_area = true;
  // > 0: adaptive limit tessellation (subdiv/tessellate/tessellate.h) to this deviation, relative to
  // the control bounding-box diagonal, instead of `level`; normals and curvature exact.
  double tolerance = 0.0;
  // The exact limit tessellation (positions and normals from the limit evaluator) at
  // max(8, 2^level) (or `grid`) samples per face edge, without a field: what PRT lights.
  bool exact_limit = false;
  // Reports per mille (total 1000) of the build: the refinement or the tessellation to 900,
  // the display geometry (triangles, normals, wire) to 1000.
  ProgressFn progress{};
};

struct SceneGeometry {
  SurfaceMesh surface;
  LineSet cage, wire;
  std::string field_label;  // set when surface.field holds curvature: curvature_field_title
};

SceneGeometry build_scene(const Mesh& mesh, const SceneOptions& opts);

}  // namespace subdiv::render
