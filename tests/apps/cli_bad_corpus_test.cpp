// Every file of tests/data/bad/ through every command that reads a mesh, and every file of
// tests/data/bad/other/ through every option that reads it: one line on stderr naming the file
// (and the line, where expected.txt gives one) with the expected message, exit status 1, and
// nothing left in the output folder (no output, no temporary). Also a directory as input.
#include "cli_run.h"
#include "test_paths.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <unistd.h>

namespace fs = std::filesystem;
using namespace subdiv;

namespace {

struct Entry {
  std::string file, key, part;  // key: LINE for meshes, OPTION for other inputs
};

std::vector<Entry> read_list(const fs::path& path) {
  std::vector<Entry> out;
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream ls(line);
    Entry e;
    ls >> e.file >> e.key;
    std::getline(ls >> std::ws, e.part);
    out.push_back(e);
  }
  return out;
}

// NAME is a command of this build (`render` and `sheet` are listed "not in this build" without
// the renderer: tests/apps/cli_no_renderer_test.cpp checks what they say then).
bool have_command(const std::string& name) {
  static const std::string help = test::run_subdiv("--help").out;
  const size_t at = help.find("\n  " + name + " ");
  return at != std::string::npos &&
         help.substr(at + 1, help.find('\n', at + 1) - at - 1).find("not in this build") == std::string::npos;
}

// Each command reading a mesh, with options that would otherwise succeed ({in}: the input, {out}: output folder).
std::vector<std::string> mesh_commands() {
  std::vector<std::string> c = {"info {in}",
                                "info {in} --json",
                                "convert {in} -o {out}/c.ply",
                                "refine {in} -l 1 -o {out}/r.obj",
                                "eval {in} --grid 2 -o {out}/e.csv",
                                "integrate {in}",
                                "tessellate {in} --grid 2 -o {out}/t.ply",
                                "curvature {in} --field mean --grid 2 -o {out}/k.ply",
                                "prt {in} --prt-samples 64 --level 0 -q -o {out}/t.bin"};
  if (have_command("render")) {
    c.push_back("render {in} --size 16x16 -o {out}/i.png");
    c.push_back("sheet {in} --tile 32 -o {out}/s.png");
  }
  return c;
}

std::string fill(std::string cmd, const std::string& in, const fs::path& out) {
  for (auto [key, value] :
       {std::pair<std::string, std::string>{"{in}", "'" + in + "'"}, {"{out}", "'" + out.string() + "'"}}) {
    for (size_t at; (at = cmd.find(key)) != std::string::npos;) cmd.replace(at, key.size(), value);
  }
  return cmd;
}

class CliBadCorpus : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_FALSE(test::subdiv_binary().empty()) << "the subdiv CLI is not built";
    out = fs::temp_directory_path() / ("subdiv_bad_corpus_" + std::to_string(::getpid()));
    fs::create_directories(out);
  }
  void TearDown() override { fs::remove_all(out); }

  // Runs ARGS; expects exit 1, one stderr line containing every part, an empty output folder.
  void expect_refused(const std::string& args, const std::vector<std::string>& parts) {
    const test::CliRun r = test::run_subdiv(args, test::Stderr::Capture);
    EXPECT_EQ(r.status, 1) << args << "\n" << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << args << ": not one line:\n" << r.err;
    for (const auto& p : parts)
      EXPECT_NE(r.err.find(p), std::string::npos) << args << ": no '" << p << "' in " << r.err;
    EXPECT_TRUE(fs::is_empty(out)) << args << " left " << fs::directory_iterator(out)->path();
    fs::remove_all(out);
    fs::create_directories(out);
    ++runs;
  }

  fs::path out;
  int runs = 0;
};

}  // namespace

TEST_F(CliBadCorpus, EveryMeshFileThroughEveryCommand) {
  const fs::path dir = fs::path(test::source_dir()) / "tests/data/bad";
  const auto list = read_list(dir / "expected.txt");
  ASSERT_GE(list.size(), 35u);
  const auto commands = mesh_commands();
  // In the ASan build each file goes through every third command (rotating, so that every
  // command still meets many files): the reader they share is the same code either way.
  const size_t stride = test::sanitized_build() ? 3 : 1;
  int expected_runs = 0;
  for (size_t i = 0; i < list.size(); ++i) {
    const Entry& e = list[i];
    // The non-manifold classes are repaired by --split-nonmanifold only; without it they are refused too.
    const std::string path = (dir / e.file).string();
    const std::string where = e.key == "0" ? path + ": " : path + ":" + e.key + ": ";
    for (size_t j = 0; j < commands.size(); ++j)
      if ((i + j) % stride == 0) expect_refused(fill(commands[j], path, out), {where, e.part}), ++expected_runs;
  }
  EXPECT_EQ(runs, expected_runs);
  EXPECT_GE(expected_runs, static_cast<int>(list.size() * commands.size() / stride));
}

TEST_F(CliBadCorpus, EveryOtherInputThroughItsOption) {
  const fs::path dir = fs::path(test::source_dir()) / "tests/data/bad/other";
  const std::string cube = test::model("cube.obj");
  const auto list = read_list(dir / "expected.txt");
  ASSERT_GE(list.size(), 9u);
  int checked = 0;
  for (const Entry& e : list) {
    const std::string path = (dir / e.file).string();
    std::vector<std::string> commands;
    if (e.key == "--at") commands = {"eval {in} --at '" + path + "' -o {out}/e.csv"};
    if (e.key == "--fix-file")
      commands = {"optimize {in} --fix-file '" + path + "' --max-iter 1 -q -o {out}/o.obj",
                  "smooth {in} --fix-file '" + path + "' --max-iter 1 -q -o {out}/s.obj"};
    if (e.key == "--env") {
      commands = {"prt {in} --prt-samples 64 --level 0 --env '" + path + "' -q -o {out}/t.bin"};
      if (have_command("render")) {
        commands.push_back("render {in} --size 16x16 --env '" + path + "' -o {out}/i.png");
        commands.push_back("sheet {in} --tile 32 --env '" + path + "' -o {out}/s.png");
      }
    }
    if (e.key == "--lights-file")
      commands = {"prt {in} --basis lights --lights-file '" + path + "' --prt-samples 64 -q -o {out}/t.bin"};
    if (e.key == "--transfer" && have_command("render"))  // a foreign transfer: tests/render/gl/render_prt_test.cpp
      commands = {"render {in} --size 16x16 --shading prt --basis lights:4 --transfer '" + path +
                  "' -q -o {out}/i.png"};
    for (const auto& c : commands) expect_refused(fill(c, cube, out), {e.file, e.part}), ++checked;
  }
  EXPECT_GE(checked, 16);
}

// optimize / smooth / prt arguments (energy specs, --keep, selections, bases) from other/arguments.txt.
TEST_F(CliBadCorpus, OptimizeArgumentsAreRefused) {
  std::ifstream in(fs::path(test::source_dir()) / "tests/data/bad/other/arguments.txt");
  std::string line;
  int checked = 0;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::vector<std::string> f;
    for (size_t at = 0;;) {
      const size_t bar = line.find('|', at);
      f.push_back(line.substr(at, bar - at));
      if (bar == std::string::npos) break;
      at = bar + 1;
    }
    ASSERT_EQ(f.size(), 4u) << line;
    const std::string tail = f[0] == "prt" ? " -q -o {out}/t.bin" : " --max-iter 1 -q -o {out}/o.obj";
    expect_refused(fill(f[0] + " {in} " + f[2] + tail, test::model(f[1]), out), {f[3]});
    ++checked;
  }
  EXPECT_GE(checked, 16);
}

TEST_F(CliBadCorpus, DirectoryInputSaysItIsADirectory) {
  const fs::path d = out.parent_path() / ("subdiv_bad_corpus_dir_" + std::to_string(::getpid()) + ".obj");
  fs::create_directories(d);
  for (const auto& c : mesh_commands()) expect_refused(fill(c, d.string(), out), {d.string() + ": is a directory"});
  expect_refused("eval '" + test::model("cube.obj") + "' --at '" + d.string() + "' -o '" + out.string() + "/e.csv'",
                 {"is a directory"});
  fs::remove_all(d);
}
