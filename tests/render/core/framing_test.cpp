// Framing (render/core/model_frame.h, camera.h): the automatic up and front rule on Y-up and
// Z-up models (Spot as authored, Spot turned Z-up and X-up, OpenSubdiv's Z-up pawn, our flat and
// cubic models), the rotation it returns, and the camera fit: every point inside the frame for
// any aspect ratio, a long thin model filling it.
#include "render/core/camera.h"
#include "render/core/model_frame.h"
#include "mesh/mesh_io.h"
#include "test_paths.h"

#include <gtest/gtest.h>

#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

using namespace subdiv;
using namespace subdiv::render;

namespace {

Mesh turned(const Mesh& m, const glm::dmat3& r) {
  Mesh out = m;
  for (auto v : out.poly.vertices()) {
    const Vec3& p = out.poly.point(v);
    const glm::dvec3 q = r * glm::dvec3(p[0], p[1], p[2]);
    out.poly.set_point(v, Vec3(q.x, q.y, q.z));
  }
  return out;
}

double max_point_distance(const Mesh& a, const Mesh& b) {
  double d = 0;
  for (auto v : a.poly.vertices())
    d = std::max(d, (a.poly.point(v) - b.poly.point(b.poly.vertex_handle(v.idx()))).norm());
  return d;
}

TEST(Framing, UpAxisNamesParse) {
  EXPECT_EQ(parse_up_axis("auto"), UpAxis::Auto);
  EXPECT_EQ(parse_up_axis("z"), UpAxis::PosZ);
  EXPECT_EQ(parse_up_axis("+Y"), UpAxis::PosY);
  EXPECT_EQ(parse_up_axis("-x"), UpAxis::NegX);
  EXPECT_EQ(up_axis_name(UpAxis::NegZ), "-z");
  EXPECT_THROW(parse_up_axis("w"), std::invalid_argument);
  EXPECT_THROW(parse_up_axis("zz"), std::invalid_argument);
  EXPECT_THROW(parse_up_axis(""), std::invalid_argument);
}

TEST(Framing, RotationIsProperAndMapsUpAndFront) {
  const Mesh cube = read_mesh(test::model("cube.obj"));
  for (int i = 1; i <= 6; ++i) {
    const ModelFrame f = model_frame(cube, UpAxis(i));
    EXPECT_EQ(f.up, UpAxis(i));
    EXPECT_NEAR(glm::determinant(f.rotation), 1.0, 1e-12) << up_axis_name(UpAxis(i));
    const glm::dmat3 rrt = f.rotation * glm::transpose(f.rotation);
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) EXPECT_NEAR(rrt[c][r], r == c ? 1.0 : 0.0, 1e-12);
    glm::dvec3 up(0.0), front(0.0);
    up[(i - 1) / 2] = (i - 1) % 2 ? -1 : 1;
    front[(int(f.front) - 1) / 2] = (int(f.front) - 1) % 2 ? -1 : 1;
    EXPECT_NEAR(glm::length(f.rotation * up - glm::dvec3(0, 1, 0)), 0.0, 1e-12);
    EXPECT_NEAR(glm::length(f.rotation * front - glm::dvec3(0, 0, 1)), 0.0, 1e-12);
  }
}

TEST(Framing, OurModels) {
  // A cube has no preferred side: the Y-up convention; a flat grid is seen from above its normal.
  const ModelFrame cube = model_frame(read_mesh(test::model("cube.obj")));
  EXPECT_TRUE(cube.is_identity()) << cube.describe();
  const ModelFrame grid = model_frame(read_mesh(test::model("plane_grid.obj")));
  EXPECT_EQ(grid.up, UpAxis::PosZ) << grid.describe();
  EXPECT_NE(grid.reason.find("flat model"), std::string::npos);
  // A slab symmetric in z (flat faces top and bottom, equal area): up +z, not -z.
  const ModelFrame slab = model_frame(read_mesh(test::model("genus2.obj")));
  EXPECT_EQ(slab.up, UpAxis::PosZ) << slab.describe();
}

TEST(Framing, SpotStandsOnItsHoovesAndFacesTheCamera) {
  SUBDIV_REQUIRE_SHARED();
  const Mesh spot = read_mesh(test::shared_dir() + "/models/meshes/spot_control_mesh.obj");
  const ModelFrame f = model_frame(spot);
  // Authored Y-up, head (horns, snout) towards -z: the front is -z.
  EXPECT_EQ(f.up, UpAxis::PosY) << f.describe();
  EXPECT_EQ(f.front, UpAxis::NegZ) << f.describe();
  Mesh shown = spot;
  apply_model_frame(shown, f);
  // Turned Z-up (as a Blender export would be) and X-up, auto finds the same display frame.
  const glm::dmat3 y_to_z(glm::dvec3(1, 0, 0), glm::dvec3(0, 0, 1), glm::dvec3(0, -1, 0));  // columns
  const glm::dmat3 y_to_x(glm::dvec3(0, -1, 0), glm::dvec3(1, 0, 0), glm::dvec3(0, 0, 1));
  for (const auto& [r, up] : {std::pair{y_to_z, UpAxis::PosZ}, std::pair{y_to_x, UpAxis::PosX}}) {
    Mesh m = turned(spot, r);
    const ModelFrame g = model_frame(m);
    EXPECT_EQ(g.up, up) << g.describe();
    apply_model_frame(m, g);
    EXPECT_LT(max_point_distance(m, shown), 1e-9) << g.describe();
  }
  // The remeshed triangle Spot too.
  const ModelFrame t = model_frame(read_mesh(test::shared_dir() + "/models/meshes/spot_low_resolution.obj"));
  EXPECT_EQ(t.up, UpAxis::PosY) << t.describe();
  EXPECT_EQ(t.front, UpAxis::NegZ) << t.describe();
}

TEST(Framing, OpenSubdivPawnIsZUp) {
  SUBDIV_REQUIRE_SHARED();
  const ModelFrame f = model_frame(read_mesh(test::shared_dir() + "/models/opensubdiv/catmark_pawn.obj"));
  EXPECT_EQ(f.up, UpAxis::PosZ) << f.describe();
  // An explicit --up wins over the rule.
  EXPECT_EQ(model_frame(read_mesh(test::shared_dir() + "/models/opensubdiv/catmark_pawn.obj"), UpAxis::NegX).up,
            UpAxis::NegX);
}

// Generated shapes with a known up (surfaces of revolution about y, outward-facing): a helmet (one
// open shell, the crown closed by a fan), stored upright and upside down, and a bowl (a closed
// thick wall with a flat foot disc and a rim ring), upright and upside down; each also turned
// Z-up and lifted off the coordinate planes, so that no resting rule decides.
Mesh lathe(const std::vector<std::pair<double, double>>& profile, bool flip, bool close_first, bool close_last) {
  const int n = 16;
  Polygons p;
  for (const auto& [r, h] : profile)
    for (int j = 0; j < n; ++j) {
      const double a = 2 * M_PI * j / n;
      p.points.push_back({r * std::cos(a), (flip ? -h : h) + 0.37, r * std::sin(a)});
    }
  auto face = [&](std::vector<int> v) {
    if (!flip) std::reverse(v.begin(), v.end());
    p.add_face(v.data(), int(v.size()));
  };
  const int rings = int(profile.size());
  for (int i = 0; i + 1 < rings; ++i)
    for (int j = 0; j < n; ++j) face({i * n + j, i * n + (j + 1) % n, (i + 1) * n + (j + 1) % n, (i + 1) * n + j});
  for (const auto& [ring, sgn] : {std::pair{0, 1}, std::pair{rings - 1, -1}}) {
    if ((ring == 0 && !close_first) || (ring == rings - 1 && !close_last)) continue;
    const double h = profile[size_t(ring)].second;
    p.points.push_back({0.0, (flip ? -h : h) + 0.37, 0.0});
    const int c = int(p.points.size()) - 1;
    for (int j = 0; j < n; ++j) {
      std::vector<int> t = sgn > 0 ? std::vector<int>{c, ring * n + (j + 1) % n, ring * n + j}
                                   : std::vector<int>{c, ring * n + j, ring * n + (j + 1) % n};
      face(t);
    }
  }
  return build_mesh(p, "lathe");
}

std::vector<std::pair<double, double>> helmet_profile() {  // crown first, rim last
  std::vector<std::pair<double, double>> v;
  for (int i = 8; i >= 0; --i) {
    const double a = M_PI / 2 * 0.95 * i / 8;
    v.push_back({std::cos(a), std::sin(a)});
  }
  return v;
}

std::vector<std::pair<double, double>> bowl_profile() {  // foot, outer wall, rim, inner wall
  std::vector<std::pair<double, double>> v{{0.35, 0.0}, {0.42, 0.1}};
  for (double a : {0.5, 0.8, 1.1, 1.35, 1.52}) v.push_back({std::sin(a), 1.1 - std::cos(a)});
  for (double a : {1.52, 1.2, 0.9, 0.6, 0.3}) v.push_back({0.92 * std::sin(a), 1.1 - 0.92 * std::cos(a)});
  return v;
}

TEST(Framing, HelmetsStandOnTheirRimBowlsOnTheirFoot) {
  const glm::dmat3 y_to_z(glm::dvec3(1, 0, 0), glm::dvec3(0, 0, 1), glm::dvec3(0, -1, 0));  // columns
  struct Case {
    const char* name;
    Mesh mesh;
    UpAxis up;
    const char* rule;
  };
  const Case cases[] = {{"helmet upright", lathe(helmet_profile(), false, true, false), UpAxis::PosY, "open rim"},
                        {"helmet upside down", lathe(helmet_profile(), true, true, false), UpAxis::NegY, "open rim"},
                        {"bowl upright", lathe(bowl_profile(), false, true, true), UpAxis::PosY, "flat foot"},
                        {"bowl upside down", lathe(bowl_profile(), true, true, true), UpAxis::NegY, "flat foot"}};
  for (const Case& c : cases) {
    const ModelFrame f = model_frame(c.mesh);
    EXPECT_EQ(f.up, c.up) << c.name << ": " << f.describe();
    EXPECT_NE(f.reason.find(c.rule), std::string::npos) << c.name << ": " << f.describe();  // says which rule
    // Turned Z-up: the same rule, the same display frame.
    Mesh z = turned(c.mesh, y_to_z);
    const ModelFrame g = model_frame(z);
    EXPECT_NE(g.reason.find(c.rule), std::string::npos) << c.name << " (z-up): " << g.describe();
    Mesh shown = c.mesh, shown_z = z;
    apply_model_frame(shown, f);
    apply_model_frame(shown_z, g);
    const glm::dvec3 up_z = y_to_z * glm::dvec3(0, c.up == UpAxis::PosY ? 1 : -1, 0);
    EXPECT_EQ(g.up, up_z.z > 0.5 ? UpAxis::PosZ : UpAxis::NegZ) << c.name << " (z-up): " << g.describe();
  }
}

// Normalised device x, y of p through the camera (aspect = frame width / height).
glm::vec2 ndc(const Camera& c, const glm::vec3& p) {
  const glm::vec4 q = c.projection(c.aspect) * c.view() * glm::vec4(p, 1.0f);
  return glm::vec2(q) / q.w;
}

std::vector<glm::vec3> box_points(const glm::vec3& lo, const glm::vec3& hi) {
  std::vector<glm::vec3> pts;
  for (int i = 0; i < 8; ++i) pts.emplace_back(i & 1 ? hi.x : lo.x, i & 2 ? hi.y : lo.y, i & 4 ? hi.z : lo.z);
  return pts;
}

TEST(Framing, CameraFitsAnyAspectAndFillsTheFrame) {
  // A sword: 2 long, 0.1 wide, 0.02 thin, along x.
  const std::vector<glm::vec3> sword = box_points({-1, -0.05f, -0.01f}, {1, 0.05f, 0.01f});
  const Bounds b{{-1, -0.05f, -0.01f}, {1, 0.05f, 0.01f}};
  for (float aspect : {0.4f, 1.0f, 2.5f}) {
    for (float az : {0.0f, 35.0f, 90.0f - 5.0f}) {
      Camera sphere = Camera::framed(b, az, 20, 1, aspect);
      Camera tight = sphere;
      tight.fit_points(sword);
      float sphere_extent = 0, tight_extent = 0;
      for (const glm::vec3& p : sword) {
        const glm::vec2 s = ndc(sphere, p), t = ndc(tight, p);
        EXPECT_LE(std::max(std::abs(t.x), std::abs(t.y)), 1.0f / 1.1f + 1e-4f) << aspect << " " << az;
        EXPECT_LE(std::max(std::abs(s.x), std::abs(s.y)), 1.0f) << aspect << " " << az;
        sphere_extent = std::max({sphere_extent, std::abs(s.x), std::abs(s.y)});
        tight_extent = std::max({tight_extent, std::abs(t.x), std::abs(t.y)});
      }
      // The tight fit touches the margin in one direction; the sphere rule leaves more room.
      EXPECT_GT(tight_extent, 0.85f / 1.1f) << aspect << " " << az;
      EXPECT_GE(tight_extent + 1e-5f, sphere_extent) << aspect << " " << az;
    }
  }
  // The sphere rule alone, portrait: the sphere's silhouette fits the narrow width.
  Camera portrait = Camera::framed(Bounds{{-1, -1, -1}, {1, 1, 1}}, 35, 20, 1, 0.5f);
  const float d = portrait.absolute_distance(), r = portrait.radius;
  const float half_x = std::atan(std::tan(glm::radians(portrait.fov_y_deg) * 0.5f) * 0.5f);
  EXPECT_NEAR(r / d, std::sin(half_x) / 1.1f, 1e-5f);
}

TEST(Framing, TurntableKeepsOneSize) {
  const std::vector<glm::vec3> sword = box_points({-1, -0.05f, -0.01f}, {1, 0.05f, 0.01f});
  Camera c = Camera::framed(Bounds{{-1, -0.05f, -0.01f}, {1, 0.05f, 0.01f}}, 90, 20, 1, 1.0f);
  Camera one = c;
  one.fit_points(sword);  // seen end-on: the sword is short on screen
  c.fit_points(sword, {0.0f, 90.0f, 180.0f, 270.0f});
  EXPECT_GT(c.fit_distance, one.fit_distance * 1.5f);  // side-on frames need the larger distance
}

}  // namespace
