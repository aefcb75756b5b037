#include "render/core/scene_geometry.h"

#include "subdiv/refine/refine.h"

#include <algorithm>

namespace subdiv::render {

SceneGeometry build_scene(const Mesh& mesh, const SceneOptions& o) {
  SceneGeometry g;
  Polygons cage = to_polygons(mesh);
  g.cage = polygon_edges(cage);
  if (o.tolerance > 0.0 || o.curvature || o.exact_limit) {
    // The exact limit surface through subdiv::tessellate: adaptive to the tolerance, or a
    // uniform grid of max(8, 2^level) (or `grid`) samples per face edge for curvature.
    LimitTessOptions lo;
    lo.tolerance = o.tolerance;
    lo.samples_per_edge = o.grid > 0 ? o.grid : std::max(8, 1 << std::clamp(o.level, 0, 6));
    lo.curvature = o.curvature;
    lo.field = o.field;
    LimitTessellation t = tessellate_limit(mesh, lo);
    g.surface = std::move(t.surface);
    g.wire = polygon_edges(t.grid);
    if (o.curvature) g.field_label = curvature_field_label(o.field);
    return g;
  }
  Polygons drawn = o.level == 0 && !o.limit ? cage : refine_uniform(mesh, o.level, RefineOptions{o.limit});
  g.surface = triangulate(drawn);
  g.wire = polygon_edges(drawn);
  return g;
}

}  // namespace subdiv::render
