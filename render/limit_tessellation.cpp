#include "render/limit_tessellation.h"

#include "subdiv/differential.h"
#include "subdiv/limit_eval.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <cctype>
#include <stdexcept>

namespace subdiv::render {

CurvatureField parse_curvature_field(const std::string& name) {
  std::string n = name;
  std::transform(n.begin(), n.end(), n.begin(), [](unsigned char c) { return std::tolower(c); });
  if (n == "mean" || n == "h") return CurvatureField::Mean;
  if (n == "gaussian" || n == "gauss" || n == "k") return CurvatureField::Gaussian;
  if (n == "k1" || n == "max") return CurvatureField::K1;
  if (n == "k2" || n == "min") return CurvatureField::K2;
  throw std::invalid_argument("unknown curvature field '" + name + "' (mean, gaussian, k1, k2)");
}

std::string curvature_field_label(CurvatureField f) {
  switch (f) {
    case CurvatureField::Mean: return "mean curvature H";
    case CurvatureField::Gaussian: return "Gaussian curvature K";
    case CurvatureField::K1: return "max principal curvature k1";
    case CurvatureField::K2: return "min principal curvature k2";
  }
  return "curvature";
}

#ifndef SUBDIV_HAVE_LIMIT_EVAL
LimitTessellation tessellate_limit(const Mesh&, int, CurvatureField) {
  throw std::runtime_error("curvature shading needs the exact limit evaluator (subdiv/limit_eval), which is not built yet");
}
#else
static float field_value(const Differential& d, CurvatureField f) {
  switch (f) {
    case CurvatureField::Mean: return float(d.H);
    case CurvatureField::Gaussian: return float(d.K);
    case CurvatureField::K1: return float(d.k1);
    case CurvatureField::K2: return float(d.k2);
  }
  return 0.0f;
}

namespace {
struct Tile {
  int face;
  double u0, v0, size;  // parameter square [u0, u0 + size] x [v0, v0 + size]
};
}  // namespace

LimitTessellation tessellate_limit(const Mesh& mesh, int n, CurvatureField field) {
  n = std::max(n, 1);
  LimitEvaluator eval(mesh);
  std::vector<Tile> tiles;
  for (int f = 0; f < eval.n_faces(); ++f) {
    if (eval.face_method(f) == FaceMethod::Hole) continue;
    int k = eval.face_size(f);
    if (k == 4) {
      tiles.push_back({f, 0.0, 0.0, 1.0});
      continue;
    }
    int udim = k == 3 ? 2 : (k <= 9 ? 3 : 1 + int(std::sqrt(double(k - 1))));
    for (int s = 0; s < k; ++s) tiles.push_back({f, double(s % udim), double(s / udim), 0.5});
  }
  const size_t per_tile = size_t(n + 1) * (n + 1);
  LimitTessellation out;
  SurfaceMesh& m = out.surface;
  m.positions.resize(tiles.size() * per_tile);
  m.normals.resize(m.positions.size());
  m.field.resize(m.positions.size());
  const double inset = 1e-7;
  tbb::parallel_for(size_t(0), tiles.size(), [&](size_t t) {
    const Tile& tile = tiles[t];
    for (int j = 0; j <= n; ++j)
      for (int i = 0; i <= n; ++i) {
        double a = double(i) / n, b = double(j) / n;
        double u = tile.u0 + tile.size * a, v = tile.v0 + tile.size * b;
        LimitPoint p = eval.evaluate(tile.face, u, v);
        if (p.at_ev) {
          // Curvature is undefined exactly at an EV: step inside the tile.
          double du = (a < 0.5 ? inset : -inset) * tile.size, dv = (b < 0.5 ? inset : -inset) * tile.size;
          p = eval.evaluate(tile.face, u + du, v + dv);
        }
        Differential d = differential(p);
        size_t idx = t * per_tile + size_t(j) * (n + 1) + i;
        m.positions[idx] = glm::vec3(float(p.P[0]), float(p.P[1]), float(p.P[2]));
        m.normals[idx] = glm::vec3(float(d.normal[0]), float(d.normal[1]), float(d.normal[2]));
        m.field[idx] = field_value(d, field);
      }
  });
  m.triangles.reserve(tiles.size() * size_t(n) * n * 6);
  Polygons& g = out.grid;
  g.points.reserve(m.positions.size());
  for (const auto& p : m.positions) g.points.push_back({p.x, p.y, p.z});
  for (size_t t = 0; t < tiles.size(); ++t)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        std::uint32_t a = std::uint32_t(t * per_tile + size_t(j) * (n + 1) + i), b = a + 1, c = a + n + 2, d = a + n + 1;
        m.triangles.insert(m.triangles.end(), {a, b, c, a, c, d});
        g.add_face({int(a), int(b), int(c), int(d)});
      }
  return out;
}
#endif

}  // namespace subdiv::render
