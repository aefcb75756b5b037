#include "render/core/limit_tessellation.h"

#include "subdiv/eval/limit_eval.h"
#include "subdiv/tessellate/tessellate.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <stdexcept>

namespace subdiv::render {

size_t fill_undefined_from_neighbours(std::vector<float>& field, const std::vector<std::uint32_t>& triangles) {
  std::vector<size_t> undefined;
  for (size_t i = 0; i < field.size(); ++i)
    if (std::isnan(field[i])) undefined.push_back(i);
  if (undefined.empty()) return 0;
  // Sum and count of the finite neighbour values of each undefined vertex (each triangle
  // edge contributes its other end; a neighbour shared by two triangles counts twice, which
  // weights it by the triangles it shares with the vertex).
  std::vector<double> sum(field.size(), 0.0);
  std::vector<int> count(field.size(), 0);
  for (size_t t = 0; t + 2 < triangles.size(); t += 3)
    for (int k = 0; k < 3; ++k) {
      std::uint32_t a = triangles[t + k], b = triangles[t + (k + 1) % 3];
      if (std::isnan(field[a]) && std::isfinite(field[b])) sum[a] += field[b], ++count[a];
      if (std::isnan(field[b]) && std::isfinite(field[a])) sum[b] += field[a], ++count[b];
    }
  for (size_t i : undefined) field[i] = count[i] > 0 ? float(sum[i] / count[i]) : 0.0f;
  return undefined.size();
}

LimitTessellation tessellate_limit(const Mesh& mesh, const LimitTessOptions& o) {
  LimitEvaluator eval(mesh);
  TessellateOptions to;
  if (o.tolerance > 0.0) {
    to.mode = TessMode::Adaptive;
    to.tolerance = o.tolerance;
  } else {
    to.mode = TessMode::Uniform;
    to.grid = std::max(o.samples_per_edge, 1);
    to.measure_samples = 0;  // no dense deviation check: render does not report it
  }
  to.primitive = TessPrimitive::Quads;
  to.fields = true;  // normals (and curvature)
  to.progress = o.progress;
  Tessellation t = tessellate(mesh, eval, to);
  const std::vector<double> f =
      o.curvature ? curvature_values(t, o.field) : std::vector<double>{};  // before the move below

  LimitTessellation out;
  out.grid = std::move(t.polygons);
  const Polygons& g = out.grid;
  // Quads split along the shorter diagonal (TessPrimitive::Triangles' rule), others fanned.
  out.surface = triangulate(g, QuadSplit::ShorterDiagonal);
  SurfaceMesh& m = out.surface;
  // Exact limit normals; area-weighted ones (triangulate's) only where the exact one is not finite.
  for (size_t i = 0; i < t.normal.size() && i < m.normals.size(); ++i) {
    const Vec3& n = t.normal[i];
    if (std::isfinite(n[0]) && std::isfinite(n[1]) && std::isfinite(n[2]))
      m.normals[i] = glm::vec3(float(n[0]), float(n[1]), float(n[2]));
  }
  if (o.curvature) {
    m.field_signed = curvature_field_signed(o.field);
    m.field.resize(f.size());
    for (size_t i = 0; i < f.size(); ++i) m.field[i] = float(f[i]);  // +-inf (saturated) kept: clamped by the map
    // Undefined at EVs (NaN): the mean of the finite neighbours in the output triangles.
    out.ev_vertices_filled = fill_undefined_from_neighbours(m.field, m.triangles);
  }
  return out;
}

LimitTessellation tessellate_limit(const Mesh& mesh, int samples_per_edge, CurvatureField field) {
  LimitTessOptions o;
  o.samples_per_edge = samples_per_edge;
  o.field = field;
  return tessellate_limit(mesh, o);
}

}  // namespace subdiv::render
