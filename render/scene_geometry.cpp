#include "render/scene_geometry.h"

#include "subdiv/refine.h"
#include "subdiv/tessellate.h"

#include <cmath>

#include <algorithm>

namespace subdiv::render {

SceneGeometry build_scene(const Mesh& mesh, const SceneOptions& o) {
  SceneGeometry g;
  Polygons cage = to_polygons(mesh);
  g.cage = polygon_edges(cage);
  if (o.tolerance > 0.0) {
    LimitEvaluator eval(mesh);
    TessellateOptions to;
    to.mode = TessMode::Adaptive;
    to.tolerance = o.tolerance;
    Tessellation t = tessellate(mesh, eval, to);
    g.surface = triangulate(t.polygons);
    for (size_t i = 0; i < t.normal.size() && i < g.surface.normals.size(); ++i)
      g.surface.normals[i] = glm::vec3(float(t.normal[i][0]), float(t.normal[i][1]), float(t.normal[i][2]));
    if (o.curvature) {
      const std::vector<double>* f = o.field == CurvatureField::Mean       ? &t.H
                                     : o.field == CurvatureField::Gaussian ? &t.K
                                     : o.field == CurvatureField::K1       ? &t.k1
                                                                           : &t.k2;
      g.surface.field.resize(f->size());
      for (size_t i = 0; i < f->size(); ++i) g.surface.field[i] = std::isfinite((*f)[i]) ? float((*f)[i]) : 0.0f;
      g.field_label = curvature_field_label(o.field);
    }
    g.wire = polygon_edges(t.polygons);
    return g;
  }
  if (o.curvature) {
    int n = o.grid > 0 ? o.grid : std::max(8, 1 << std::clamp(o.level, 0, 6));
    LimitTessellation t = tessellate_limit(mesh, n, o.field);
    g.surface = std::move(t.surface);
    g.wire = polygon_edges(t.grid);
    g.field_label = curvature_field_label(o.field);
    return g;
  }
  Polygons drawn = o.level == 0 && !o.limit ? cage : refine_uniform(mesh, o.level, RefineOptions{o.limit});
  g.surface = triangulate(drawn);
  g.wire = polygon_edges(drawn);
  return g;
}

}  // namespace subdiv::render
