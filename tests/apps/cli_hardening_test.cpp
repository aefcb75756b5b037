// What a new user meets at the edges: unknown commands and --version, option ranges, sizes that
// cannot fit refused at once with the estimate in the message (before any long loop), and the
// `flags` field of tessellation PLYs marking what would otherwise be unexplained nan.
#include "cli_run.h"
#include "test_paths.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <unistd.h>

namespace fs = std::filesystem;
using namespace subdiv;

namespace {

class CliHardening : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_FALSE(test::subdiv_binary().empty()) << "the subdiv CLI is not built";
    out = fs::temp_directory_path() / ("subdiv_hardening_" + std::to_string(::getpid()));
    fs::create_directories(out);
  }
  void TearDown() override { fs::remove_all(out); }
  // Exit 1, one line containing every part, nothing written, within SECONDS.
  void expect_refused(const std::string& args, const std::vector<std::string>& parts, double seconds = 10) {
    const auto t0 = std::chrono::steady_clock::now();
    const test::CliRun r = test::run_subdiv(args, test::Stderr::Capture, out);
    const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    EXPECT_EQ(r.status, 1) << args << "\n" << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << args << ":\n" << r.err;
    for (const auto& p : parts)
      EXPECT_NE(r.err.find(p), std::string::npos) << args << ": no '" << p << "' in " << r.err;
    EXPECT_TRUE(fs::is_empty(out)) << args;
    EXPECT_LT(took, seconds) << args;
  }
  fs::path out;
};

}  // namespace

TEST_F(CliHardening, UnknownAndMissingCommandsListTheCommands) {
  expect_refused("frob", {"unknown command 'frob'", "commands: ", "refine", "tessellate"});
  expect_refused("", {"no command given", "refine"});
  const test::CliRun v = test::run_subdiv("--version");
  EXPECT_EQ(v.status, 0);
  EXPECT_EQ(v.out, "subdiv 0.1.0\n");
}

TEST_F(CliHardening, NumericOptionsStateAndCheckTheirRange) {
  const std::string cube = "'" + test::model("cube.obj") + "'";
  expect_refused("refine " + cube + " -l -1 -o r.obj", {"--level", "not in range 0 to 64"});
  expect_refused("eval " + cube + " --grid 0 -o e.csv", {"--grid", "not in range 1 to 100000"});
  expect_refused("tessellate " + cube + " --grid 0 -o t.ply", {"--grid"});
  expect_refused("tessellate " + cube + " --tolerance 2 -o t.ply", {"--tolerance"});
  expect_refused("tessellate " + cube + " --tolerance 1e-3 --max-level 15 -o t.ply", {"--max-level"});
  expect_refused("info " + cube + " --max-memory 5", {"--max-memory", "expected a size"});
  const std::string help = test::run_subdiv("refine --help").out;
  EXPECT_NE(help.find("0..64"), std::string::npos) << help;
  if (SUBDIV_TEST_HAVE_RENDER) {  // built with the renderer (else render says why: cli_no_renderer_test)
    expect_refused("render " + cube + " --exposure -1 -o i.png", {"--exposure", "not in range"});
    expect_refused("render " + cube + " --msaa 0 -o i.png", {"--msaa"});
  }
}

TEST_F(CliHardening, SizesThatCannotFitAreRefusedAtOnceWithTheEstimate) {
  const std::string cube = "'" + test::model("cube.obj") + "'";
  // Level 64: the counts saturate instead of wrapping around; refused before any refinement.
  expect_refused("refine " + cube + " -l 64 -o r.obj", {"refine: level 64", "more than 2^60", "32-bit"}, 2);
  expect_refused("refine " + cube + " -l 31 -o r.obj", {"refine: level 31 would have", "faces"}, 2);
  // Level 10 of the cube (6.3 M faces) needs more than 100 MiB: refused with the estimate.
  expect_refused("refine " + cube + " -l 10 -o r.obj --max-memory 100M",
                 {"refine: level 10 (6291456 faces) needs about", "GiB but only 100.0 MiB is available (--max-memory)"},
                 2);
  expect_refused("--max-memory 100M tessellate " + cube + " --grid 100000 -o t.ply",
                 {"tessellate --grid 100000 (120000000000 triangles) needs about", "(--max-memory)"}, 2);
  expect_refused("tessellate " + cube + " --grid 100000 -o t.ply", {"needs about", "TiB", "(MemAvailable)"}, 2);
  // 6 faces x 100000^2 samples = 6e10 rows: 894 GiB of samples, refused by memory; with the budget
  // raised to 1T, the 33 TiB of CSV rows (about 600 bytes each) are refused by the disk.
  expect_refused("eval " + cube + " --grid 100000 -o e.csv",
                 {"eval --grid 100000 (60000000000 samples) needs about 894.07 GiB"}, 2);
  expect_refused("--max-memory 1T eval " + cube + " --grid 100000 -o e.csv",
                 {"e.csv: the output would take about 32.74 TiB", "is free"}, 2);
}

TEST_F(CliHardening, TessellationPlyFlagsTheEvPoints) {
  // The cube's 8 corners are EVs: uniform grid vertices there have nan curvature, flagged 1.
  const test::CliRun r =
      test::run_subdiv("tessellate '" + test::model("cube.obj") + "' --grid 4 -o t.ply", test::Stderr::Capture, out);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("flagged vertices: 8 EV points"), std::string::npos) << r.out;
  std::ifstream in(out / "t.ply");
  std::string line;
  std::vector<std::string> props;
  size_t nv = 0;
  while (std::getline(in, line) && line != "end_header") {
    std::istringstream ls(line);
    std::string a, b, c;
    ls >> a >> b >> c;
    if (a == "element" && b == "vertex") nv = std::stoul(c);
    if (a == "property" && b != "list") props.push_back(c);
  }
  const auto col = [&](const std::string& n) { return std::find(props.begin(), props.end(), n) - props.begin(); };
  ASSERT_LT(col("flags"), static_cast<long>(props.size()));
  int ev = 0, unflagged_nan = 0, bad_normals = 0;
  for (size_t v = 0; v < nv && std::getline(in, line); ++v) {
    std::istringstream ls(line);
    std::vector<double> x;
    for (std::string t; ls >> t;) x.push_back(std::strtod(t.c_str(), nullptr));
    const int flags = static_cast<int>(x[col("flags")]);
    ev += flags & 1;
    if (std::isnan(x[col("K")]) && !(flags & 1)) ++unflagged_nan;
    const double n2 = x[col("nx")] * x[col("nx")] + x[col("ny")] * x[col("ny")] + x[col("nz")] * x[col("nz")];
    if (!(std::abs(n2 - 1) < 1e-6)) ++bad_normals;
  }
  EXPECT_EQ(ev, 8);
  EXPECT_EQ(unflagged_nan, 0);
  EXPECT_EQ(bad_normals, 0);
}

// An adaptive tessellation that cannot reach --tolerance within --max-level is a result that did
// not converge: exit 3 with one line naming the face of the largest deviation and the reason
// (the file is written: it is the finest tessellation the level allows); 0 with
// --allow-unconverged; a tolerance that is met exits 0 with nothing on stderr.
TEST_F(CliHardening, TessellateToleranceNotMetExitsThreeAndSaysWhere) {
  const std::string cube = "'" + test::model("cube.obj") + "'", ply = "'" + (out / "t.ply").string() + "'";
  const test::CliRun r = test::run_subdiv(
      "tessellate " + cube + " --tolerance 1e-9 --max-level 1 -o " + ply + " --json", test::Stderr::Capture);
  EXPECT_EQ(r.status, 3) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  for (const char* part :
       {"not converged: tolerance 1e-09 not met: --max-level 1 reached", "at face ", "--allow-unconverged"})
    EXPECT_NE(r.err.find(part), std::string::npos) << r.err;
  EXPECT_NE(r.out.find("\"unconverged_reason\""), std::string::npos) << r.out;
  EXPECT_TRUE(fs::exists(out / "t.ply"));
  EXPECT_EQ(
      test::run_subdiv("tessellate " + cube + " --tolerance 1e-9 --max-level 1 -o " + ply + " --allow-unconverged")
          .status,
      0);
  const test::CliRun ok = test::run_subdiv("tessellate " + cube + " --tolerance 1e-2 -o " + ply, test::Stderr::Capture);
  EXPECT_EQ(ok.status, 0) << ok.err;
  EXPECT_TRUE(ok.err.empty()) << ok.err;
}

// integrate names the faces whose patches did not converge and why (catmark_flap at --tol 1e-10:
// faces 1 and 2 at its infinitely sharp boundary corners, where H^2 diverges and the Gauss orders
// still disagree at the split limit; catmark_pyramid_creases0, used here before, converges now
// that semi-sharp corners are summed past their decay), exits 3, and 0 with --allow-unconverged.
TEST_F(CliHardening, IntegrateUnconvergedNamesTheFaces) {
  const std::string shared = test::shared_dir();
  if (shared.empty()) GTEST_SKIP() << "../shared is absent";
  const std::string in = "'" + shared + "/models/opensubdiv/catmark_flap.obj'";
  const test::CliRun r = test::run_subdiv("integrate " + in + " --tol 1e-10", test::Stderr::Capture);
  EXPECT_EQ(r.status, 3) << r.out;
  EXPECT_NE(r.out.find("converged: no: "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("faces 1, 2: Gauss orders disagree at the order and split limits"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("largest at face 2"), std::string::npos) << r.out;
  EXPECT_NE(r.err.find("not converged (exit 3; --allow-unconverged accepts it)"), std::string::npos) << r.err;
  EXPECT_EQ(test::run_subdiv("integrate " + in + " --tol 1e-10 --allow-unconverged").status, 0);
}
