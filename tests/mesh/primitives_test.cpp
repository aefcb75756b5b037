// primitives: the quad sphere's counts, closedness, orientation and radius; the star disk's counts, valences and plane.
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
        n += subdiv::Vec3((a[1] - b[1]) * (a[2] + b[2]), (a[2] - b[2]) * (a[0] + b[0]), (a[0] - b[0]) * (a[1] + b[1]));
        c += a;
      }
      EXPECT_GT(n.dot(c), 0.0);
    }
  }
}

// The star disk: counts, the EV at vertex 0 with valence n (corner 0 of face 0), every other
// interior vertex of valence 4, one boundary loop (a disk), and the planar shape in its plane.
TEST(Primitives, StarDiskCountsValencesAndPlane) {
  for (int n : {3, 5, 8}) {
    for (int k : {1, 3}) {
      const subdiv::Mesh m = subdiv::make_star_disk(n, k, subdiv::StarDiskShape::Generic);
      EXPECT_EQ(m.n_faces(), size_t(n * k * k));
      EXPECT_EQ(m.n_vertices(), size_t(1 + n * k + n * k * k));
      EXPECT_EQ(int(m.n_vertices()) - int(m.n_edges()) + int(m.n_faces()), 1);  // a disk
      const auto centre = m.poly.vertex_handle(0);
      EXPECT_EQ(int(m.poly.valence(centre)), n);
      EXPECT_EQ(*m.poly.fv_ccw_range(m.poly.face_handle(0)).begin(), centre);
      for (auto v : m.poly.vertices()) {
        if (v != centre && !m.poly.is_boundary(v)) {
          EXPECT_EQ(m.poly.valence(v), 4u);
        }
      }
    }
    const subdiv::Vec3 ex(0, 0.6, 0.8), ey(1, 0, 0), normal = OpenMesh::cross(ex, ey);
    const subdiv::Mesh flat = subdiv::make_star_disk(n, 2, subdiv::StarDiskShape::PlanarJittered, ex, ey);
    for (auto v : flat.poly.vertices()) EXPECT_NEAR(flat.poly.point(v).dot(normal), 0.0, 1e-15);
  }
}
