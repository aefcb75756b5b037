// `subdiv refine`: files it writes equal refine_uniform's result (which the other refine_*
// tests check against OpenSubdiv), --limit, -l 0 --limit, formats, and one-line errors
// with exit status 1 and no output file.
#include "cli_run.h"
#include "osd_oracle.h"

namespace subdiv::test {
namespace {

CliRun run(const std::string& args) { return run_subdiv(args, Stderr::Capture); }

class RefineCli : public ::testing::Test {
 protected:
  void SetUp() override {
    if (subdiv_binary().empty()) GTEST_SKIP() << "the subdiv binary is not built";
    dir_ = std::filesystem::temp_directory_path() / ("subdiv_refine_cli_" + std::to_string(::getpid()) + "_" +
                                                     ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::create_directories(dir_);
    Mesh m = cube_mesh();
    set_crease(m, 0, 1, 2.5);
    m.vertex_sharpness[6] = kInfiniteSharpness;
    mesh_ = m;
    input_ = (dir_ / "cube.obj").string();
    write_mesh(m, input_);
  }
  void TearDown() override {
    std::error_code ec;
    if (!dir_.empty()) std::filesystem::remove_all(dir_, ec);
  }
  std::filesystem::path dir_;
  std::string input_;
  Mesh mesh_;
};

void expect_same_points(const Polygons& file, const Polygons& ref) {
  ASSERT_EQ(file.points.size(), ref.points.size());
  ASSERT_EQ(file.n_faces(), ref.n_faces());
  EXPECT_EQ(file.face_vertices, ref.face_vertices);
  double worst = 0;
  for (size_t i = 0; i < ref.points.size(); ++i)
    for (int k = 0; k < 3; ++k) worst = std::max(worst, std::abs(file.points[i][k] - ref.points[i][k]));
  EXPECT_LE(worst, 1e-15);
}

TEST_F(RefineCli, WritesTheRefinedMesh) {
  const std::string out = (dir_ / "sub" / "cube2.obj").string();
  // -o into a directory that does not exist is refused (not created), naming it
  CliRun missing = run("refine '" + input_ + "' -l 2 -o '" + out + "'");
  EXPECT_EQ(missing.status, 1);
  EXPECT_NE(missing.err.find("does not exist"), std::string::npos) << missing.err;
  EXPECT_FALSE(std::filesystem::exists(dir_ / "sub"));
  std::filesystem::create_directories(dir_ / "sub");
  CliRun r = run("refine '" + input_ + "' -l 2 -o '" + out + "'");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("wrote"), std::string::npos);
  EXPECT_NE(r.out.find("96 faces"), std::string::npos) << r.out;
  const Polygons file = read_polygons(out, quiet_read(false));
  expect_same_points(file, refine_uniform(mesh_, 2));
  EXPECT_FALSE(file.creases.empty());  // sharpness 2.5 -> 0.5 remains after two levels
}

TEST_F(RefineCli, LimitAndLevelZeroLimit) {
  for (int K : {0, 1, 3}) {
    const std::string out = (dir_ / ("limit" + std::to_string(K) + ".off")).string();
    CliRun r = run("refine '" + input_ + "' -l " + std::to_string(K) + " --limit -o '" + out + "'");
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_NE(r.out.find("limit"), std::string::npos);
    RefineOptions o;
    o.limit = true;
    expect_same_points(read_polygons(out, quiet_read(false)), refine_uniform(mesh_, K, o));
  }
}

TEST_F(RefineCli, PlyOutput) {
  const std::string out = (dir_ / "c.ply").string();
  CliRun r = run("refine '" + input_ + "' -l 1 -o '" + out + "'");
  ASSERT_EQ(r.status, 0) << r.err;
  std::ifstream in(out);
  std::string magic;
  in >> magic;
  EXPECT_EQ(magic, "ply");
}

TEST_F(RefineCli, BadInputGivesOneLineAndNoFile) {
  const std::string out = (dir_ / "x.obj").string();
  struct Case {
    std::string args, needle;
  };
  const Case cases[] = {
      {"refine '" + input_ + "' -l 1 -o '" + (dir_ / "x.stl").string() + "'", "unsupported output format"},
      {"refine '" + input_ + "' -l -2 -o '" + out + "'", "-l"},
      {"refine '" + (dir_ / "missing.obj").string() + "' -l 1 -o '" + out + "'", "missing.obj"},
      {"refine '" + input_ + "' -l 17 -o '" + out + "'", "level 17"},
  };
  for (const auto& c : cases) {
    CliRun r = run(c.args);
    EXPECT_EQ(r.status, 1) << c.args;
    EXPECT_NE(r.err.find(c.needle), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_FALSE(std::filesystem::exists(out));
    EXPECT_FALSE(std::filesystem::exists(dir_ / "x.stl"));
  }
}

TEST_F(RefineCli, NonManifoldNeedsSplit) {
  // Three quads on one edge.
  Polygons p;
  p.points = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {1, -1, 0}, {0, -1, 0}, {1, 0, 1}, {0, 0, 1}};
  p.add_face({0, 1, 2, 3});
  p.add_face({1, 0, 5, 4});
  p.add_face({0, 1, 6, 7});
  const std::string in = (dir_ / "fin.obj").string();
  write_polygons(p, in);
  const std::string out = (dir_ / "fin2.obj").string();
  CliRun bad = run("refine '" + in + "' -l 1 -o '" + out + "'");
  EXPECT_EQ(bad.status, 1);
  EXPECT_NE(bad.err.find("fin.obj"), std::string::npos) << bad.err;
  EXPECT_EQ(std::count(bad.err.begin(), bad.err.end(), '\n'), 1) << bad.err;
  EXPECT_FALSE(std::filesystem::exists(out));
  CliRun ok = run("refine '" + in + "' -l 1 -o '" + out + "' --split-nonmanifold");
  ASSERT_EQ(ok.status, 0) << ok.err;
  EXPECT_NE(ok.err.find("warning"), std::string::npos);  // says what changed
  // The repaired mesh refines like Far refines it.
  const Mesh repaired = read_mesh(in, quiet_read(true));
  expect_matches_far(repaired, 1, "repaired fin");
  expect_same_points(read_polygons(out, quiet_read(false)), refine_uniform(repaired, 1));
}

}  // namespace
}  // namespace subdiv::test
