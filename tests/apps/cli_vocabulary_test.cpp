// One option vocabulary (docs/OPTIONS.md): --tolerance with --tol as its alias, -l/--level,
// -q/--quiet and --json, --shading curvature:FIELD beside --field, old spellings with a note, the
// nearest valid name for an unknown option, contradictory specifications refused with one line,
// and -o into a missing directory refused (nothing created).
#include "cli_run.h"
#include "test_paths.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <filesystem>

namespace fs = std::filesystem;
using namespace subdiv;

namespace {

fs::path fresh_dir(const std::string& name) {
  fs::path d = fs::temp_directory_path() / ("subdiv_cli_vocabulary_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::string q(const std::string& s) { return "'" + s + "'"; }
std::string q(const fs::path& p) { return q(p.string()); }

int lines(const std::string& s) { return static_cast<int>(std::count(s.begin(), s.end(), '\n')); }

TEST(CliVocabulary, ToleranceAndTolAreOneOption) {
  const fs::path d = fresh_dir("tol");
  const std::string cube = q(test::model("cube.obj"));
  for (const std::string name : {"--tolerance", "--tol"}) {
    const test::CliRun i = test::run_subdiv("integrate " + cube + " " + name + " 1e-6 --json", test::Stderr::Capture);
    ASSERT_EQ(i.status, 0) << i.err;
    EXPECT_EQ(nlohmann::json::parse(i.out)["tolerance"].get<double>(), 1e-6);
    const test::CliRun t =
        test::run_subdiv("tessellate " + cube + " " + name + " 1e-2 -q -o " + q(d / "t.ply"), test::Stderr::Capture);
    EXPECT_EQ(t.status, 0) << t.err;
    EXPECT_EQ(t.err, "");  // an alias, not an old spelling: no note
  }
  fs::remove_all(d);
}

TEST(CliVocabulary, QuietAndJsonWhereTheyMakeSense) {
  const fs::path d = fresh_dir("quiet");
  const std::string cube = q(test::model("cube.obj"));
  const test::CliRun info = test::run_subdiv("info " + cube + " -q", test::Stderr::Capture);
  EXPECT_EQ(info.status, 0);
  EXPECT_EQ(info.out, "");
  EXPECT_EQ(test::run_subdiv("info " + q(d / "absent.obj") + " -q").status, 1);
  const test::CliRun conv = test::run_subdiv("convert " + cube + " -q -o " + q(d / "c.ply"), test::Stderr::Capture);
  EXPECT_EQ(conv.status, 0) << conv.err;
  EXPECT_EQ(conv.out, "");
  const test::CliRun cj = test::run_subdiv("convert " + cube + " --json -o " + q(d / "c.obj"));
  ASSERT_EQ(cj.status, 0);
  EXPECT_EQ(nlohmann::json::parse(cj.out)["faces"].get<int>(), 6);
  const test::CliRun ev = test::run_subdiv("eval " + cube + " --grid 2 -q -o " + q(d / "e.csv"));
  EXPECT_EQ(ev.status, 0);
  EXPECT_EQ(ev.out, "");
  EXPECT_TRUE(fs::exists(d / "e.csv"));
  const test::CliRun ej = test::run_subdiv("eval " + cube + " --grid 2 --json -o " + q(d / "e.csv"));
  ASSERT_EQ(ej.status, 0);
  EXPECT_EQ(nlohmann::json::parse(ej.out)["points"].get<int>(), 24);
  // refine's -l has --level beside it
  const test::CliRun rj = test::run_subdiv("refine " + cube + " --level 1 -q --json -o " + q(d / "r.obj"));
  ASSERT_EQ(rj.status, 0);
  EXPECT_EQ(nlohmann::json::parse(rj.out)["faces"].get<int>(), 24);
  fs::remove_all(d);
}

TEST(CliVocabulary, CurvatureTakesRendersShadingSpelling) {
  const fs::path d = fresh_dir("shading");
  const std::string cube = q(test::model("cube.obj"));
  const test::CliRun a =
      test::run_subdiv("curvature " + cube + " --field mean --grid 2 -q --json -o " + q(d / "a.ply"));
  const test::CliRun b =
      test::run_subdiv("curvature " + cube + " --shading curvature:mean --grid 2 -q --json -o " + q(d / "b.ply"));
  ASSERT_EQ(a.status, 0) << a.out;
  ASSERT_EQ(b.status, 0) << b.out;
  auto ja = nlohmann::json::parse(a.out), jb = nlohmann::json::parse(b.out);
  ja.erase("output"), jb.erase("output");
  ja.erase("seconds"), jb.erase("seconds");
  ja.erase("legend"), jb.erase("legend");  // its path follows the output name
  EXPECT_EQ(ja.dump(), jb.dump());
  const test::CliRun none =
      test::run_subdiv("curvature " + cube + " --grid 2 -o " + q(d / "c.ply"), test::Stderr::Capture);
  EXPECT_EQ(none.status, 1);
  EXPECT_NE(none.err.find("--field FIELD (or --shading curvature:FIELD) is required"), std::string::npos) << none.err;
  const test::CliRun env =
      test::run_subdiv("curvature " + cube + " --shading env -o " + q(d / "c.ply"), test::Stderr::Capture);
  EXPECT_EQ(env.status, 1);
  EXPECT_EQ(lines(env.err), 1) << env.err;
  fs::remove_all(d);
}

TEST(CliVocabulary, OldSpellingsWorkWithANote) {
  const fs::path d = fresh_dir("old");
  const std::string cube = q(test::model("cube.obj"));
  const test::CliRun old =
      test::run_subdiv("prt " + cube + " -l 0 --samples 16 -q -o " + q(d / "a.bin"), test::Stderr::Capture);
  ASSERT_EQ(old.status, 0) << old.err;
  EXPECT_NE(old.err.find("note: --samples is now --prt-samples"), std::string::npos) << old.err;
  EXPECT_EQ(lines(old.err), 1) << old.err;
  for (const std::string name : {"--prt-samples", "--directions"}) {
    const test::CliRun r =
        test::run_subdiv("prt " + cube + " --level 0 " + name + " 16 -q -o " + q(d / "b.bin"), test::Stderr::Capture);
    EXPECT_EQ(r.status, 0) << r.err;
    EXPECT_EQ(r.err.find("note:"), std::string::npos) << r.err;
  }
  fs::remove_all(d);
}

TEST(CliVocabulary, UnknownOptionsGetTheNearestName) {
  const std::string cube = q(test::model("cube.obj"));
  struct Case {
    std::string args, expect;
  } cases[] = {
      {"tessellate " + cube + " --tolerence 1e-3 -o x.ply",
       "unknown option '--tolerence' for tessellate; did you mean --tolerance?"},
      {"optimize " + cube + " --max-iters 5 -o x.obj", "did you mean --max-iter?"},
      {"integrate " + cube + " --jsn", "did you mean --json?"},
      {"info " + cube + " --frobnicate", "unknown option '--frobnicate' for info (see subdiv info --help)"},
  };
  for (const Case& c : cases) {
    const test::CliRun r = test::run_subdiv(c.args, test::Stderr::Capture);
    EXPECT_EQ(r.status, 1) << c.args;
    EXPECT_NE(r.err.find(c.expect), std::string::npos) << c.args << "\n" << r.err;
    EXPECT_EQ(lines(r.err), 1) << r.err;
  }
}

TEST(CliVocabulary, ContradictionsAreRefusedWithOneLine) {
  const fs::path d = fresh_dir("contra");
  const std::string out = q(d / "x.obj");
  const std::string cube = q(test::model("cube.obj")), plane = q(test::model("plane_grid.obj"));
  struct Case {
    std::string args, expect;
  } cases[] = {
      {cube + " --energy area=1 --keep area", "the area cannot be minimised and held at once"},
      {cube + " --energy willmore=1,willmore=2 --keep volume", "energy 'willmore' is given twice"},
      {cube + " --energy willmore=1 --fix boundary", "the mesh is closed, it has no boundary vertex"},
      {plane + " --energy willmore=1 --keep volume", "--keep volume needs a closed mesh"},
      {cube + " --energy thinplate=1,fidelity=1 --displacement 0.01", "two fidelity weights"},
      {cube + " --energy thinplate=1 --strength 2 --keep volume", "--strength sets the smooth preset"},
      {cube + " --energy willmore=1", "its minimisers are round"},  // bare: needs --force
  };
  for (const Case& c : cases) {
    const test::CliRun r = test::run_subdiv("optimize " + c.args + " -q -o " + out, test::Stderr::Capture);
    EXPECT_EQ(r.status, 1) << c.args << "\n" << r.err;
    EXPECT_NE(r.err.find(c.expect), std::string::npos) << c.args << "\n" << r.err;
    EXPECT_EQ(lines(r.err), 1) << r.err;
    EXPECT_FALSE(fs::exists(d / "x.obj")) << c.args;
  }
  fs::remove_all(d);
}

TEST(CliVocabulary, OutputIntoAMissingDirectoryIsRefused) {
  const fs::path d = fresh_dir("missing");
  const std::string cube = q(test::model("cube.obj"));
  const fs::path missing = d / "no" / "such";
  for (const std::string& cmd : {"convert " + cube, "refine -l 1 " + cube, "tessellate --grid 2 " + cube,
                                 "eval --grid 2 " + cube, "smooth --max-iter 1 " + cube}) {
    const std::string ext = cmd.rfind("eval", 0) == 0 ? ".csv" : cmd.rfind("tess", 0) == 0 ? ".ply" : ".obj";
    const test::CliRun r = test::run_subdiv(cmd + " -o " + q(missing / ("out" + ext)), test::Stderr::Capture);
    EXPECT_EQ(r.status, 1) << cmd << "\n" << r.err;
    EXPECT_NE(r.err.find("does not exist (create it first)"), std::string::npos) << cmd << "\n" << r.err;
    EXPECT_EQ(lines(r.err), 1) << r.err;
    EXPECT_FALSE(fs::exists(d / "no")) << cmd;
  }
  fs::remove_all(d);
}

}  // namespace
