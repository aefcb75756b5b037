// tessellation_output: what `tessellate` and `curvature` share (tessellation_output.h).
#include "apps/cli/tessellation_output.h"

#include "apps/cli/commands.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace subdiv::cli {

TessellateOptions tessellate_options(double tolerance, int grid, bool quads, int max_level, int order) {
  TessellateOptions o;
  if (grid > 0) {
    o.mode = TessMode::Uniform;
    o.grid = grid;
  } else {
    if (!(tolerance > 0) || !std::isfinite(tolerance)) throw CliError("--tolerance must be > 0");
    o.mode = TessMode::Adaptive;
    o.tolerance = tolerance;
  }
  if (max_level < 1 || max_level > 14) throw CliError("--max-level must be in [1, 14]");
  if (order < 2 || order > 16) throw CliError("--measure-order must be in [2, 16]");
  o.max_level = max_level;
  o.measure_samples = order;
  o.primitive = quads ? TessPrimitive::Quads : TessPrimitive::Triangles;
  return o;
}

// Unit normals: the evaluated one, or where it is not a unit vector (degenerate control
// geometry) the area-weighted normal of the polygons around the vertex, else +z.
std::vector<Vec3> unit_normals(const Tessellation& t, std::vector<char>& degenerate) {
  const size_t n = t.n_vertices();
  std::vector<Vec3> normal(t.normal.begin(), t.normal.end());
  degenerate.assign(n, 0);
  bool any = false;
  for (size_t i = 0; i < n; ++i)
    if (!(std::abs(normal[i].norm() - 1) < 1e-6)) degenerate[i] = 1, any = true;
  if (!any) return normal;
  const Polygons& P = t.polygons;
  std::vector<Vec3> sum(n, Vec3(0, 0, 0));
  for (size_t f = 0; f < P.n_faces(); ++f) {
    const int b = P.face_offsets[f], m = P.face_size(f);
    const auto& o = P.points[P.face_vertices[b]];
    Vec3 area(0, 0, 0);
    for (int k = 1; k + 1 < m; ++k) {
      const auto& p = P.points[P.face_vertices[b + k]];
      const auto& q = P.points[P.face_vertices[b + k + 1]];
      area += OpenMesh::cross(Vec3(p[0] - o[0], p[1] - o[1], p[2] - o[2]), Vec3(q[0] - o[0], q[1] - o[1], q[2] - o[2]));
    }
    for (int k = 0; k < m; ++k)
      if (degenerate[P.face_vertices[b + k]]) sum[P.face_vertices[b + k]] += area;
  }
  for (size_t i = 0; i < n; ++i)
    if (degenerate[i]) {
      const double len = sum[i].norm();
      normal[i] = len > 0 && std::isfinite(len) ? sum[i] / len : Vec3(0, 0, 1);
    }
  return normal;
}

std::vector<PlyScalar> tessellation_fields(const Tessellation& t, FlagCounts* counts) {
  auto clamp_f = [](double x) {  // overflowed curvature: to the float range; NaN (at EVs) kept, flagged
    const double m = std::numeric_limits<float>::max();
    return std::isnan(x) ? x : std::clamp(x, -m, m);
  };
  std::vector<PlyScalar> s;
  const size_t n = t.n_vertices();
  auto add = [&](const char* name, bool as_float, auto get) {
    PlyScalar p{name, std::vector<double>(n), as_float};
    for (size_t i = 0; i < n; ++i) p.values[i] = get(i);
    s.push_back(std::move(p));
  };
  std::vector<char> degenerate;
  const std::vector<Vec3> normal = unit_normals(t, degenerate);
  for (int c = 0; c < 3; ++c) add(c == 0 ? "nx" : c == 1 ? "ny" : "nz", true, [&](size_t i) { return normal[i][c]; });
  add("K", true, [&](size_t i) { return clamp_f(t.K[i]); });
  add("H", true, [&](size_t i) { return clamp_f(t.H[i]); });
  add("k1", true, [&](size_t i) { return clamp_f(t.k1[i]); });
  add("k2", true, [&](size_t i) { return clamp_f(t.k2[i]); });
  const char* d1[3] = {"d1x", "d1y", "d1z"};
  const char* d2[3] = {"d2x", "d2y", "d2z"};
  for (int c = 0; c < 3; ++c) add(d1[c], true, [&](size_t i) { return t.dir1[i][c]; });
  for (int c = 0; c < 3; ++c) add(d2[c], true, [&](size_t i) { return t.dir2[i][c]; });
  add("face", false, [&](size_t i) { return double(t.face[i]); });
  add("u", false, [&](size_t i) { return t.u[i]; });
  add("v", false, [&](size_t i) { return t.v[i]; });
  auto flag_of = [&](size_t i) {
    const bool undefined = i < t.at_ev.size() && t.at_ev[i];
    return (undefined || std::isnan(t.K[i]) ? kFlagEv : 0) | (degenerate[i] ? kFlagDegenerateNormal : 0) |
           (i < t.overflow.size() && t.overflow[i] ? kFlagOverflow : 0) |
           (i < t.approximate.size() && t.approximate[i] ? kFlagApproximate : 0);
  };
  add("flags", true, [&](size_t i) { return double(flag_of(i)); });
  if (counts)
    for (size_t i = 0; i < n; ++i) counts->add(flag_of(i));
  return s;
}

}  // namespace subdiv::cli
