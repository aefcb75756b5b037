// The interior angle of a piece corner from the sector eigen-analysis (sector_eigen.h's
// sector_wedge_angle) against the face angles measured on the limit surface: the limit tangents
// of each face's two edges, evaluated at offsets 2^-m from the corner (evaluate_near_corner keeps
// them exact that deep). Where the sector's leading interior eigenvalue mu exceeds 1/2 the
// measured angles converge like (1/(2 mu))^m (0.8625^m for three faces), so m = 120 is within
// about 1e-8; where mu = 1/2 (two faces: a Jordan block with the crease modes) like 1/m^2, and
// Richardson on m = 250 and 500 is within about 1e-7; a single face needs no limit at all.
#include "mesh/mesh_io.h"
#include "subdiv/eval/internal/sector_eigen.h"
#include "subdiv/eval/limit_eval.h"
#include "subdiv/refine/topology.h"
#include "test_paths.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>

using namespace subdiv;

namespace {

// Angle of `face` at its corner `corner` (0..3) between the limit tangents of its two edges, at
// offset 2^-m from the corner.
double measured_face_angle(const LimitEvaluator& ev, int face, int corner, int m) {
  const double t = std::ldexp(1.0, -m);
  const LimitPoint a = ev.evaluate_near_corner(face, corner, t, 0), b = ev.evaluate_near_corner(face, corner, 0, t);
  const double su = corner == 0 || corner == 3 ? 1 : -1, sv = corner <= 1 ? 1 : -1;
  const Vec3 du = su * a.du, dv = sv * b.dv;
  return std::atan2(OpenMesh::cross(du, dv).norm(), OpenMesh::dot(du, dv));
}

// The wedges at vertex v: each face's exact wedge angle (faces of one wedge share it).
std::map<int, double> exact_wedge_angles(const Mesh& mesh, int v) {
  SchemeOptions options;
  const Level L = level_from_mesh(mesh, &options);
  VertexFaces vf;
  vf.build(L);
  const std::vector<Vec3> P = mesh_points(mesh);
  std::map<int, double> out;
  for (int t = vf.begin(v); t < vf.end(v); ++t) {
    double angle = 0;
    EXPECT_TRUE(sector_wedge_angle(L, vf, options, P.data(), v, vf.faces[t], angle)) << "face " << vf.faces[t];
    out[vf.faces[t]] = angle;
  }
  return out;
}

int corner_of(const Mesh& mesh, int face, int v) {
  int k = 0;
  for (auto w : mesh.poly.fv_ccw_range(mesh.poly.face_handle(face))) {
    if (w.idx() == v) return k;
    ++k;
  }
  return -1;
}

// Sums the measured angles of the faces sharing each exact wedge angle, measured by `measure`.
template <class Measure>
void expect_wedges(const Mesh& mesh, int v, double tol, Measure measure) {
  // The faces of one wedge get the same angle up to the rounding of the order of its sum.
  const std::map<int, double> exact = exact_wedge_angles(mesh, v);
  std::map<long long, double> sums, angles;
  std::map<long long, int> faces;
  for (const auto& [face, angle] : exact) {
    const long long key = std::llround(angle * 1e10);
    sums[key] += measure(face, corner_of(mesh, face, v));
    angles[key] = angle;
    ++faces[key];
  }
  for (const auto& [key, sum] : sums)
    EXPECT_NEAR(sum, angles[key], tol) << "wedge of " << faces[key] << " faces at vertex " << v;
}

}  // namespace

// models/creased_cube.obj vertex 0: an infinitely sharp corner with one crease; its three faces
// form one sector wrapped around the crease (mu = 0.5797): the middle face's angle goes to 0
// and the wedge's is twice the angle between the crease and the common direction of the smooth
// edges.
TEST(SectorWedge, MuAboveHalfMatchesDeepEvaluation) {
  const Mesh mesh = read_mesh(test::model("creased_cube.obj"));
  const LimitEvaluator ev(mesh);
  expect_wedges(mesh, 0, 1e-7, [&](int face, int corner) { return measured_face_angle(ev, face, corner, 120); });
  // The middle face (face 0: both of its edges at vertex 0 are smooth) closes up.
  EXPECT_LT(measured_face_angle(ev, 0, corner_of(mesh, 0, 0), 120), 1e-9);
}

// catmark_inf_crease1 vertex 26: three creases, sectors of one, two (mu = 1/2) and three faces.
TEST(SectorWedge, JordanSectorMatchesRichardsonInOneOverMSquared) {
  SUBDIV_REQUIRE_SHARED();
  const Mesh mesh = read_mesh(test::shared_dir() + "/models/opensubdiv/catmark_inf_crease1.obj");
  const LimitEvaluator ev(mesh);
  const std::map<int, double> exact = exact_wedge_angles(mesh, 26);
  ASSERT_EQ(exact.size(), 6u);
  expect_wedges(mesh, 26, 1e-6, [&](int face, int corner) {
    const double a250 = measured_face_angle(ev, face, corner, 250), a500 = measured_face_angle(ev, face, corner, 500);
    const double a120 = measured_face_angle(ev, face, corner, 120);
    // Faces of the two-face wedge converge like 1/m^2; the others are converged at m = 120
    // (their deeper samples lose the crease modes to rounding).
    const bool jordan = std::abs(exact.at(face) - exact.at(14)) < 1e-10;
    return jordan ? (4 * a500 - a250) / 3 : a120;
  });
  // The one-face wedge (face 13) is the angle between the two crease tangents at once.
  EXPECT_NEAR(measured_face_angle(ev, 13, corner_of(mesh, 13, 26), 30), exact.at(13), 1e-13);
}

// Where the analysis does not apply it says so instead of guessing: a smooth vertex (not fixed by
// its rule) and a semi-sharp corner (its rule still changes).
TEST(SectorWedge, RefusesVerticesItDoesNotCover) {
  const Mesh mesh = read_mesh(test::model("creased_cube.obj"));
  SchemeOptions options;
  const Level L = level_from_mesh(mesh, &options);
  VertexFaces vf;
  vf.build(L);
  const std::vector<Vec3> P = mesh_points(mesh);
  double angle = -1;
  EXPECT_FALSE(sector_wedge_angle(L, vf, options, P.data(), 1, vf.faces[vf.begin(1)], angle));  // smooth
  EXPECT_FALSE(sector_wedge_angle(L, vf, options, P.data(), 3, vf.faces[vf.begin(3)], angle));  // sharpness 1.5
  EXPECT_EQ(angle, -1);
}

// evaluate_near_corner is evaluate() at (1 - x, ...) where that is exact enough, on every corner
// of an iterated face (creased_cube's face 0: an infinitely sharp corner at vertex 0).
TEST(SectorWedge, EvaluateNearCornerAgreesWithEvaluate) {
  const Mesh mesh = read_mesh(test::model("creased_cube.obj"));
  const LimitEvaluator ev(mesh);
  ASSERT_EQ(ev.face_method(0), FaceMethod::Iterated);
  for (int corner = 0; corner < 4; ++corner)
    for (double x : {0.3, 1.0 / 1024}) {
      const double y = x / 3;
      const double u = corner == 1 || corner == 2 ? 1 - x : x, v = corner >= 2 ? 1 - y : y;
      const LimitPoint a = ev.evaluate_near_corner(0, corner, x, y), b = ev.evaluate(0, u, v);
      EXPECT_LT((a.P - b.P).norm(), 1e-13) << corner << " " << x;
      EXPECT_LT((a.du - b.du).norm(), 1e-9 * b.du.norm()) << corner << " " << x;
      EXPECT_LT((a.dv - b.dv).norm(), 1e-9 * b.dv.norm()) << corner << " " << x;
    }
  EXPECT_THROW(ev.evaluate_near_corner(0, 4, 0.1, 0.1), EvalError);
  EXPECT_THROW(ev.evaluate_near_corner(0, 0, -0.1, 0.1), EvalError);
}
