#include "render/core/scene_geometry.h"

#include "render/core/field_distribution.h"
#include "subdiv/refine/refine.h"

#include <algorithm>

namespace subdiv::render {

SceneGeometry build_scene(const Mesh& mesh, const SceneOptions& o) {
  SceneGeometry g;
  // The subdivision's own per mille, scaled to 900; the display geometry the last 100.
  ProgressFn scaled;
  if (o.progress)
    scaled = [&o](size_t done, size_t total) { o.progress(total ? 900 * done / total : 0, 1000); };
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
    lo.progress = scaled;
    LimitTessellation t = tessellate_limit(mesh, lo);
    g.surface = std::move(t.surface);
    g.wire = polygon_edges(t.grid);
    if (o.curvature) g.field_label = curvature_field_title(o.field);
    if (o.curvature && o.field_by_area) g.surface.field_by_area = limit_field_distribution(mesh, o.field);
    if (o.progress) o.progress(1000, 1000);
    return g;
  }
  RefineOptions ro;
  ro.limit = o.limit;
  ro.progress = scaled;
  Polygons drawn = o.level == 0 && !o.limit ? cage : refine_uniform(mesh, o.level, ro);
  if (o.progress) o.progress(900, 1000);
  g.surface = triangulate(drawn);
  if (o.progress) o.progress(950, 1000);
  g.wire = polygon_edges(drawn);
  if (o.progress) o.progress(1000, 1000);
  return g;
}

}  // namespace subdiv::render
