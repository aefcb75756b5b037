// Uniform Catmull-Clark refinement: our CSR engine (subdiv/refine/refine.h) against OpenSubdiv Far
// (TopologyRefinerFactory + RefineUniform + PrimvarRefinerReal<double>::Interpolate) and
// OpenMesh's CatmullClarkT, single-threaded, in the same run.
//
// Inputs: a 24,576-face quad sphere (cube faces split 64x64, projected to the unit
// sphere) at levels 1..4, and ../shared/models/meshes/spot_control_mesh.obj at level 6.
// Timed: from the control mesh's face lists to the last level's topology and positions
// (our Level build + refinement; Far's factory + refinement + interpolation). The BM_SphereUV rows
// add a texture-coordinate channel with seams (see sphere_uv) to both engines. Output
// buffers are reused between iterations and repetitions for ours and Far's primvars; OpenMesh refines a
// fresh copy of the mesh each iteration (the copy is not timed).
//
//   build/bench/refine_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true [--cold]
#include "mesh/mesh.h"
#include "mesh/mesh_io.h"
#include "subdiv/refine/refine.h"

#include <OpenMesh/Tools/Subdivider/Uniform/CatmullClarkT.hh>
#include <benchmark/benchmark.h>
#include <opensubdiv/far/primvarRefiner.h>
#include <opensubdiv/far/topologyDescriptor.h>
#include <opensubdiv/far/topologyRefinerFactory.h>

#include <malloc.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

namespace {

using namespace subdiv;
namespace Far = OpenSubdiv::Far;
namespace Sdc = OpenSubdiv::Sdc;

struct Input {
  Mesh mesh;
  std::vector<int> face_sizes, face_verts;
  std::vector<Vec3> points;
};

Input from_mesh(Mesh m) {
  Input in;
  in.mesh = std::move(m);
  for (auto f : in.mesh.poly.faces()) {
    int n = 0;
    for (auto v : in.mesh.poly.fv_ccw_range(f)) {
      in.face_verts.push_back(v.idx());
      ++n;
    }
    in.face_sizes.push_back(n);
  }
  in.points = mesh_points(in.mesh);
  return in;
}

// Cube faces split n x n, projected to the unit sphere (6 n^2 quads, closed).
Input quad_sphere(int n) {
  Mesh m;
  std::vector<PolyMesh::VertexHandle> vh;
  auto key = [&](int i, int j, int k) { return (i * (n + 1) + j) * (n + 1) + k; };
  std::vector<int> index((n + 1) * (n + 1) * (n + 1), -1);
  auto vertex = [&](int i, int j, int k) {
    int& id = index[key(i, j, k)];
    if (id < 0) {
      Vec3 p(2.0 * i / n - 1, 2.0 * j / n - 1, 2.0 * k / n - 1);
      id = static_cast<int>(vh.size());
      vh.push_back(m.poly.add_vertex(p.normalized()));
    }
    return vh[id];
  };
  // For each cube face: fixed axis a at value s (0 or n); the other two axes span the grid.
  for (int a = 0; a < 3; ++a)
    for (int s : {0, n})
      for (int u = 0; u < n; ++u)
        for (int v = 0; v < n; ++v) {
          auto at = [&](int uu, int vv) {
            int c[3];
            c[a] = s;
            c[(a + 1) % 3] = uu;
            c[(a + 2) % 3] = vv;
            return vertex(c[0], c[1], c[2]);
          };
          std::vector<PolyMesh::VertexHandle> f{at(u, v), at(u + 1, v), at(u + 1, v + 1), at(u, v + 1)};
          if (s == 0) std::reverse(f.begin(), f.end());  // outward orientation
          m.poly.add_face(f);
        }
  m.sync_tags();
  return from_mesh(std::move(m));
}

const Input& sphere() {
  static const Input in = quad_sphere(64);
  return in;
}

const Input* spot() {
  static std::unique_ptr<Input> in;
  static bool tried = false;
  if (!tried) {
    tried = true;
    try {
      in = std::make_unique<Input>(
          from_mesh(read_mesh(std::string(SUBDIV_SHARED_DIR) + "/models/meshes/spot_control_mesh.obj")));
    } catch (const std::exception&) {}
  }
  return in.get();
}

void set_counters(benchmark::State& state, long faces) {
  state.counters["faces"] = static_cast<double>(faces);
  state.counters["Mfaces/s"] =
      benchmark::Counter(static_cast<double>(faces) * state.iterations() / 1e6, benchmark::Counter::kIsRate);
}

void run_ours_tasks(benchmark::State& state, const Input& in, int levels, bool two_tasks) {
  // Shared by all runs so that repetitions reuse warm buffers (first-touch is slow here).
  static UniformRefiner refiner;
  static Level base;
  const SchemeOptions options;
  for (auto _ : state) {
    base.n_vertices = static_cast<int>(in.points.size());
    base.face_verts = in.face_verts;
    base.face_offsets.assign(1, 0);
    for (int n : in.face_sizes) base.face_offsets.push_back(base.face_offsets.back() + n);
    base.build_edges();
    if (base.n_faces() * 4 == static_cast<int>(base.face_verts.size())) base.face_offsets.clear();
    refiner.refine(base, in.points, options, levels, two_tasks);
    benchmark::DoNotOptimize(refiner.points().data());
  }
  set_counters(state, refiner.level().n_faces());
}

void run_ours(benchmark::State& state, const Input& in, int levels) { run_ours_tasks(state, in, levels, false); }
// Optional column: connectivity and points of each level as two concurrent TBB tasks.
void run_ours_tbb(benchmark::State& state, const Input& in, int levels) { run_ours_tasks(state, in, levels, true); }

struct FarPoint {
  double p[3];
  void Clear(void* = nullptr) { p[0] = p[1] = p[2] = 0; }
  void AddWithWeight(const FarPoint& s, double w) {
    p[0] += w * s.p[0];
    p[1] += w * s.p[1];
    p[2] += w * s.p[2];
  }
};

void run_far(benchmark::State& state, const Input& in, int levels) {
  Far::TopologyDescriptor desc;
  desc.numVertices = static_cast<int>(in.points.size());
  desc.numFaces = static_cast<int>(in.face_sizes.size());
  desc.numVertsPerFace = in.face_sizes.data();
  desc.vertIndicesPerFace = in.face_verts.data();
  Sdc::Options so;
  so.SetVtxBoundaryInterpolation(Sdc::Options::VTX_BOUNDARY_EDGE_ONLY);
  using Factory = Far::TopologyRefinerFactory<Far::TopologyDescriptor>;
  static std::vector<std::vector<FarPoint>> buffers;  // reused like ours
  buffers.resize(std::max<size_t>(buffers.size(), levels + 1));
  buffers[0].resize(in.points.size());
  for (size_t i = 0; i < in.points.size(); ++i)
    for (int k = 0; k < 3; ++k) buffers[0][i].p[k] = in.points[i][k];
  long faces = 0;
  for (auto _ : state) {
    std::unique_ptr<Far::TopologyRefiner> r(Factory::Create(desc, Factory::Options(Sdc::SCHEME_CATMARK, so)));
    Far::TopologyRefiner::UniformOptions uo(levels);
    uo.fullTopologyInLastLevel = true;
    r->RefineUniform(uo);
    Far::PrimvarRefinerReal<double> pr(*r);
    for (int k = 1; k <= levels; ++k) {
      buffers[k].resize(r->GetLevel(k).GetNumVertices());
      FarPoint* src = buffers[k - 1].data();
      FarPoint* dst = buffers[k].data();
      pr.Interpolate(k, src, dst);
    }
    benchmark::DoNotOptimize(buffers[levels].data());
    faces = r->GetLevel(levels).GetNumFaces();
  }
  set_counters(state, faces);
}

void run_openmesh(benchmark::State& state, const Input& in, int levels) {
  long faces = 0;
  for (auto _ : state) {
    state.PauseTiming();
    PolyMesh m = in.mesh.poly;
    state.ResumeTiming();
    OpenMesh::Subdivider::Uniform::CatmullClarkT<PolyMesh> cc;
    cc.attach(m);
    cc(levels);
    cc.detach();
    benchmark::DoNotOptimize(m.points());
    faces = static_cast<long>(m.n_faces());
    state.PauseTiming();
    m.clear();  // free outside the timed region
    state.ResumeTiming();
  }
  set_counters(state, faces);
}

void BM_Sphere_Ours(benchmark::State& s) { run_ours(s, sphere(), static_cast<int>(s.range(0))); }
void BM_Sphere_OursTBB(benchmark::State& s) { run_ours_tbb(s, sphere(), static_cast<int>(s.range(0))); }
void BM_Sphere_Far(benchmark::State& s) { run_far(s, sphere(), static_cast<int>(s.range(0))); }
void BM_Sphere_OpenMesh(benchmark::State& s) { run_openmesh(s, sphere(), static_cast<int>(s.range(0))); }

template <void (*RUN)(benchmark::State&, const Input&, int)>
void BM_Spot(benchmark::State& s) {
  if (!spot()) {
    s.SkipWithError("../shared/models/meshes/spot_control_mesh.obj not found");
    return;
  }
  RUN(s, *spot(), static_cast<int>(s.range(0)));
}

// ---- Face-varying data (issue 25): positions plus one UV channel. ----
// The quad sphere with a texture chart per cube face (so seams along the cube's 12 edges, a UV
// value at every corner, 6 (n+1)^2 values). Ours: fvar_base_level + UniformRefiner with the
// channel; Far: a descriptor with the channel, RefineUniform, Interpolate and
// InterpolateFaceVarying. The UV cost of each engine is its (P + UV) time minus its P time.
struct UvInput {
  std::vector<int> corners;
  std::vector<double> values;
};

const UvInput& sphere_uv() {
  static const UvInput uv = [] {
    const Input& in = sphere();
    const int n = 64;
    // Chart of each face and the (u, v) grid position of each corner, recomputed from positions:
    // the cube face is the dominant axis of the face centre, (u, v) the other two cube coordinates.
    UvInput out;
    std::vector<int> index(6 * (n + 1) * (n + 1), -1);
    size_t k = 0;
    for (size_t f = 0; f < in.face_sizes.size(); ++f) {
      Vec3 c(0, 0, 0);
      for (int i = 0; i < 4; ++i) c += in.points[in.face_verts[k + i]];
      int a = 0;
      for (int d = 1; d < 3; ++d)
        if (std::abs(c[d]) > std::abs(c[a])) a = d;
      const int chart = 2 * a + (c[a] > 0);
      for (int i = 0; i < 4; ++i, ++k) {
        const Vec3& p = in.points[in.face_verts[k]];
        // Back to the cube: scale so that the dominant coordinate is +-1.
        const Vec3 q = p / std::abs(p[a]);
        const int u = static_cast<int>(std::lround((q[(a + 1) % 3] + 1) * n / 2));
        const int v = static_cast<int>(std::lround((q[(a + 2) % 3] + 1) * n / 2));
        int& id = index[(chart * (n + 1) + u) * (n + 1) + v];
        if (id < 0) {
          id = static_cast<int>(out.values.size() / 2);
          out.values.push_back((chart + static_cast<double>(u) / n) / 6.0);
          out.values.push_back(static_cast<double>(v) / n);
        }
        out.corners.push_back(id);
      }
    }
    return out;
  }();
  return uv;
}

FVarInterpolation bench_mode(int m) { return static_cast<FVarInterpolation>(m); }

void BM_SphereUV_Ours(benchmark::State& state) {
  const Input& in = sphere();
  const UvInput& uv = sphere_uv();
  const int levels = static_cast<int>(state.range(0));
  static UniformRefiner refiner;
  static Level base;
  const SchemeOptions options;
  static RefineData data;  // reused like the refiner's buffers
  for (auto _ : state) {
    base.n_vertices = static_cast<int>(in.points.size());
    base.face_verts = in.face_verts;
    base.face_offsets.clear();  // all quads
    base.build_edges();
    data.channels.resize(1);
    fvar_base_level(base, BoundaryInterpolation::EdgeOnly, bench_mode(int(state.range(1))), uv.corners, uv.values, 2,
                    data.channels[0]);
    refiner.refine(base, in.points, options, levels, data);
    benchmark::DoNotOptimize(data.channels[0].values.data());
  }
  set_counters(state, refiner.level().n_faces());
}

struct FarUv {
  double p[2];
  void Clear(void* = nullptr) { p[0] = p[1] = 0; }
  void AddWithWeight(const FarUv& s, double w) {
    p[0] += w * s.p[0];
    p[1] += w * s.p[1];
  }
};

void BM_SphereUV_Far(benchmark::State& state) {
  const Input& in = sphere();
  const UvInput& uv = sphere_uv();
  const int levels = static_cast<int>(state.range(0));
  Far::TopologyDescriptor::FVarChannel ch;
  ch.numValues = static_cast<int>(uv.values.size() / 2);
  ch.valueIndices = uv.corners.data();
  Far::TopologyDescriptor desc;
  desc.numVertices = static_cast<int>(in.points.size());
  desc.numFaces = static_cast<int>(in.face_sizes.size());
  desc.numVertsPerFace = in.face_sizes.data();
  desc.vertIndicesPerFace = in.face_verts.data();
  desc.numFVarChannels = 1;
  desc.fvarChannels = &ch;
  Sdc::Options so;
  so.SetVtxBoundaryInterpolation(Sdc::Options::VTX_BOUNDARY_EDGE_ONLY);
  so.SetFVarLinearInterpolation(static_cast<Sdc::Options::FVarLinearInterpolation>(state.range(1)));
  using Factory = Far::TopologyRefinerFactory<Far::TopologyDescriptor>;
  static std::vector<std::vector<FarPoint>> P;
  static std::vector<std::vector<FarUv>> U;
  P.resize(std::max<size_t>(P.size(), levels + 1));
  U.resize(std::max<size_t>(U.size(), levels + 1));
  P[0].resize(in.points.size());
  for (size_t i = 0; i < in.points.size(); ++i)
    for (int k = 0; k < 3; ++k) P[0][i].p[k] = in.points[i][k];
  U[0].resize(uv.values.size() / 2);
  for (size_t i = 0; i < U[0].size(); ++i) U[0][i].p[0] = uv.values[2 * i], U[0][i].p[1] = uv.values[2 * i + 1];
  long faces = 0;
  for (auto _ : state) {
    std::unique_ptr<Far::TopologyRefiner> r(Factory::Create(desc, Factory::Options(Sdc::SCHEME_CATMARK, so)));
    Far::TopologyRefiner::UniformOptions uo(levels);
    uo.fullTopologyInLastLevel = true;
    r->RefineUniform(uo);
    Far::PrimvarRefinerReal<double> pr(*r);
    for (int k = 1; k <= levels; ++k) {
      P[k].resize(r->GetLevel(k).GetNumVertices());
      U[k].resize(r->GetLevel(k).GetNumFVarValues(0));
      FarPoint* dst = P[k].data();
      pr.Interpolate(k, P[k - 1].data(), dst);
      FarUv* udst = U[k].data();
      pr.InterpolateFaceVarying(k, U[k - 1].data(), udst, 0);
    }
    benchmark::DoNotOptimize(U[levels].data());
    faces = r->GetLevel(levels).GetNumFaces();
  }
  set_counters(state, faces);
}

// Positions only, in the same run as the UV rows (the baseline of the ratios).
BENCHMARK(BM_Sphere_Ours)->Name("BM_SphereP_Ours")->Arg(4)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Sphere_Far)->Name("BM_SphereP_Far")->Arg(4)->Unit(benchmark::kMillisecond)->UseRealTime();
// (level, FVarLinearInterpolation): 5 = ALL (OpenSubdiv's default), 0 = NONE (smooth UVs).
BENCHMARK(BM_SphereUV_Ours)->Args({4, 5})->Args({4, 0})->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_SphereUV_Far)->Args({4, 5})->Args({4, 0})->Unit(benchmark::kMillisecond)->UseRealTime();

BENCHMARK(BM_Sphere_Ours)->DenseRange(1, 4)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Sphere_OursTBB)->DenseRange(1, 4)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Sphere_Far)->DenseRange(1, 4)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Sphere_OpenMesh)->DenseRange(1, 4)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_TEMPLATE(BM_Spot, run_ours)->Name("BM_Spot_Ours")->Arg(6)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_TEMPLATE(BM_Spot, run_ours_tbb)
    ->Name("BM_Spot_OursTBB")
    ->Arg(6)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_TEMPLATE(BM_Spot, run_far)->Name("BM_Spot_Far")->Arg(6)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_TEMPLATE(BM_Spot, run_openmesh)
    ->Name("BM_Spot_OpenMesh")
    ->Arg(6)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace

// Keep freed memory in the heap so that every engine refines into warm pages: on this VM
// a first touch costs ~10 us per 4 KiB page, which would otherwise dominate Far's and
// OpenMesh's times (they allocate their levels afresh on every run). Pass --cold to
// measure with the default allocator settings instead.
int main(int argc, char** argv) {
  bool cold = false;
  for (int i = 1; i < argc; ++i)
    if (std::string(argv[i]) == "--cold") {
      cold = true;
      for (int j = i; j + 1 < argc; ++j) argv[j] = argv[j + 1];
      --argc;
      break;
    }
  if (!cold) {
    mallopt(M_MMAP_MAX, 0);  // no mmap: large blocks come from (and return to) the heap
    mallopt(M_TRIM_THRESHOLD, -1);
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
