#include "render/core/primitive_shapes.h"

#include <cmath>

namespace subdiv::render {

Polygons uv_sphere(const Vec3& c, double r, int rings, int segments) {
  Polygons p;
  p.points.push_back({c[0], c[1] + r, c[2]});  // north pole: 0
  for (int i = 1; i < rings; ++i) {
    double theta = M_PI * i / rings;
    for (int j = 0; j < segments; ++j) {
      double phi = 2.0 * M_PI * j / segments;
      p.points.push_back({c[0] + r * std::sin(theta) * std::sin(phi), c[1] + r * std::cos(theta),
                          c[2] + r * std::sin(theta) * std::cos(phi)});
    }
  }
  int south = int(p.points.size());
  p.points.push_back({c[0], c[1] - r, c[2]});
  auto ring = [&](int i, int j) { return 1 + (i - 1) * segments + (j % segments); };
  for (int j = 0; j < segments; ++j) p.add_face({0, ring(1, j), ring(1, j + 1)});
  for (int i = 1; i + 1 < rings; ++i)
    for (int j = 0; j < segments; ++j) p.add_face({ring(i, j), ring(i + 1, j), ring(i + 1, j + 1), ring(i, j + 1)});
  for (int j = 0; j < segments; ++j) p.add_face({south, ring(rings - 1, j + 1), ring(rings - 1, j)});
  return p;
}

Polygons box(const Vec3& a, const Vec3& b) {
  Polygons p;
  for (int i = 0; i < 8; ++i) p.points.push_back({(i & 1) ? b[0] : a[0], (i & 2) ? b[1] : a[1], (i & 4) ? b[2] : a[2]});
  p.add_face({0, 4, 6, 2});  // -x
  p.add_face({1, 3, 7, 5});  // +x
  p.add_face({0, 1, 5, 4});  // -y
  p.add_face({2, 6, 7, 3});  // +y
  p.add_face({0, 2, 3, 1});  // -z
  p.add_face({4, 5, 7, 6});  // +z
  return p;
}

}  // namespace subdiv::render
