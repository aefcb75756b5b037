#include "mesh/primitives.h"

#include <array>
#include <cmath>
#include <cstdint>
#include <map>
#include <vector>

namespace subdiv {

namespace {
Mesh quad_cube(int k, bool project) {
  Mesh m;
  std::map<std::array<int, 3>, PolyMesh::VertexHandle> verts;
  auto vid = [&](int x, int y, int z) {
    auto it = verts.find({x, y, z});
    if (it != verts.end()) return it->second;
    Vec3 p(2.0 * x / k - 1, 2.0 * y / k - 1, 2.0 * z / k - 1);
    return verts[{x, y, z}] = m.poly.add_vertex(project ? p.normalized() : p);
  };
  for (int axis = 0; axis < 3; ++axis)
    for (int side = 0; side < 2; ++side)
      for (int i = 0; i < k; ++i)
        for (int j = 0; j < k; ++j) {
          auto P = [&](int a, int b) {
            int c[3];
            c[axis] = side ? k : 0;
            c[(axis + 1) % 3] = a;
            c[(axis + 2) % 3] = b;
            return vid(c[0], c[1], c[2]);
          };
          // Braced lists run P left to right, so vertices are numbered in the order they
          // first appear here, whatever order a compiler gives function arguments.
          using Quad = std::array<PolyMesh::VertexHandle, 4>;
          const Quad q = side ? Quad{P(i, j), P(i + 1, j), P(i + 1, j + 1), P(i, j + 1)}
                              : Quad{P(i, j), P(i, j + 1), P(i + 1, j + 1), P(i + 1, j)};
          m.poly.add_face(q.data(), q.size());
        }
  m.sync_tags();
  return m;
}
}  // namespace

Mesh make_quad_sphere(int k) { return quad_cube(k, true); }
Mesh make_box_grid(int k) { return quad_cube(k, false); }

Mesh make_tube(int around, int along, double radius, double half_height) {
  Mesh m;
  std::vector<PolyMesh::VertexHandle> vh;
  for (int j = 0; j <= along; ++j)
    for (int i = 0; i < around; ++i) {
      const double a = 2 * M_PI * i / around;
      vh.push_back(m.poly.add_vertex(
          Vec3(radius * std::cos(a), radius * std::sin(a), -half_height + 2 * half_height * j / along)));
    }
  for (int j = 0; j < along; ++j)
    for (int i = 0; i < around; ++i) {
      const int i1 = (i + 1) % around;
      m.poly.add_face(vh[j * around + i], vh[j * around + i1], vh[(j + 1) * around + i1], vh[(j + 1) * around + i]);
    }
  m.sync_tags();
  return m;
}

Mesh make_torus(int major, int minor, double R, double r) {
  Mesh m;
  std::vector<PolyMesh::VertexHandle> vh;
  for (int i = 0; i < major; ++i)
    for (int j = 0; j < minor; ++j) {
      const double a = 2 * M_PI * i / major, b = 2 * M_PI * j / minor;
      const double rho = R + r * std::cos(b);
      vh.push_back(m.poly.add_vertex(Vec3(rho * std::cos(a), rho * std::sin(a), r * std::sin(b))));
    }
  for (int i = 0; i < major; ++i)
    for (int j = 0; j < minor; ++j) {
      const int i1 = (i + 1) % major, j1 = (j + 1) % minor;
      m.poly.add_face(vh[i * minor + j], vh[i1 * minor + j], vh[i1 * minor + j1], vh[i * minor + j1]);
    }
  m.sync_tags();
  return m;
}

Mesh make_star_disk(int n, int k, StarDiskShape shape, const Vec3& ex, const Vec3& ey) {
  Mesh mesh;
  PolyMesh& m = mesh.poly;
  std::uint64_t state = 0x9e3779b97f4a7c15ull * static_cast<std::uint64_t>(n);
  auto noise = [&state]() {  // deterministic, in [-1, 1)
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    return static_cast<double>(state >> 11) / 4503599627370496.0 - 1.0;
  };
  auto place = [&](double x, double y) {
    Vec3 p = x * ex + y * ey;
    const double jitter = 0.04 * std::min(1.0, 6.0 / n);  // thin sectors at high valence
    if (x != 0 || y != 0) p += jitter * (noise() * ex + noise() * ey);
    if (shape == StarDiskShape::Generic) {
      double h = 0.3 * x - 0.2 * y + 0.25 * x * x + 0.15 * x * y - 0.1 * y * y + 0.05 * x * x * y;
      p += (h + 0.08 * noise()) * OpenMesh::cross(ex, ey);
    }
    return m.add_vertex(p);
  };
  auto dir = [n](int j) { return std::array<double, 2>{std::cos(2 * M_PI * j / n), std::sin(2 * M_PI * j / n)}; };
  PolyMesh::VertexHandle centre = place(0, 0);
  // spoke[j][s], s = 1..k; inner[j][s][t], s, t = 1..k
  std::vector<std::vector<PolyMesh::VertexHandle>> spoke(n, std::vector<PolyMesh::VertexHandle>(k + 1));
  std::vector<std::vector<std::vector<PolyMesh::VertexHandle>>> inner(
      n, std::vector<std::vector<PolyMesh::VertexHandle>>(k + 1, std::vector<PolyMesh::VertexHandle>(k + 1)));
  for (int j = 0; j < n; ++j)
    for (int s = 1; s <= k; ++s) spoke[j][s] = place(s * dir(j)[0], s * dir(j)[1]);
  for (int j = 0; j < n; ++j)
    for (int s = 1; s <= k; ++s)
      for (int t = 1; t <= k; ++t) {
        auto a = dir(j), b = dir(j + 1);
        inner[j][s][t] = place(s * a[0] + t * b[0], s * a[1] + t * b[1]);
      }
  auto vid = [&](int j, int s, int t) {
    if (s == 0 && t == 0) return centre;
    if (t == 0) return spoke[j][s];
    if (s == 0) return spoke[(j + 1) % n][t];
    return inner[j][s][t];
  };
  for (int j = 0; j < n; ++j)
    for (int s = 0; s < k; ++s)
      for (int t = 0; t < k; ++t) m.add_face(vid(j, s, t), vid(j, s + 1, t), vid(j, s + 1, t + 1), vid(j, s, t + 1));
  mesh.sync_tags();
  return mesh;
}

}  // namespace subdiv
