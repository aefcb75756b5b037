// The discrete fairing a user would otherwise reach for, on the same cages with the same fixed
// vertices, against ours, in one run: CGAL's Polygon_mesh_processing::fair (bi-Laplacian) and
// smooth_shape (mean-curvature flow) move the control points of a triangulated copy of the
// cage (no vertex added, indices kept); the positions go back into the quad cage, and every
// result's limit surface is measured by subdiv::integrate. Ours minimises the thin-plate
// energy of the limit surface itself.
//
//   fairing_cgal_bench [OUT.csv]   rows: case, method, parameter, seconds, thin plate, Willmore,
//                                  area, max |z| (the lifted grid only)
#include "mesh/mesh_io.h"
#include "mesh/primitives.h"
#include "optimize/fairing.h"

#include <CGAL/Polygon_mesh_processing/fair.h>
#include <CGAL/Polygon_mesh_processing/smooth_shape.h>
#include <CGAL/Polygon_mesh_processing/triangulate_faces.h>
#include <CGAL/Simple_cartesian.h>
#include <CGAL/Surface_mesh.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

using namespace subdiv;
namespace PMP = CGAL::Polygon_mesh_processing;
using Kernel = CGAL::Simple_cartesian<double>;
using SurfaceMesh = CGAL::Surface_mesh<Kernel::Point_3>;

namespace {

double now() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }

SurfaceMesh to_cgal(const Mesh& m) {
  SurfaceMesh sm;
  for (auto v : m.poly.vertices()) {
    const Vec3 p = m.poly.point(v);
    sm.add_vertex(Kernel::Point_3(p[0], p[1], p[2]));
  }
  for (auto f : m.poly.faces()) {
    std::vector<SurfaceMesh::Vertex_index> vs;
    for (auto v : m.poly.fv_ccw_range(f)) vs.push_back(SurfaceMesh::Vertex_index(v.idx()));
    sm.add_face(vs);
  }
  PMP::triangulate_faces(sm);
  return sm;
}

Mesh with_points(const Mesh& m, const SurfaceMesh& sm) {
  Mesh out = m;
  for (auto v : out.poly.vertices()) {
    const auto& p = sm.point(SurfaceMesh::Vertex_index(v.idx()));
    out.poly.set_point(v, Vec3(p.x(), p.y(), p.z()));
  }
  return out;
}

struct Row {
  std::string case_name, method, parameter;
  double seconds = 0, thinplate = 0, willmore = 0, area = 0, zmax = 0;
};

Row measure(const std::string& c, const std::string& method, const std::string& param, double secs, const Mesh& m) {
  IntegrateOptions io;
  io.tol = 1e-9;
  const LimitIntegrals I = integrate_limit_surface(m, io);
  Row r{c,
        method,
        param,
        secs,
        I.integrals[Integrand::ThinPlate],
        I.integrals[Integrand::H2],
        I.integrals[Integrand::Area],
        0};
  for (auto v : m.poly.vertices()) r.zmax = std::max(r.zmax, std::abs(m.poly.point(v)[2]));
  std::printf("%-12s %-22s %-14s %8.4f s  thin plate %.6g  Willmore %.6g  area %.6g\n", c.c_str(), method.c_str(),
              param.c_str(), secs, r.thinplate, r.willmore, r.area);
  std::fflush(stdout);
  return r;
}

// 20 x 20 quads on [0,20]^2, two boundary rings fixed, the interior lifted by noise.
Mesh noisy_grid(std::vector<char>& fixed) {
  const int n = 20;
  std::vector<Vec3> pts;
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> U(-0.5, 0.5);
  Mesh m;
  std::vector<PolyMesh::VertexHandle> vh;
  fixed.clear();
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) {
      const bool rim = i < 2 || j < 2 || i > n - 2 || j > n - 2;
      vh.push_back(m.poly.add_vertex(Vec3(i, j, rim ? 0.0 : U(rng) + 1.0)));
      fixed.push_back(rim);
    }
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i)
      m.poly.add_face(vh[j * (n + 1) + i], vh[j * (n + 1) + i + 1], vh[(j + 1) * (n + 1) + i + 1],
                      vh[(j + 1) * (n + 1) + i]);
  m.sync_tags();
  return m;
}

void ours(const std::string& c, const Mesh& m, const std::vector<char>& fixed, double fidelity,
          std::vector<Row>& rows) {
  for (int iters : {5, 20, 80, 320}) {
    optimize::FairingOptions o;
    o.weights.thinplate = 1;
    o.weights.fidelity = fidelity;
    o.solver = optimize::Solver::LBFGS;
    o.max_iterations = iters;
    o.tol = 1e-10;
    const double t0 = now();
    const optimize::FairingResult R = optimize::fair(m, fixed, o);
    rows.push_back(measure(c, "ours thin plate", std::to_string(R.iterations) + " iterations", now() - t0, R.mesh));
    if (R.status == optimize::FairingStatus::Converged) break;
  }
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<Row> rows;
  {
    std::vector<char> fixed;
    const Mesh m = noisy_grid(fixed);
    rows.push_back(measure("noisy grid", "input", "", 0, m));
    {
      SurfaceMesh sm = to_cgal(m);
      std::vector<SurfaceMesh::Vertex_index> sel;
      for (size_t v = 0; v < fixed.size(); ++v)
        if (!fixed[v]) sel.push_back(SurfaceMesh::Vertex_index(static_cast<unsigned>(v)));
      const double t0 = now();
      const bool ok = PMP::fair(sm, sel);
      const double secs = now() - t0;
      rows.push_back(
          measure("noisy grid", ok ? "CGAL fair" : "CGAL fair (failed)", "bi-Laplacian", secs, with_points(m, sm)));
    }
    for (int iters : {1, 5, 20}) {
      SurfaceMesh sm = to_cgal(m);
      auto constrained = sm.add_property_map<SurfaceMesh::Vertex_index, bool>("v:c", false).first;
      for (size_t v = 0; v < fixed.size(); ++v)
        constrained[SurfaceMesh::Vertex_index(static_cast<unsigned>(v))] = fixed[v];
      const double t0 = now();
      PMP::smooth_shape(sm, 1e-3, PMP::parameters::number_of_iterations(iters).vertex_is_constrained_map(constrained));
      rows.push_back(measure("noisy grid", "CGAL smooth_shape", std::to_string(iters) + " x 1e-3", now() - t0,
                             with_points(m, sm)));
    }
    ours("noisy grid", m, fixed, 0, rows);
  }
  const std::string spot = std::string(SUBDIV_SHARED_DIR) + "/models/meshes/spot_control_mesh.obj";
  if (std::filesystem::exists(spot)) {
    const Mesh m = read_mesh(spot);
    const std::vector<char> none(m.n_vertices(), 0);
    rows.push_back(measure("spot", "input", "", 0, m));
    for (int iters : {1, 5, 20}) {
      SurfaceMesh sm = to_cgal(m);
      const double t0 = now();
      PMP::smooth_shape(sm, 1e-4, PMP::parameters::number_of_iterations(iters));
      rows.push_back(
          measure("spot", "CGAL smooth_shape", std::to_string(iters) + " x 1e-4", now() - t0, with_points(m, sm)));
    }
    ours("spot", m, none, 10.0 * m.n_vertices(), rows);  // the `smooth` preset
  }
  if (argc > 1) {
    std::ofstream out(argv[1]);
    out << "case,method,parameter,seconds,thinplate,willmore,area,zmax\n";
    for (const Row& r : rows)
      out << r.case_name << "," << r.method << "," << r.parameter << "," << r.seconds << "," << r.thinplate << ","
          << r.willmore << "," << r.area << "," << r.zmax << "\n";
  }
  return 0;
}
