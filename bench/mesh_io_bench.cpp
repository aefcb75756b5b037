// Reading PLY: our reader (mesh/ply_read.cpp: ASCII and binary, positions and faces, one-line
// errors with the line or byte) against OpenMesh's PLY reader (OpenMesh::IO::read_mesh) in the
// same run, on Spot refined to level 5 (184k quads) written by our writer as ASCII and binary PLY.
// Timed, each: the file to a half-edge mesh (ours: read_mesh = parse + build_mesh with its
// manifold checks; OpenMesh: read_mesh into a PolyMesh with double points), and ours' parse
// alone (read_polygons). The files are read once before timing (page cache warm).
//
//   build/bench/mesh_io_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include "mesh/mesh.h"
#include "mesh/mesh_io.h"
#include "subdiv/refine/refine.h"

#include <OpenMesh/Core/IO/MeshIO.hh>
#include <benchmark/benchmark.h>

#include <cstdio>
#include <filesystem>
#include <string>

namespace {

// The two files, written once (level 5 Spot, ours' writer).
const std::string& ply_file(bool binary) {
  static std::string paths[2];
  std::string& p = paths[binary];
  if (p.empty()) {
    const subdiv::Mesh spot = subdiv::read_mesh(std::string(SUBDIV_SHARED_DIR) + "/models/meshes/spot_control_mesh.obj");
    subdiv::Polygons level = subdiv::refine_uniform(spot, 5);
    level.data = {};  // positions and faces only (Spot's refined texture coordinates would add texcoord lists)
    p = (std::filesystem::temp_directory_path() / (binary ? "subdiv_bench_spot5_bin.ply" : "subdiv_bench_spot5.ply"))
            .string();
    subdiv::WriteOptions w;
    w.binary = binary;
    subdiv::write_polygons(level, p, w);
    (void)subdiv::read_polygons(p);  // warm the page cache
  }
  return p;
}

void BM_Ours_ReadMesh(benchmark::State& state) {
  const std::string& path = ply_file(state.range(0));
  size_t faces = 0;
  for (auto _ : state) {
    subdiv::Mesh m = subdiv::read_mesh(path);
    faces = m.poly.n_faces();
    benchmark::DoNotOptimize(m);
  }
  state.counters["faces"] = double(faces);
}

void BM_Ours_ParseOnly(benchmark::State& state) {
  const std::string& path = ply_file(state.range(0));
  for (auto _ : state) {
    subdiv::Polygons p = subdiv::read_polygons(path);
    benchmark::DoNotOptimize(p);
  }
}

void BM_OpenMesh_ReadMesh(benchmark::State& state) {
  const std::string& path = ply_file(state.range(0));
  size_t faces = 0;
  for (auto _ : state) {
    subdiv::PolyMesh m;
    OpenMesh::IO::Options opt = state.range(0) ? OpenMesh::IO::Options::Binary : OpenMesh::IO::Options::Default;
    if (!OpenMesh::IO::read_mesh(m, path, opt)) state.SkipWithError("OpenMesh could not read the file");
    faces = m.n_faces();
    benchmark::DoNotOptimize(m);
  }
  state.counters["faces"] = double(faces);
}

// Arg: 0 ASCII, 1 binary little-endian.
BENCHMARK(BM_Ours_ReadMesh)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_OpenMesh_ReadMesh)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Ours_ParseOnly)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
