// Through the `subdiv` binary: every bad input exits 1 with one line "PATH:LINE: ..." on
// stderr and leaves no output file (nor a temporary) behind.
#include "cli_run.h"
#include "test_paths.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <unistd.h>

namespace fs = std::filesystem;

namespace {

using subdiv::test::CliRun;

class CliErrors : public ::testing::Test {
 protected:
  void SetUp() override {
    work = fs::temp_directory_path() / ("subdiv_cli_errors_" + std::to_string(::getpid()));
    fs::create_directories(work);
    ASSERT_FALSE(subdiv::test::subdiv_binary().empty()) << "the subdiv CLI is not built (target subdiv_cli)";
  }
  void TearDown() override { fs::remove_all(work); }

  // stdout and stderr apart; neither passes through the work directory.
  CliRun run(const std::string& args) { return subdiv::test::run_subdiv(args, subdiv::test::Stderr::Capture); }
  // Files in the work directory (the captured streams are not there).
  std::vector<std::string> leftovers() {
    std::vector<std::string> names;
    for (auto& e : fs::directory_iterator(work)) names.push_back(e.path().filename().string());
    return names;
  }

  fs::path work;
};

std::map<std::string, int> expected_lines() {
  std::map<std::string, int> out;
  std::ifstream in(subdiv::test::source_dir() + "/tests/data/bad/expected.txt");
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream ls(line);
    std::string file;
    int n;
    ls >> file >> n;
    out[file] = n;
  }
  return out;
}

}  // namespace

TEST_F(CliErrors, BadInputsExitOneWithOneLineAndNoOutput) {
  const std::string dir = subdiv::test::source_dir() + "/tests/data/bad";
  auto lines = expected_lines();
  ASSERT_GE(lines.size(), 25u);
  for (const auto& [file, line] : lines) {
    const std::string path = dir + "/" + file;
    const std::string prefix = line > 0 ? path + ":" + std::to_string(line) + ": " : path + ": ";
    {  // the error comes from reading, before any writer runs: one output format is enough
      const fs::path out = work / (file.find(".off") != std::string::npos ? "out.ply" : "out.obj");
      CliRun r = run("convert '" + path + "' -o '" + out.string() + "'");
      EXPECT_EQ(r.status, 1) << file << ": " << r.err;
      EXPECT_EQ(r.err.rfind(prefix, 0), 0u) << "expected '" << prefix << "', got: " << r.err;
      EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
      EXPECT_TRUE(r.out.empty()) << r.out;
      EXPECT_TRUE(leftovers().empty()) << file << ": left " << leftovers().front();
    }
    CliRun info = run("info '" + path + "'");
    EXPECT_EQ(info.status, 1) << file;
    EXPECT_EQ(info.err.rfind(prefix, 0), 0u) << info.err;
  }
}

TEST_F(CliErrors, RepairableInputsConvertWithSplitNonmanifold) {
  const std::string dir = subdiv::test::source_dir() + "/tests/data/bad";
  for (const char* file :
       {"nonmanifold_edge.obj", "nonmanifold_vertex.obj", "repeated_vertex.off", "inconsistent_orientation.obj"}) {
    const fs::path out = work / "fixed.obj";
    CliRun r = run("convert --split-nonmanifold '" + dir + "/" + file + "' -o '" + out.string() + "'");
    EXPECT_EQ(r.status, 0) << file << ": " << r.err;
    EXPECT_NE(r.err.find("warning: "), std::string::npos) << "repairs are reported: " << r.err;
    EXPECT_TRUE(fs::exists(out)) << file;
    CliRun again = run("info '" + out.string() + "'");  // the repaired file reads cleanly
    EXPECT_EQ(again.status, 0) << again.err;
    fs::remove(out);
  }
}

TEST_F(CliErrors, BadOptionsAndUnwritableOutput) {
  const std::string cube = subdiv::test::model("cube.obj");
  CliRun missing_o = run("convert '" + cube + "'");
  EXPECT_EQ(missing_o.status, 1);
  EXPECT_EQ(std::count(missing_o.err.begin(), missing_o.err.end(), '\n'), 1) << missing_o.err;
  CliRun no_file = run("info '" + (work / "absent.obj").string() + "'");
  EXPECT_EQ(no_file.status, 1);
  EXPECT_NE(no_file.err.find("absent.obj: cannot open"), std::string::npos) << no_file.err;
  CliRun bad_ext = run("convert '" + cube + "' -o '" + (work / "x.stl").string() + "'");
  EXPECT_EQ(bad_ext.status, 1);
  EXPECT_TRUE(leftovers().empty());
  fs::create_directories(work / "ro");
  fs::permissions(work / "ro", fs::perms::owner_read | fs::perms::owner_exec);
  CliRun ro = run("convert '" + cube + "' -o '" + (work / "ro" / "x.obj").string() + "'");
  fs::permissions(work / "ro", fs::perms::owner_all);
  if (::geteuid() != 0) {  // root writes anywhere
    EXPECT_EQ(ro.status, 1) << ro.err;
    EXPECT_FALSE(fs::exists(work / "ro" / "x.obj"));
  }
  CliRun ok = run("convert '" + cube + "' -o '" + (work / "good.ply").string() + "' --binary");
  EXPECT_EQ(ok.status, 0) << ok.err;
  EXPECT_TRUE(fs::exists(work / "good.ply"));
}

// Formats say what they cannot do: --binary with an output that has no binary form is refused
// before any work (refine, tessellate, convert), and converting a tagged mesh to .off or .ply
// names the tags it drops while .obj keeps them without a word.
TEST_F(CliErrors, BinaryWhereItDoesNotApplyAndTagsAFormatDrops) {
  const std::string cube = subdiv::test::model("cube.obj");
  for (const std::string cmd : {"convert", "refine -l 1", "tessellate --grid 2"}) {
    for (const std::string ext : {".obj", ".off"}) {
      const fs::path out = work / ("b" + ext);
      CliRun r = run(cmd + " '" + cube + "' -o '" + out.string() + "' --binary");
      EXPECT_EQ(r.status, 1) << cmd << ext;
      EXPECT_NE(r.err.find("--binary: only .ply has a binary form; " + out.string() + " is " + ext), std::string::npos)
          << r.err;
      EXPECT_FALSE(fs::exists(out)) << cmd << ext;
    }
  }
  EXPECT_TRUE(leftovers().empty());
  const std::string tagged = subdiv::test::model("creased_cube.obj");
  for (const std::string ext : {".off", ".ply"}) {
    CliRun r = run("convert '" + tagged + "' -o '" + (work / ("t" + ext)).string() + "'");
    EXPECT_EQ(r.status, 0) << r.err;
    EXPECT_NE(r.err.find(ext + " cannot hold OpenSubdiv's tags: "), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("crease edge"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("write .obj to keep them"), std::string::npos) << r.err;
  }
  CliRun obj = run("convert '" + tagged + "' -o '" + (work / "t.obj").string() + "'");
  EXPECT_EQ(obj.status, 0) << obj.err;
  EXPECT_EQ(obj.err, "");
  CliRun plain = run("convert '" + cube + "' -o '" + (work / "c.off").string() + "'");
  EXPECT_EQ(plain.err, "");  // nothing to drop
}
