// Picking on the exact limit surface (render/core/surface_pick.h): a ray through a known point
// of the limit surface returns that point's base face, its (u, v) and the evaluator's values
// there (position, normal, K, H, k1, k2), on regular and extraordinary patches, semi-sharp and
// infinitely sharp creases (iterated faces) and n-gon sub-faces; pixel_ray inverts the
// projection; the marker lies along the principal directions.
#include "render/core/camera.h"
#include "render/core/surface_pick.h"
#include "mesh/mesh_io.h"
#include "test_paths.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace subdiv;
using namespace subdiv::render;

namespace {

glm::dvec3 g(const Vec3& p) { return {p[0], p[1], p[2]}; }

// The non-planar version of models/ngons.obj (hexagon, pentagons, triangles): z lifted.
Mesh lifted_ngons() {
  Mesh m = read_mesh(test::model("ngons.obj"));
  for (auto v : m.poly.vertices()) {
    Vec3 p = m.poly.point(v);
    p[2] = 0.3 * std::sin(1.3 * p[0]) * std::cos(0.9 * p[1]) + 0.1 * p[0] * p[1];
    m.poly.set_point(v, p);
  }
  return m;
}

// Picks (face, u, v) by a ray arriving from `tilt` off the normal, starting `lift` (relative to
// the diagonal) above the point, and compares with the evaluator.
void expect_pick_returns(const SurfacePicker& picker, double diagonal, int face, double u, double v, double tilt,
                         double lift = 0.05) {
  SCOPED_TRACE("face " + std::to_string(face) + " u " + std::to_string(u) + " v " + std::to_string(v) + " tilt " +
               std::to_string(tilt));
  const LimitPoint lp = picker.evaluator().evaluate(face, u, v);
  const Differential d = differential(lp);
  const glm::dvec3 p = g(lp.P), n = g(d.normal), t = g(d.tangent_u);
  const glm::dvec3 dir = -glm::normalize(n + tilt * t);
  const glm::dvec3 origin = p - lift * diagonal * dir;
  const auto hit = picker.pick(origin, dir);
  ASSERT_TRUE(hit.has_value());
  EXPECT_EQ(hit->face, face);
  EXPECT_NEAR(hit->u, u, 1e-9);
  EXPECT_NEAR(hit->v, v, 1e-9);
  EXPECT_LT(glm::length(g(hit->position) - p), 1e-9 * diagonal);
  EXPECT_LT(hit->ray_offset, 1e-11 * diagonal);
  EXPECT_NEAR(hit->distance, lift * diagonal, 1e-9 * diagonal);
  EXPECT_LT(glm::length(g(hit->geometry.normal) - n), 1e-7);
  const double scale = 1.0 + std::abs(d.k1) + std::abs(d.k2);
  EXPECT_NEAR(hit->geometry.H, d.H, 1e-6 * scale);
  EXPECT_NEAR(hit->geometry.K, d.K, 1e-6 * scale * scale);
  EXPECT_NEAR(hit->geometry.k1, d.k1, 1e-6 * scale);
  EXPECT_NEAR(hit->geometry.k2, d.k2, 1e-6 * scale);
  EXPECT_TRUE(hit->exact);
}

}  // namespace

TEST(SurfacePick, RayThroughALimitPointReturnsItsFaceUvAndValues) {
  const Mesh cube = read_mesh(test::model("creased_cube.obj"));  // semi-sharp + infinite creases, corners
  const SurfacePicker picker(cube, 4);
  EXPECT_EQ(picker.samples_per_edge(), 4);
  EXPECT_EQ(picker.n_triangles(), 6u * 2 * 4 * 4);
  const double diag = control_bbox_diagonal(cube);
  for (int f = 0; f < 6; ++f)
    for (const auto& uv : {std::array<double, 2>{0.31, 0.62}, {0.5, 0.5}, {0.83, 0.17}, {0.07, 0.9}})
      for (double tilt : {0.0, 0.4}) expect_pick_returns(picker, diag, f, uv[0], uv[1], tilt);
}

TEST(SurfacePick, ExtraordinaryPatchesAndNgonSubfaces) {
  const Mesh genus2 = read_mesh(test::model("genus2.obj"));  // valence 3, 5 and 6 vertices
  const SurfacePicker p2(genus2);
  EXPECT_EQ(p2.samples_per_edge(), 8);  // few faces: the finest automatic grid
  const double d2 = control_bbox_diagonal(genus2);
  for (int f = 0; f < int(genus2.n_faces()); f += 7) expect_pick_returns(p2, d2, f, 0.23, 0.71, 0.0, 0.02);
  // Near a corner of a Stam patch (an EV at corner 0 of some faces), the estimate is far off in (u, v).
  expect_pick_returns(p2, d2, 0, 0.013, 0.02, 0.0, 0.02);

  const Mesh ngons = lifted_ngons();
  const SurfacePicker pn(ngons, 3);
  const double dn = control_bbox_diagonal(ngons);
  // Sub-face k of an n-gon is [i, i + 0.5] x [j, j + 0.5], (i, j) = (k % udim, k / udim): the
  // hexagon (face 0, udim 3) sub-faces 0 and 4, a pentagon (face 1) sub-face 1, a triangle (face 7,
  // udim 2) sub-face 1.
  expect_pick_returns(pn, dn, 0, 0.2, 0.3, 0.0);
  expect_pick_returns(pn, dn, 0, 1.2, 1.4, 0.3);
  expect_pick_returns(pn, dn, 1, 1.1, 0.4, 0.0);
  expect_pick_returns(pn, dn, 7, 1.3, 0.2, 0.2);
}

TEST(SurfacePick, MissesReturnNothing) {
  const Mesh cube = read_mesh(test::model("cube.obj"));
  const SurfacePicker picker(cube, 2);
  EXPECT_FALSE(picker.pick(glm::dvec3(0, 0, 5), glm::dvec3(0, 0, 1)).has_value());   // pointing away
  EXPECT_FALSE(picker.pick(glm::dvec3(3, 3, 5), glm::dvec3(0, 0, -1)).has_value());  // beside it
  EXPECT_FALSE(picker.pick(glm::dvec3(0, 0, 5), glm::dvec3(0, 0, 0)).has_value());   // no direction
  const auto hit = picker.pick(glm::dvec3(0.01, 0.02, 5), glm::dvec3(0, 0, -2));     // any length
  ASSERT_TRUE(hit.has_value());
  EXPECT_GT(hit->position[2], 0.0);  // the front, first along the ray
}

// The ray through the pixel a point projects to passes through the point, and a pick along it
// finds the point; pixel centres are at i + 0.5.
TEST(SurfacePick, PixelRayInvertsTheProjection) {
  const Mesh cube = read_mesh(test::model("creased_cube.obj"));
  const SurfacePicker picker(cube, 4);
  Bounds b;
  b.min = glm::vec3(-1), b.max = glm::vec3(1);
  const Camera cam = Camera::framed(b, 35.0f, 20.0f, 1.0f, 4.0f / 3.0f);
  const int w = 400, h = 300;
  const glm::mat4 vp = cam.projection(float(w) / float(h)) * cam.view();
  const LimitPoint lp = picker.evaluator().evaluate(1, 0.4, 0.55);  // the front face (z = +1)
  const glm::vec4 clip = vp * glm::vec4(glm::vec3(g(lp.P)), 1.0f);
  const double x = (clip.x / clip.w * 0.5 + 0.5) * w, y = (0.5 - clip.y / clip.w * 0.5) * h;
  const PickRay ray = pixel_ray(vp, w, h, x, y);
  EXPECT_NEAR(glm::length(ray.direction), 1.0, 1e-12);
  const glm::dvec3 r = g(lp.P) - ray.origin;
  EXPECT_LT(glm::length(r - glm::dot(r, ray.direction) * ray.direction), 1e-4);
  const auto hit = picker.pick(ray);
  ASSERT_TRUE(hit.has_value());
  EXPECT_LT(glm::length(g(hit->position) - g(lp.P)), 1e-4);
  // Pixel (0, 0)'s centre is up and left of the frame's centre.
  const PickRay corner = pixel_ray(vp, w, h, 0.5, 0.5), centre = pixel_ray(vp, w, h, 0.5 * w, 0.5 * h);
  const glm::dvec3 fwd = glm::normalize(glm::dvec3(cam.target - cam.eye()));
  EXPECT_NEAR(glm::dot(centre.direction, fwd), 1.0, 1e-6);
  EXPECT_LT(glm::dot(corner.direction, fwd), 0.99);
}

TEST(SurfacePick, MarkerFollowsThePrincipalDirections) {
  const Mesh genus2 = read_mesh(test::model("genus2.obj"));
  const SurfacePicker picker(genus2, 4);
  const LimitPoint lp = picker.evaluator().evaluate(3, 0.4, 0.6);
  const Differential d = differential(lp);
  const glm::dvec3 n = g(d.normal);
  const auto hit = picker.pick(g(lp.P) + 0.01 * n, -n);
  ASSERT_TRUE(hit.has_value());
  const PickMarker m = pick_marker(*hit, 0.2);
  ASSERT_EQ(m.dir1.segments.size(), 2u);
  ASSERT_EQ(m.dir2.segments.size(), 2u);
  EXPECT_EQ(m.point.segments.size(), 8u);  // a square of 4 segments
  const glm::dvec3 a = glm::dvec3(m.dir1.positions[1] - m.dir1.positions[0]);
  EXPECT_NEAR(glm::length(a), 0.2, 1e-6);
  EXPECT_NEAR(std::abs(glm::dot(glm::normalize(a), g(hit->geometry.dir1))), 1.0, 1e-6);
  EXPECT_NEAR(glm::dot(glm::normalize(a), n), 0.0, 1e-6);
  const glm::dvec3 mid = 0.5 * glm::dvec3(m.dir2.positions[0] + m.dir2.positions[1]);
  EXPECT_LT(glm::length(mid - g(hit->position)), 1e-6);
}
