// primitives: the quad sphere's counts, closedness, orientation and radius.
#include "mesh/primitives.h"

#include <gtest/gtest.h>

#include <cmath>

TEST(Primitives, QuadSphereCountsAndGeometry) {
  for (int k : {1, 3, 8}) {
    subdiv::Mesh m = subdiv::make_quad_sphere(k);
    EXPECT_EQ(m.n_faces(), size_t(6 * k * k));
    EXPECT_EQ(m.n_vertices(), size_t(6 * k * k + 2));  // Euler: V = E - F + 2, E = 12 k^2
    EXPECT_EQ(m.n_edges(), size_t(12 * k * k));
    for (auto v : m.poly.vertices()) {
      EXPECT_FALSE(m.poly.is_boundary(v));
      EXPECT_NEAR(m.poly.point(v).norm(), 1.0, 1e-15);
    }
    // Outward orientation: the face normal (Newell) points away from the origin.
    for (auto f : m.poly.faces()) {
      subdiv::Vec3 n(0, 0, 0), c(0, 0, 0);
      auto h = m.poly.halfedge_handle(f);
      for (int i = 0; i < 4; ++i, h = m.poly.next_halfedge_handle(h)) {
        const auto& a = m.poly.point(m.poly.from_vertex_handle(h));
        const auto& b = m.poly.point(m.poly.to_vertex_handle(h));
        n += subdiv::Vec3((a[1] - b[1]) * (a[2] + b[2]), (a[2] - b[2]) * (a[0] + b[0]),
                          (a[0] - b[0]) * (a[1] + b[1]));
        c += a;
      }
      EXPECT_GT(n.dot(c), 0.0);
    }
  }
}
