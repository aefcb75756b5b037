// Speed against accuracy near extraordinary vertices, on the cube and on Spot:
//   (a) uniform refinement to level K = 1..8 (refine_uniform with limit masks), the query
//       point interpolated bilinearly in its level-K face (normal from that bilinear
//       patch; no H: a discrete estimate would measure the estimator, not the surface);
//   (b) OpenSubdiv Bfr at approximation levels 2..10;
//   (c) our exact evaluation (LimitEvaluator + differential).
// Query points lie in Stam rings 1..8 of quad faces at EVs (max(s, t) in [2^-n, 2^-n+1]
// from the EV corner). Reference: Bfr at level 10, which is exact there (the points lie
// in its regular B-spline sub-patches, outside its last Gregory corner square).
// Errors are maxima over the points (position relative to the bounding-box diagonal,
// normal angle in radians, |H - H_ref| / max(|H_ref|, 1e-3)); time is per point
// (evaluation only; for (a) the whole refinement divided by the vertices it produces).
//
// Usage: accuracy_chart_bench --benchmark_out=bench/accuracy_chart.csv
//          --benchmark_out_format=csv [--sweep_csv=bench/ev_sweep.csv]
// then /usr/bin/python3 bench/plot_accuracy.py (see docs/ACCURACY.md).
#include "far_refiner.h"  // the oracle builder tests use (tests/support)
#include "mesh/primitives.h"
#include "mesh/mesh_io.h"
#include "subdiv/eval/differential.h"
#include "subdiv/eval/limit_eval.h"
#include "subdiv/refine/refine.h"
#include "subdiv/eval/internal/stam_eigen.h"
#include "subdiv/refine/topology.h"

#include <benchmark/benchmark.h>
#include <opensubdiv/bfr/refinerSurfaceFactory.h>
#include <opensubdiv/bfr/surface.h>
#include <opensubdiv/far/topologyDescriptor.h>
#include <opensubdiv/far/topologyRefinerFactory.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

using namespace subdiv;
namespace Far = OpenSubdiv::Far;
namespace Bfr = OpenSubdiv::Bfr;
namespace Sdc = OpenSubdiv::Sdc;

namespace {

struct Query {
  int face;
  double u, v;
};

struct Reference {
  Vec3 P, normal;
  double H;
};

struct Model {
  std::string name;
  Mesh mesh;
  Level level;
  std::unique_ptr<Far::TopologyRefiner> far;  // base level only (Bfr's input)
  std::vector<double> points;                 // xyz, base level
  std::vector<Query> queries;
  std::vector<Reference> ref;
  double scale = 1;  // bounding-box diagonal
};

// Bfr surfaces (with their patch points) of the query faces, at one approximation level.
struct BfrFaces {
  std::vector<Bfr::Surface<double>> surfaces;
  std::vector<std::vector<double>> patch_points;
  std::vector<int> slot;  // face -> index into surfaces, -1 if none
};

BfrFaces bfr_faces(const Model& m, int approx_level) {
  Bfr::RefinerSurfaceFactory<>::Options opts;
  opts.SetApproxLevelSmooth(approx_level).SetApproxLevelSharp(approx_level).EnableCaching(false);
  Bfr::RefinerSurfaceFactory<> factory(*m.far, opts);
  BfrFaces b;
  b.slot.assign(m.level.n_faces(), -1);
  for (const Query& q : m.queries) {
    if (b.slot[q.face] >= 0) continue;
    b.slot[q.face] = static_cast<int>(b.surfaces.size());
    b.surfaces.emplace_back();
    if (!factory.InitVertexSurface(q.face, &b.surfaces.back())) throw std::runtime_error("Bfr: no surface");
    std::vector<double> pp(3 * b.surfaces.back().GetNumPatchPoints());
    b.surfaces.back().PreparePatchPoints(m.points.data(), 3, pp.data(), 3);
    b.patch_points.push_back(std::move(pp));
  }
  return b;
}

LimitPoint bfr_eval(const BfrFaces& b, const Query& q) {
  const int s = b.slot[q.face];
  double uv[2] = {q.u, q.v}, P[3], Du[3], Dv[3], Duu[3], Duv[3], Dvv[3];
  b.surfaces[s].Evaluate(uv, b.patch_points[s].data(), 3, P, Du, Dv, Duu, Duv, Dvv);
  LimitPoint lp;
  lp.P = Vec3(P[0], P[1], P[2]);
  lp.Du = lp.du = Vec3(Du[0], Du[1], Du[2]);
  lp.Dv = lp.dv = Vec3(Dv[0], Dv[1], Dv[2]);
  lp.Duu = lp.duu = Vec3(Duu[0], Duu[1], Duu[2]);
  lp.Duv = lp.duv = Vec3(Duv[0], Duv[1], Duv[2]);
  lp.Dvv = lp.dvv = Vec3(Dvv[0], Dvv[1], Dvv[2]);
  return lp;
}

// Points in rings 1..8 of every quad face with an interior EV corner (at most 24 faces).
std::vector<Query> ev_queries(const Level& level) {
  std::vector<char> boundary(level.n_vertices, 0);
  for (int e = 0; e < level.n_edges(); ++e)
    if (level.edge_n_faces[e] != 2) boundary[level.edge_verts[2 * e]] = boundary[level.edge_verts[2 * e + 1]] = 1;
  std::vector<Query> out;
  std::uint64_t state = 12345;
  auto uniform = [&state]() {
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    return static_cast<double>(state >> 11) / 9007199254740992.0;
  };
  int faces = 0;
  for (int f = 0; f < level.n_faces() && faces < 24; ++f) {
    if (level.face_size(f) != 4) continue;
    for (int c = 0; c < 4; ++c) {
      int v = level.face_verts[level.face_begin(f) + c];
      if (boundary[v] || level.vertex_n_edges[v] == 4) continue;
      ++faces;
      for (int n = 1; n <= 8; ++n)
        for (int k = 0; k < 2; ++k) {
          // max(s, t) in [2^-n, 2^-n+1): one coordinate in that band, the other below it.
          double hi = std::ldexp(1.0 + uniform(), -n), lo = std::ldexp(2.0 * uniform(), -n) * 0.999;
          double s = k ? hi : std::min(lo, hi), t = k ? std::min(lo, hi) : hi;
          double u = (c == 1 || c == 2) ? 1 - s : s, w = (c == 2 || c == 3) ? 1 - t : t;
          out.push_back({f, u, w});
        }
      break;  // one EV corner per face
    }
  }
  return out;
}

std::unique_ptr<Model> load_model(const std::string& name, const std::string& path) {
  auto m = std::make_unique<Model>();
  m->name = name;
  m->mesh = read_mesh(path);
  m->level = level_from_mesh(m->mesh);
  m->far = subdiv::test::far_base_refiner(m->mesh);
  Vec3 lo(1e300, 1e300, 1e300), hi(-1e300, -1e300, -1e300);
  for (const Vec3& p : mesh_points(m->mesh)) {
    for (int i = 0; i < 3; ++i) m->points.push_back(p[i]), lo[i] = std::min(lo[i], p[i]), hi[i] = std::max(hi[i], p[i]);
  }
  m->scale = (hi - lo).norm();
  m->queries = ev_queries(m->level);
  BfrFaces ref = bfr_faces(*m, 10);
  for (const Query& q : m->queries) {
    LimitPoint lp = bfr_eval(ref, q);
    Differential d = differential(lp);
    m->ref.push_back({lp.P, d.normal, d.H});
  }
  return m;
}

struct Errors {
  double pos = 0, normal = 0, H = 0;
  void add(const Model& m, size_t i, const Vec3& P, const Vec3& n, double H_value, bool with_H) {
    const Reference& r = m.ref[i];
    pos = std::max(pos, (P - r.P).norm() / m.scale);
    normal = std::max(normal, std::atan2(OpenMesh::cross(n, r.normal).norm(), OpenMesh::dot(n, r.normal)));
    if (with_H) H = std::max(H, std::abs(H_value - r.H) / std::max(std::abs(r.H), 1e-3));
  }
  void report(benchmark::State& state, bool with_H) const {
    state.counters["pos_err"] = pos;
    state.counters["normal_err"] = normal;
    state.counters["H_err"] = with_H ? H : std::nan("");
  }
};

// ---- (c) exact ----
void bench_exact(benchmark::State& state, const Model* m) {
  LimitEvaluator eval(m->mesh);
  Errors err;
  for (size_t i = 0; i < m->queries.size(); ++i) {
    const Query& q = m->queries[i];
    LimitPoint lp = eval.evaluate(q.face, q.u, q.v);
    Differential d = differential(lp);
    err.add(*m, i, lp.P, d.normal, d.H, true);
  }
  for (auto _ : state)
    for (const Query& q : m->queries) {
      Differential d = differential(eval.evaluate(q.face, q.u, q.v));
      benchmark::DoNotOptimize(d);
    }
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(m->queries.size()));
  err.report(state, true);
}

// ---- (b) Bfr ----
void bench_bfr(benchmark::State& state, const Model* m, int level) {
  BfrFaces b = bfr_faces(*m, level);
  Errors err;
  for (size_t i = 0; i < m->queries.size(); ++i) {
    LimitPoint lp = bfr_eval(b, m->queries[i]);
    Differential d = differential(lp);
    err.add(*m, i, lp.P, d.normal, d.H, true);
  }
  for (auto _ : state)
    for (const Query& q : m->queries) {
      Differential d = differential(bfr_eval(b, q));
      benchmark::DoNotOptimize(d);
    }
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(m->queries.size()));
  err.report(state, true);
}

// ---- (a) uniform refinement + limit masks ----
// Locate (u, v) of base quad `face` in the level-K quadtree of Far's refinement: child
// faces' corners are found from which parent component each child vertex refines.
struct Located {
  int face;
  double s, t;  // bilinear coordinates in the level-K face (its corners 0..3)
};

Located locate(const Far::TopologyRefiner& r, int K, int face, double u, double v) {
  // Parameter positions of the current face's corners in the base face's (u, v).
  std::array<std::array<double, 2>, 4> corner = {{{0, 0}, {1, 0}, {1, 1}, {0, 1}}};
  for (int l = 0; l < K; ++l) {
    const Far::TopologyLevel& L = r.GetLevel(l);
    auto fv = L.GetFaceVertices(face), fe = L.GetFaceEdges(face);
    std::array<double, 2> centre = {0, 0};
    for (auto& c : corner) centre[0] += c[0] / 4, centre[1] += c[1] / 4;
    auto kids = L.GetFaceChildFaces(face);
    const Far::TopologyLevel& C = r.GetLevel(l + 1);
    int next = -1;
    std::array<std::array<double, 2>, 4> next_corner{};
    for (int k = 0; k < kids.size() && next < 0; ++k) {
      auto cv = C.GetFaceVertices(kids[k]);
      std::array<std::array<double, 2>, 4> cc{};
      for (int j = 0; j < 4; ++j) {
        for (int i = 0; i < 4; ++i) {
          if (L.GetVertexChildVertex(fv[i]) == cv[j]) cc[j] = corner[i];
          if (L.GetEdgeChildVertex(fe[i]) == cv[j])
            cc[j] = {(corner[i][0] + corner[(i + 1) % 4][0]) / 2, (corner[i][1] + corner[(i + 1) % 4][1]) / 2};
        }
        if (L.GetFaceChildVertex(face) == cv[j]) cc[j] = centre;
      }
      double lo_u = 2, hi_u = -1, lo_v = 2, hi_v = -1;
      for (auto& c : cc)
        lo_u = std::min(lo_u, c[0]), hi_u = std::max(hi_u, c[0]), lo_v = std::min(lo_v, c[1]),
        hi_v = std::max(hi_v, c[1]);
      if (u >= lo_u && u <= hi_u && v >= lo_v && v <= hi_v) next = kids[k], next_corner = cc;
    }
    face = next;
    corner = next_corner;
  }
  // Inverse of the (axis-aligned, possibly rotated/reflected) map corner0 + s e1 + t e3.
  double e1u = corner[1][0] - corner[0][0], e1v = corner[1][1] - corner[0][1];
  double e3u = corner[3][0] - corner[0][0], e3v = corner[3][1] - corner[0][1];
  double det = e1u * e3v - e1v * e3u, du = u - corner[0][0], dv = v - corner[0][1];
  return {face, (du * e3v - dv * e3u) / det, (e1u * dv - e1v * du) / det};
}

void bench_uniform(benchmark::State& state, const Model* m, int K) {
  Polygons refined = refine_uniform(m->mesh, K, RefineOptions{true});
  Far::TopologyRefiner* r = m->far.get();
  std::unique_ptr<Far::TopologyRefiner> fine = subdiv::test::far_base_refiner(m->mesh);
  Far::TopologyRefiner::UniformOptions uo(K);
  uo.fullTopologyInLastLevel = true;
  fine->RefineUniform(uo);
  (void)r;
  if (static_cast<int>(refined.points.size()) != fine->GetLevel(K).GetNumVertices())
    throw std::runtime_error("refine_uniform and Far disagree on the vertex count");
  Errors err;
  for (size_t i = 0; i < m->queries.size(); ++i) {
    const Query& q = m->queries[i];
    Located loc = locate(*fine, K, q.face, q.u, q.v);
    auto fv = fine->GetLevel(K).GetFaceVertices(loc.face);
    Vec3 c[4];
    for (int j = 0; j < 4; ++j)
      c[j] = Vec3(refined.points[fv[j]][0], refined.points[fv[j]][1], refined.points[fv[j]][2]);
    const double s = loc.s, t = loc.t;
    Vec3 P = (1 - s) * (1 - t) * c[0] + s * (1 - t) * c[1] + s * t * c[2] + (1 - s) * t * c[3];
    Vec3 Ps = (1 - t) * (c[1] - c[0]) + t * (c[2] - c[3]), Pt = (1 - s) * (c[3] - c[0]) + s * (c[2] - c[1]);
    err.add(*m, i, P, OpenMesh::cross(Ps, Pt).normalized(), 0, false);
  }
  size_t vertices = refined.points.size();
  for (auto _ : state) {
    Polygons p = refine_uniform(m->mesh, K, RefineOptions{true});
    benchmark::DoNotOptimize(p.points.data());
  }
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(vertices));
  err.report(state, false);
}

// ---- the stability sweep for docs/ACCURACY.md (mesh/primitives star disks, as tests/subdiv/ev_stability_test) ----
void write_sweep(const std::string& path) {
  std::ofstream out(path);
  out << "valence,lambda,mu,t,distance,H,K,k1,k2,normal_err,overflow\n";
  out.precision(17);
  for (int n : {3, 5, 6, 8, 16, 64}) {
    const StamEigen& e = stam_eigen(n);
    LimitEvaluator eval(make_star_disk(n, 4, StarDiskShape::Generic));
    LimitPoint ev = eval.evaluate(0, 0, 0);
    Vec3 nev = differential(ev).normal;
    for (int k = 1; k <= 300; ++k) {
      double t = std::pow(10.0, -k);
      LimitPoint p = eval.evaluate(0, t, t);
      Differential d = differential(p);
      double ne = std::atan2(OpenMesh::cross(d.normal, nev).norm(), OpenMesh::dot(d.normal, nev));
      out << n << "," << e.lambda << "," << e.mu << "," << t << "," << (p.P - ev.P).norm() << "," << d.H << "," << d.K
          << "," << d.k1 << "," << d.k2 << "," << ne << "," << d.overflow << "\n";
    }
  }
}

std::string find_model(const std::vector<std::string>& candidates) {
  for (const auto& c : candidates)
    if (std::filesystem::exists(c)) return c;
  return "";
}

}  // namespace

int main(int argc, char** argv) {
  std::string sweep_csv;
  std::vector<char*> args;
  for (int i = 0; i < argc; ++i) {
    if (std::strncmp(argv[i], "--sweep_csv=", 12) == 0)
      sweep_csv = argv[i] + 12;
    else
      args.push_back(argv[i]);
  }
  int n_args = static_cast<int>(args.size());
  benchmark::Initialize(&n_args, args.data());
  if (!sweep_csv.empty()) write_sweep(sweep_csv);

  const std::string shared = SUBDIV_SHARED_DIR, source = SUBDIV_SOURCE_DIR;
  static std::vector<std::unique_ptr<Model>> models;
  std::string cube = find_model({shared + "/models/opensubdiv/catmark_cube.obj", source + "/models/cube.obj"});
  std::string spot = find_model({shared + "/models/meshes/spot_control_mesh.obj"});
  if (!cube.empty()) models.push_back(load_model("cube", cube));
  if (!spot.empty()) models.push_back(load_model("spot", spot));
  for (const auto& m : models) {
    const Model* mp = m.get();
    benchmark::RegisterBenchmark((m->name + "/exact").c_str(), bench_exact, mp);
    for (int L = 2; L <= 10; ++L)
      benchmark::RegisterBenchmark((m->name + "/bfr/" + std::to_string(L)).c_str(), bench_bfr, mp, L);
    for (int K = 1; K <= 8; ++K)
      benchmark::RegisterBenchmark((m->name + "/uniform/" + std::to_string(K)).c_str(), bench_uniform, mp, K)
          ->Unit(benchmark::kMillisecond);
  }
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
