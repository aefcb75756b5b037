// point_flags: the `flags` column of `eval` CSVs and `tessellate`/`curvature` PLYs, so that no
// value in an output file is nan, inf or meaningless without the file saying so. A bit mask:
//   1  EV point: an extraordinary vertex; derivatives and curvature are undefined there (nan),
//      the normal is the limit normal from the tangent masks
//   2  degenerate normal: du x dv = 0 off an EV (degenerate control geometry); the normal written
//      is a fallback (the control face's, else +z), the curvature is 0 and not meaningful
//   4  overflow: some curvature saturated (its true magnitude exceeds the double range)
//   8  not converged: evaluated approximately (LimitPoint::exact false; the error bound applies)
#pragma once

#include "mesh/mesh.h"

#include <array>
#include <cmath>
#include <cstdint>
#include <string>

namespace subdiv::cli {

enum PointFlag : int { kFlagEv = 1, kFlagDegenerateNormal = 2, kFlagOverflow = 4, kFlagApproximate = 8 };

// Counts per flag for the command's summary line, e.g. "3 EV points, 1 approximate" ("" if none).
struct FlagCounts {
  std::array<std::int64_t, 4> n{};
  void add(int flags) {
    for (int b = 0; b < 4; ++b) n[b] += (flags >> b) & 1;
  }
  std::string summary() const {
    static const char* names[4] = {"EV points", "degenerate normals", "overflowed curvatures", "approximate"};
    std::string s;
    for (int b = 0; b < 4; ++b)
      if (n[b]) s += (s.empty() ? "" : ", ") + std::to_string(n[b]) + " " + names[b];
    return s;
  }
};

// Unit Newell normal of base face F (0, 0, 1 when the polygon has no area).
inline Vec3 face_fallback_normal(const Mesh& mesh, int f) {
  std::vector<Vec3> p;
  for (auto v : mesh.poly.fv_range(mesh.poly.face_handle(f))) p.push_back(mesh.poly.point(v));
  const Vec3 n = newell_vector(int(p.size()), [&](int i) -> const Vec3& { return p[size_t(i)]; });
  const double len = n.norm();
  return len > 0 && std::isfinite(len) ? n / len : Vec3(0, 0, 1);
}

}  // namespace subdiv::cli
