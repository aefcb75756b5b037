// `subdiv optimize` and `subdiv smooth`: outputs, report, gradient, frames, bad specs, signals.
#include "cli_run.h"
#include "test_paths.h"

#include "mesh/mesh_io.h"
#include "mesh/primitives.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <chrono>
#include <csignal>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <thread>

namespace fs = std::filesystem;
using namespace subdiv;

namespace {

fs::path fresh_dir(const std::string& name) {
  fs::path d = fs::temp_directory_path() / ("subdiv_cli_optimize_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

Mesh bumpy_tube() {
  Mesh tube = make_tube(12, 6, 1.0, 1.0);  // an open tube with a deterministic bumpy interior
  int k = 0;
  for (auto v : tube.poly.vertices())
    if (!tube.poly.is_boundary(v)) tube.poly.point(v) *= 1.0 + 0.15 * std::sin(1.7 * k++);
  return tube;
}

double rms_deviation(const Mesh& a, const Mesh& b) {  // RMS control-point move / bbox diagonal
  Vec3 lo(INFINITY, INFINITY, INFINITY), hi = -lo;
  double s2 = 0;
  for (auto v : a.poly.vertices()) {
    const Vec3 p = a.poly.point(v);
    lo.minimize(p), hi.maximize(p);
    s2 += (b.poly.point(v) - p).sqrnorm();
  }
  return std::sqrt(s2 / double(a.n_vertices())) / (hi - lo).norm();
}

TEST(CliOptimize, WillmoreWithVolumeKeptWritesMeshReportGradientAndFrames) {
  SUBDIV_SKIP_UNDER_SANITIZERS(
      "a Willmore solve with the volume kept; the CLI's files are written instrumented by "
      "SmoothPresetKeepsTheBoundaryAndLowersThinPlate");
  const fs::path d = fresh_dir("run");
  const std::string out = (d / "out.obj").string();
  const auto r = test::run_subdiv("optimize " + test::model("genus2.obj") +
                                      " --energy willmore=1 --keep volume --max-iter 15 --allow-unconverged -o " + out +
                                      " --report " + (d / "r.json").string() + " --gradient " + (d / "g.ply").string() +
                                      " --frames " + (d / "frames").string() + " --frames-every 5",
                                  test::Stderr::Merge);
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("wrote " + out), std::string::npos) << r.out;
  std::ifstream in(d / "r.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_EQ(j["solver"], "lbfgs");
  EXPECT_EQ(j["constraint_method"], "scaling");
  const double w0 = j["energies_before"]["willmore"], w1 = j["energies_after"]["willmore"];
  EXPECT_LT(w1, w0);
  EXPECT_NEAR(double(j["kept"]["relative_change"]), 0.0, 1e-9);
  EXPECT_GE(int(j["iterations"]), 1);
  EXPECT_EQ(j["history"].size(), size_t(int(j["iterations"]) + 1));
  // Frames 0, 5, 10, 15 at most; each reads back with the input's topology.
  int frames = 0;
  for (const auto& e : fs::directory_iterator(d / "frames")) {
    EXPECT_EQ(read_mesh(e.path().string()).n_faces(), 50u);
    ++frames;
  }
  EXPECT_GE(frames, 2);
  std::ifstream ply(d / "g.ply");
  std::string header((std::istreambuf_iterator<char>(ply)), {});
  EXPECT_NE(header.find("element vertex 48"), std::string::npos);
  EXPECT_NE(header.find("property double gx"), std::string::npos);
  EXPECT_NE(header.find("property double magnitude"), std::string::npos);
  fs::remove_all(d);
}

TEST(CliOptimize, SmoothPresetKeepsTheBoundaryAndLowersThinPlate) {
  const fs::path d = fresh_dir("smooth");
  const std::string in = (d / "tube.obj").string(), out = (d / "s.obj").string();
  write_mesh(bumpy_tube(), in);
  const auto r = test::run_subdiv(
      "smooth " + in + " -q --max-iter 40 --allow-unconverged -o " + out + " --report " + (d / "r.json").string(),
      test::Stderr::Merge);
  ASSERT_EQ(r.status, 0) << r.out;
  const Mesh a = read_mesh(in), b = read_mesh(out);
  for (auto v : a.poly.vertices()) {
    if (a.poly.is_boundary(v)) {
      EXPECT_EQ(a.poly.point(v), b.poly.point(v));
    }
  }
  std::ifstream report(d / "r.json");
  const nlohmann::json j = nlohmann::json::parse(report);
  EXPECT_LT(double(j["energies_after"]["thinplate"]), double(j["energies_before"]["thinplate"]));
  fs::remove_all(d);
}

// `smooth --strength S` spans barely (0.1) to very smooth (10): the deviation from the input grows
// by more than ten times a step and the thin plate falls further. On Spot (shared models, 95 s a
// run, so measured once: docs/OPTIMIZE.md): RMS 1e-4, 2.7e-3, 3.9e-2 of the diagonal.
TEST(CliOptimize, SmoothStrengthSpansBarelyToVerySmooth) {
  SUBDIV_SKIP_UNDER_SANITIZERS("three smoothing runs; the preset runs instrumented in SmoothPresetKeepsTheBoundary");
  const fs::path d = fresh_dir("strength");
  const std::string in = (d / "tube.obj").string();
  const Mesh tube = bumpy_tube();
  write_mesh(tube, in);
  double last_dev = 0, last_tp = INFINITY;
  for (const std::string s : {"0.1", "1", "10"}) {
    const std::string out = (d / ("s" + s + ".obj")).string(), rep = (d / ("s" + s + ".json")).string();
    const auto r = test::run_subdiv("smooth " + in + " -q --strength " + s + " -o " + out + " --report " + rep,
                                    test::Stderr::Merge);
    ASSERT_EQ(r.status, 0) << s << "\n" << r.out;
    std::ifstream report(rep);
    const nlohmann::json j = nlohmann::json::parse(report);
    const double dev = rms_deviation(tube, read_mesh(out)), tp = j["energies_after"]["thinplate"];
    std::printf("strength %s: RMS deviation %.3g of the diagonal, thin plate %.4g -> %.4g, %d iterations\n", s.c_str(),
                dev, double(j["energies_before"]["thinplate"]), tp, int(j["iterations"]));
    EXPECT_DOUBLE_EQ(double(j["displacement"]), 0.01 * std::stod(s));
    EXPECT_LT(dev, 0.01 * std::stod(s));  // fidelity balances the thin plate at that displacement
    EXPECT_GT(dev, 5 * last_dev) << s;
    EXPECT_LT(tp, last_tp) << s;
    last_dev = dev, last_tp = tp;
  }
  fs::remove_all(d);
}

// Without --energy, optimize is the smooth preset (the same file, bit for bit); the limit is the
// documented 500; a bare shape energy on a closed surface needs --force and then warns once.
TEST(CliOptimize, DefaultsProtectTheShape) {
  const fs::path d = fresh_dir("defaults");
  const std::string in = (d / "tube.obj").string();
  write_mesh(bumpy_tube(), in);
  const std::string a = (d / "a.obj").string(), b = (d / "b.obj").string();
  const auto ra = test::run_subdiv(
      "optimize " + in + " -q --max-iter 20 --allow-unconverged -o " + a + " --report " + (d / "a.json").string(),
      test::Stderr::Merge);
  const auto rb =
      test::run_subdiv("smooth " + in + " -q --max-iter 20 --allow-unconverged -o " + b, test::Stderr::Merge);
  ASSERT_EQ(ra.status, 0) << ra.out;
  ASSERT_EQ(rb.status, 0) << rb.out;
  std::ifstream fa(a), fb(b);
  EXPECT_EQ(std::string(std::istreambuf_iterator<char>(fa), {}), std::string(std::istreambuf_iterator<char>(fb), {}));
  std::ifstream report(d / "a.json");
  const nlohmann::json j = nlohmann::json::parse(report);
  EXPECT_EQ(double(j["energy"]["thinplate"]), 1.0);
  EXPECT_GT(double(j["energy"]["fidelity"]), 0.0);
  const auto help = test::run_subdiv("smooth --help");
  EXPECT_NE(help.out.find("(default 500)"), std::string::npos) << help.out;
  const auto json = test::run_subdiv("smooth " + in + " --json --max-iter 1 --allow-unconverged -o " + b);
  ASSERT_EQ(json.status, 0);
  EXPECT_EQ(int(nlohmann::json::parse(json.out)["max_iterations"]), 1);
  const std::string cube = test::model("cube.obj");
  const auto bare = test::run_subdiv("optimize " + cube + " --energy willmore=1 -q -o " + a, test::Stderr::Capture);
  EXPECT_EQ(bare.status, 1);
  EXPECT_NE(bare.err.find("round (a sphere"), std::string::npos) << bare.err;
  EXPECT_NE(bare.err.find("--force"), std::string::npos) << bare.err;
  const auto forced =
      test::run_subdiv("optimize " + cube + " --energy willmore=1 --force -q --max-iter 2 --allow-unconverged -o " + a,
                       test::Stderr::Capture);
  EXPECT_EQ(forced.status, 0) << forced.err;
  EXPECT_EQ(std::count(forced.err.begin(), forced.err.end(), '\n'), 1) << forced.err;
  EXPECT_NE(forced.err.find("warning:"), std::string::npos) << forced.err;
  fs::remove_all(d);
}

TEST(CliOptimize, BadSpecsNameTheOptionAndWriteNothing) {
  const fs::path d = fresh_dir("bad");
  const std::string out = (d / "x.obj").string();
  const std::string cube = test::model("cube.obj"), plane = test::model("plane_grid.obj");
  struct Case {
    std::string args, expect;
  } cases[] = {
      {cube + " --energy bending=1", "--energy"},
      {cube + " --energy area=-1", "negative"},
      {cube + " --energy willmore=1 --fix 0,99", "--fix 0,99: index 99 out of range"},
      {plane + " --energy willmore=1 --keep volume", "--keep volume needs a closed mesh"},
      {cube + " --energy area=1", "collapses"},
      {cube + " --energy willmore=1 --fix all", "nothing to optimise"},
      {cube + " --energy willmore=1 --solver newton", "--solver"},
      {cube + " --energy willmore=1 --fix-file " + (d / "missing.txt").string(), "--fix-file"},
  };
  for (const Case& c : cases) {
    const auto r = test::run_subdiv("optimize " + c.args + " -o " + out, test::Stderr::Merge);
    EXPECT_EQ(r.status, 1) << c.args << "\n" << r.out;
    EXPECT_NE(r.out.find(c.expect), std::string::npos) << c.args << "\n" << r.out;
    EXPECT_FALSE(fs::exists(out)) << c.args;
  }
  {  // a fix file with a bad line names the file and the line
    std::ofstream(d / "fix.txt") << "# fixed\n0 1\n2-x\n";
    const auto r = test::run_subdiv("optimize " + cube + " --fix-file " + (d / "fix.txt").string() + " -o " + out,
                                    test::Stderr::Merge);
    EXPECT_EQ(r.status, 1);
    EXPECT_NE(r.out.find("fix.txt:3"), std::string::npos) << r.out;
  }
  EXPECT_TRUE(fs::is_empty(d) || !fs::exists(out));
  fs::remove_all(d);
}

TEST(CliOptimize, SigtermWritesTheBestIterateAndExitsNonZero) {
  const fs::path d = fresh_dir("signal"), frames = fresh_dir("signal_frames");
  const std::string out = (d / "out.obj").string();
  // A long run (Spot-sized work from our genus-2 cage at a high order), stopped once the solver
  // runs: its first iterate frame is the sign (the setup before it takes seconds in the
  // sanitizer build, well under one in the release build).
  const pid_t pid =
      test::spawn_subdiv({"optimize", test::model("genus2.obj"), "--energy", "thinplate=1", "--force", "--order",
                          test::sanitized_build() ? "4" : "8",  // order 8's setup: most of a minute under ASan
                          "--max-iter", "100000", "--tol", "1e-300", "-q", "--frames", frames.string(), "-o", out},
                         d);
  ASSERT_GT(pid, 0);
  for (int i = 0; i < 1200 && fs::is_empty(frames); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(100));
  ASSERT_FALSE(fs::is_empty(frames)) << "no iterate after 120 s";
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  kill(pid, SIGTERM);
  const auto t0 = std::chrono::steady_clock::now();
  const int status = test::wait_exit(pid);
  const double waited = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_TRUE(WIFEXITED(status)) << status;
  EXPECT_EQ(WEXITSTATUS(status), 143);
  // The solve stops within one energy evaluation (a line search in progress fails at once) and
  // the run ends without the final integrals; 20 s leaves room for a loaded sanitizer build,
  // where one evaluation of this cage takes seconds (the release build stops in well under one).
  EXPECT_LT(waited, 20.0);
  ASSERT_TRUE(fs::exists(out));
  EXPECT_EQ(read_mesh(out).n_faces(), 50u);
  for (const auto& e : fs::directory_iterator(d))  // nothing but the output
    EXPECT_EQ(e.path().filename(), "out.obj");
  fs::remove_all(d);
  fs::remove_all(frames);
}

// A signal in every phase ends the run within a second: in those that do not poll the stop flag
// (integrate's integrals before the solve, the stencil and quadrature build, the integrals after
// it: seconds each on Spot) a watchdog ends it, writing nothing before the first iterate and the
// last accepted iterate after the solve; in the solve, the solver stops itself (the test above).
// The run says which phase it is in through SUBDIV_PHASE_FILE.
TEST(CliOptimize, SignalsInEveryPhaseEndTheRunWithinASecond) {
  SUBDIV_REQUIRE_SHARED();
  SUBDIV_SKIP_UNDER_SANITIZERS("timing of the phases of a Spot run");
  const fs::path d = fresh_dir("signal_phases");
  const std::string out = (d / "out.obj").string(), phase_file = (d / "phase").string();
  const std::string spot = test::shared_dir() + "/models/meshes/spot_control_mesh.obj";
  ::setenv("SUBDIV_PHASE_FILE", phase_file.c_str(), 1);
  struct Case {
    std::string phase;
    int sig;
    bool writes;
  } cases[] = {{"integrals_before", SIGTERM, false},
               {"quadrature", SIGINT, false},
               {"solve", SIGTERM, true},
               {"integrals_after", SIGINT, true}};
  for (const Case& c : cases) {
    fs::remove(out), fs::remove(phase_file);
    const pid_t pid = test::spawn_subdiv({"smooth", spot, "-q", "--max-iter", "2", "-o", out}, d);
    ASSERT_GT(pid, 0);
    std::string now;
    for (int i = 0; i < 12000 && now != c.phase; ++i) {
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
      std::ifstream in(phase_file);
      std::getline(in, now);
    }
    ASSERT_EQ(now, c.phase) << "the run never reached the phase";
    std::this_thread::sleep_for(std::chrono::milliseconds(100));  // inside it
    kill(pid, c.sig);
    const auto t0 = std::chrono::steady_clock::now();
    const int status = test::wait_exit(pid);
    const double waited = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("%s: exit %d after %.2f s\n", c.phase.c_str(), WIFEXITED(status) ? WEXITSTATUS(status) : -1, waited);
    ASSERT_TRUE(WIFEXITED(status)) << c.phase;
    EXPECT_EQ(WEXITSTATUS(status), c.sig == SIGTERM ? 143 : 130) << c.phase;
    EXPECT_LT(waited, 1.0) << c.phase;
    EXPECT_EQ(fs::exists(out), c.writes) << c.phase;
    if (c.writes) {
      EXPECT_EQ(read_mesh(out).n_faces(), read_mesh(spot).n_faces()) << c.phase;
    }
    for (const auto& e : fs::directory_iterator(d))  // no temporary left
      EXPECT_TRUE(e.path() == out || e.path() == phase_file) << e.path();
  }
  ::unsetenv("SUBDIV_PHASE_FILE");
  fs::remove_all(d);
}

}  // namespace
