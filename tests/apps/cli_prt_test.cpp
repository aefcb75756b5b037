// `subdiv prt`: the precompute alone (no GL): the file it writes is the transfer of the exact
// limit tessellation at the level asked for, bad options get one line and no file, and an
// interrupt leaves no partial cache beside an earlier one.
#include "cli_run.h"
#include "mesh/mesh_io.h"
#include "render/core/scene_geometry.h"
#include "render/prt/transfer_file.h"
#include "test_paths.h"

#include <gtest/gtest.h>

#include <csignal>
#include <filesystem>
#include <thread>

namespace {

using namespace subdiv;
namespace fs = std::filesystem;

TEST(CliPrt, WritesTheTransferOfTheExactLimitTessellation) {
  const std::string dir = test::temp_dir("prt_ok"), out = dir + "/t.bin";
  const std::string cube = test::model("cube.obj");
  const auto r =
      test::run_subdiv("prt " + cube + " --basis sh:3 --prt-samples 256 --level 1 -q -o " + out, test::Stderr::Merge);
  ASSERT_EQ(r.status, 0) << r.out;
  for (const char* line :
       {"wrote ", "vertices: ", "basis: sh:3, 9 transfer terms", "transport: shadowed", "rays: ", "key: "})
    EXPECT_NE(r.out.find(line), std::string::npos) << line << "\n" << r.out;
  const render::PrtTransfer t = render::read_transfer(out);
  render::SceneOptions so;
  so.level = 1;
  so.exact_limit = true;
  const render::SurfaceMesh surface = render::build_scene(read_mesh(cube), so).surface;
  EXPECT_EQ(t.n_vertices, surface.positions.size());
  render::PrtSettings s;
  s.sh_order = 3;
  s.samples = 256;
  EXPECT_EQ(t.key, render::transfer_key(surface, s));
  // A cube's limit is convex: shadowed transfer of a convex surface traces rays that all miss.
  EXPECT_GT(t.stats.rays, 0u);
  fs::remove_all(dir);
}

TEST(CliPrt, BadOptionsGetOneLineAndNoFile) {
  const std::string dir = test::temp_dir("prt_bad"), out = dir + "/t.bin";
  const std::string cube = test::model("cube.obj");
  struct Case {
    std::string args, expect;
  };
  for (const Case& c :
       {Case{"--basis sh:1", "--basis"}, Case{"--basis sh:13", "--basis"},
        Case{"--basis wavelets:3", "expected sh:ORDER"}, Case{"--basis haar:100000 --haar-size 4", "--basis"},
        Case{"--basis haar:200 --haar-size 4", "has only 96 terms"}, Case{"--transport soft", "--transport"},
        Case{"--haar-size 24", "--haar-size"}, Case{"--prt-samples 5", "--prt-samples"}, Case{"--level 9", "--level"},
        Case{"--env " + dir + "/missing.hdr", "missing.hdr"},
        Case{"--basis lights:4 --env " + dir + "/missing.hdr", "lights basis"},
        Case{"--lights-file " + dir + "/none.txt --basis lights", "none.txt"},
        Case{"--lights-file " + cube, "only with --basis lights"}, Case{"--albedo 1", "--albedo"},
        Case{"--bounces 0", "--bounces"}}) {
    const auto r = test::run_subdiv("prt " + cube + " -q -o " + out + " " + c.args, test::Stderr::Merge);
    EXPECT_EQ(r.status, 1) << c.args << ": " << r.out;
    EXPECT_NE(r.out.find(c.expect), std::string::npos) << c.args << ": " << r.out;
    EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << c.args << ": " << r.out;
    EXPECT_FALSE(fs::exists(out)) << c.args;
  }
  const auto r = test::run_subdiv("prt " + cube + " -q -o " + dir + "/t.txt", test::Stderr::Merge);
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.out.find(".bin or .prt"), std::string::npos) << r.out;
  {  // a lights file with a bad line names the file and the line
    std::ofstream(dir + "/lights.txt") << "# lights\n0 1 0\n1 x 0\n";
    const auto l = test::run_subdiv("prt " + cube + " --basis lights --lights-file " + dir + "/lights.txt -q -o " + out,
                                    test::Stderr::Merge);
    EXPECT_EQ(l.status, 1);
    EXPECT_NE(l.out.find("lights.txt:3"), std::string::npos) << l.out;
  }
  EXPECT_FALSE(fs::exists(out));
  fs::remove_all(dir);
}

TEST(CliPrt, InterruptLeavesTheEarlierCacheAndNoTemporary) {
  const fs::path d = test::temp_dir("prt_signal");
  const std::string out = (d / "t.bin").string();
  const std::string cube = test::model("cube.obj");
  ASSERT_EQ(test::run_subdiv("prt " + cube + " --basis sh:2 --prt-samples 64 --level 0 -q -o " + out).status, 0);
  const auto before = fs::file_size(out);
  // A long run (interreflected, many samples) into the same file, stopped after a second.
  const pid_t pid = test::spawn_subdiv({"prt", test::model("genus2.obj"), "--level", "5", "--transport",
                                        "interreflected", "--prt-samples", "65536", "-q", "-o", out},
                                       d);
  ASSERT_GT(pid, 0);
  std::this_thread::sleep_for(std::chrono::milliseconds(1000));
  kill(pid, SIGINT);
  const auto t0 = std::chrono::steady_clock::now();
  const int status = test::wait_exit(pid);
  const double waited = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_TRUE(WIFSIGNALED(status) || (WIFEXITED(status) && WEXITSTATUS(status) != 0)) << status;
  EXPECT_LT(waited, 5.0);
  EXPECT_EQ(fs::file_size(out), before);  // the earlier cache, intact
  EXPECT_NO_THROW(render::read_transfer(out));
  for (const auto& e : fs::directory_iterator(d)) EXPECT_EQ(e.path().filename(), "t.bin");
  fs::remove_all(d);
}

}  // namespace
