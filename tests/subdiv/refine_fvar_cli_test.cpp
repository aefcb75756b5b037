// `subdiv refine` with texture coordinates and vertex attributes (issue 25): the written vt are
// the library's refined values (themselves checked against Far in fvar_refine_osd_test), the
// default mode is the file's facevaryinginterpolateboundary tag else ALL, --fvar-interp and
// --varying are honoured and refused when wrong, PLY attributes come out by name.
#include "cli_run.h"
#include "osd_oracle.h"

#include <filesystem>
#include <fstream>

namespace subdiv::test {
namespace {

std::string out_path(const std::string& name) {
  auto dir = std::filesystem::temp_directory_path() / ("subdiv_refine_fvar_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  return (dir / name).string();
}

// Per-corner texture coordinates of a polygon file, face by face.
std::vector<double> corner_uvs(const Polygons& p) {
  std::vector<double> out;
  const FaceVarying* uv = p.data.channel("uv");
  if (!uv) return out;
  for (int c : uv->corners)
    for (int d = 0; d < uv->dim; ++d) out.push_back(uv->values[size_t(c) * uv->dim + d]);
  return out;
}

double max_diff(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size()) return 1e300;
  double m = 0;
  for (size_t i = 0; i < a.size(); ++i) m = std::max(m, std::abs(a[i] - b[i]));
  return m;
}

TEST(RefineFVarCli, WritesRefinedTextureCoordinatesForEachMode) {
  SUBDIV_REQUIRE_SHARED();
  const std::string in = shared_dir() + "/models/opensubdiv/catmark_fvar_bound1.obj";
  const Mesh mesh = read_mesh(in, quiet_read(false));
  const char* modes[] = {"none", "corners-only", "corners-plus1", "corners-plus2", "boundaries", "all"};
  std::vector<std::vector<double>> per_mode;
  for (int m = 0; m < 6; ++m) {
    const std::string out = out_path(std::string("bound1_") + modes[m] + ".obj");
    CliRun r = run_subdiv("refine " + in + " -l 2 -q --fvar-interp " + modes[m] + " -o " + out, Stderr::Capture);
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_NE(r.out.find("face-varying 'uv'"), std::string::npos) << r.out;
    const Polygons written = read_polygons(out, quiet_read(false));
    DataOptions ro;
    ro.fvar_interpolation = static_cast<FVarInterpolation>(m);
    const Polygons lib = refine_uniform(mesh, 2, {}, ro);
    EXPECT_EQ(written.face_vertices, lib.face_vertices);
    EXPECT_EQ(max_diff(corner_uvs(written), corner_uvs(lib)), 0.0) << modes[m];  // shortest round-trip text
    per_mode.push_back(corner_uvs(written));
  }
  EXPECT_GT(max_diff(per_mode[0], per_mode[5]), 1e-3);  // the modes differ on this shape
  // Default: no tag in this file, so OpenSubdiv's default, ALL.
  const std::string def = out_path("bound1_default.obj");
  ASSERT_EQ(run_subdiv("refine " + in + " -l 2 -q -o " + def).status, 0);
  EXPECT_EQ(max_diff(corner_uvs(read_polygons(def, quiet_read(false))), per_mode[5]), 0.0);
}

TEST(RefineFVarCli, DefaultModeIsTheFilesTag) {
  SUBDIV_REQUIRE_SHARED();
  // catmark_cubes_semisharp carries `t facevaryinginterpolateboundary 1/0/0 1` (corners-only).
  const std::string in = shared_dir() + "/models/opensubdiv/catmark_cubes_semisharp.obj";
  const std::string def = out_path("cubes_default.obj"), co = out_path("cubes_co.obj"), all = out_path("cubes_all.obj");
  ASSERT_EQ(run_subdiv("refine " + in + " -l 2 -q -o " + def).status, 0);
  ASSERT_EQ(run_subdiv("refine " + in + " -l 2 -q --fvar-interp corners-only -o " + co).status, 0);
  ASSERT_EQ(run_subdiv("refine " + in + " -l 2 -q --fvar-interp all -o " + all).status, 0);
  const auto d = corner_uvs(read_polygons(def, quiet_read(false)));
  EXPECT_EQ(max_diff(d, corner_uvs(read_polygons(co, quiet_read(false)))), 0.0);
  EXPECT_GT(max_diff(d, corner_uvs(read_polygons(all, quiet_read(false)))), 1e-6);
}

TEST(RefineFVarCli, BadOptionsAreRefusedWithoutOutput) {
  SUBDIV_REQUIRE_SHARED();
  const std::string in = shared_dir() + "/models/opensubdiv/catmark_fvar_bound1.obj";
  const std::string out = out_path("never.obj");
  CliRun a = run_subdiv("refine " + in + " -l 1 -q --fvar-interp smooth -o " + out, Stderr::Capture);
  EXPECT_EQ(a.status, 1);
  EXPECT_NE(a.err.find("--fvar-interp"), std::string::npos) << a.err;
  CliRun b = run_subdiv("refine " + in + " -l 1 -q --varying red -o " + out, Stderr::Capture);
  EXPECT_EQ(b.status, 1);
  EXPECT_NE(b.err.find("--varying: 'red' is not a vertex attribute"), std::string::npos) << b.err;
  EXPECT_FALSE(std::filesystem::exists(out));
}

TEST(RefineFVarCli, PlyAttributesRefinedByName) {
  // A grid with a colour and a scalar; `red` varying, the rest smooth.
  Mesh m = grid_mesh(3, 3);
  const size_t nv = m.n_vertices();
  VertexAttribute red{"red", {}, PlyType::Float32}, q{"quality", {}, PlyType::Float64};
  for (size_t v = 0; v < nv; ++v) red.values.push_back(float(17 * v % 256)), q.values.push_back(std::sin(double(v)));
  m.data.vertex_attributes = {red, q};
  const std::string in = out_path("grid_attrs.ply"), out = out_path("grid_attrs_l2.ply");
  write_mesh(m, in);
  CliRun r = run_subdiv("refine " + in + " -l 2 -q --varying red -o " + out, Stderr::Capture);
  ASSERT_EQ(r.status, 0) << r.err;
  const Polygons written = read_polygons(out, quiet_read(false));
  ASSERT_NE(written.data.attribute("red"), nullptr);
  ASSERT_NE(written.data.attribute("quality"), nullptr);
  EXPECT_EQ(written.data.attribute("red")->type, PlyType::Float32);
  const Mesh back = read_mesh(in, quiet_read(false));
  DataOptions ro;
  ro.varying = {"red"};
  const Polygons lib = refine_uniform(back, 2, {}, ro);
  EXPECT_EQ(written.data.attribute("quality")->values, lib.data.attribute("quality")->values);
  for (size_t v = 0; v < lib.points.size(); ++v)
    EXPECT_EQ(written.data.attribute("red")->values[v], double(float(lib.data.attribute("red")->values[v])));
}

}  // namespace
}  // namespace subdiv::test

namespace subdiv::test {
namespace {

TEST(RefineFVarCli, MemoryCheckCountsTheTextureCoordinates) {
  SUBDIV_REQUIRE_SHARED();
  const Mesh mesh = read_mesh(shared_dir() + "/models/opensubdiv/catmark_fvar_bound1.obj", quiet_read(false));
  const Level base = level_from_mesh(mesh);
  const std::int64_t positions = refine_bytes_estimate(base, 5);
  EXPECT_GT(refine_data_bytes_estimate(base, 5, mesh.data), positions / 4);
  set_memory_budget(positions + 1);  // enough for the positions, not for the UVs as well
  try {
    refine_uniform(mesh, 5);
    ADD_FAILURE() << "refine_uniform accepted a budget without room for the texture coordinates";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("with its texture coordinates"), std::string::npos) << e.what();
  }
  set_memory_budget(0);
  EXPECT_EQ(refine_uniform(mesh, 2).data.fvar.size(), 1u);
}

}  // namespace
}  // namespace subdiv::test

namespace subdiv::test {
namespace {

// PLY in (per-corner texcoord lists), PLY out: the refined texture coordinates come out as texcoord
// lists, equal to the library's (the same seams: PLY welds equal pairs at a vertex on both ends).
TEST(RefineFVarCli, PlyTexcoordInAndOut) {
  SUBDIV_REQUIRE_SHARED();
  const Mesh obj = read_mesh(shared_dir() + "/models/opensubdiv/catmark_fvar_bound2.obj", quiet_read(false));
  const std::string in = out_path("bound2.ply"), out = out_path("bound2_l2.ply");
  write_mesh(obj, in);
  CliRun r = run_subdiv("refine " + in + " -l 2 -q --fvar-interp corners-plus1 -o " + out, Stderr::Capture);
  ASSERT_EQ(r.status, 0) << r.err;
  const Polygons written = read_polygons(out, quiet_read(false));
  ASSERT_NE(written.data.channel("uv"), nullptr);
  DataOptions ro;
  ro.fvar_interpolation = FVarInterpolation::CornersPlus1;
  const Polygons lib = refine_uniform(read_mesh(in, quiet_read(false)), 2, {}, ro);
  EXPECT_EQ(max_diff(corner_uvs(written), corner_uvs(lib)), 0.0);
  EXPECT_EQ(corner_uvs(written).size(), 2 * written.face_vertices.size());
}

}  // namespace
}  // namespace subdiv::test
