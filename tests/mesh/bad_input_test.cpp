// Every file of tests/data/bad/ fails to read with one line "PATH:LINE: ..." naming the
// line listed in tests/data/bad/expected.txt, and nothing crashes.
#include "mesh/mesh_io.h"
#include "test_paths.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <cstring>
#include <random>
#include <sstream>

using namespace subdiv;

namespace {

struct Expectation {
  int line;
  std::string part;
};

std::string bad_dir() { return subdiv::test::source_dir() + "/tests/data/bad"; }

std::map<std::string, Expectation> expectations() {
  std::map<std::string, Expectation> out;
  std::ifstream in(bad_dir() + "/expected.txt");
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream ls(line);
    std::string file;
    Expectation e;
    ls >> file >> e.line;
    std::getline(ls >> std::ws, e.part);
    out[file] = e;
  }
  return out;
}

}  // namespace

TEST(BadInput, CorpusIsCompleteAndListed) {
  auto exp = expectations();
  ASSERT_GE(exp.size(), 35u);
  size_t files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(bad_dir())) {
    std::string name = entry.path().filename().string();
    if (name == "expected.txt" || entry.is_directory()) continue;  // other/: non-mesh inputs (cli_bad_corpus_test)
    ++files;
    EXPECT_TRUE(exp.count(name)) << name << " is not listed in expected.txt";
  }
  EXPECT_EQ(files, exp.size());
}

TEST(BadInput, EachFileGivesOneLineErrorWithFileAndLine) {
  for (const auto& [file, e] : expectations()) {
    const std::string path = bad_dir() + "/" + file;
    ASSERT_TRUE(std::filesystem::exists(path)) << path;
    for (bool split : {false, true}) {
      ReadOptions o;
      o.warn = [](const std::string&) {};
      o.split_nonmanifold = split;
      // The repairable problems succeed with split_nonmanifold; check them elsewhere.
      bool repairable = file.rfind("nonmanifold_", 0) == 0 || file.rfind("repeated_vertex", 0) == 0 ||
                        file.rfind("inconsistent_", 0) == 0;
      if (split && repairable) {
        EXPECT_NO_THROW(read_mesh(path, o)) << path;
        continue;
      }
      try {
        read_mesh(path, o);
        ADD_FAILURE() << path << " was accepted";
      } catch (const MeshError& err) {
        std::string msg = err.what();
        std::string prefix = e.line > 0 ? path + ":" + std::to_string(e.line) + ": " : path + ": ";
        EXPECT_EQ(msg.rfind(prefix, 0), 0u) << "expected prefix '" << prefix << "', got: " << msg;
        EXPECT_NE(msg.find(e.part), std::string::npos) << "expected '" << e.part << "' in: " << msg;
        EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
      }
    }
  }
}

TEST(BadInput, MissingFileAndUnknownExtension) {
  EXPECT_THROW(read_mesh("/nonexistent/dir/x.obj"), MeshError);
  EXPECT_THROW(read_mesh(bad_dir() + "/expected.txt"), MeshError);
  EXPECT_THROW(read_mesh(bad_dir()), MeshError);
}

TEST(BadInput, WriterRefusesBadPolygonsAndLeavesNoFile) {
  Polygons p;
  p.points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  p.add_face({0, 1, 3});
  auto path = std::filesystem::temp_directory_path() / "subdiv_bad_write.obj";
  std::filesystem::remove(path);
  EXPECT_THROW(write_polygons(p, path.string()), MeshError);
  EXPECT_FALSE(std::filesystem::exists(path));
  EXPECT_THROW(write_polygons(p, "/nonexistent/dir/x.obj"), MeshError);
}

// Corrupt valid files at random (fixed seed): each result is either read or rejected with
// a one-line MeshError naming the file, never a crash or another exception.
TEST(BadInput, RandomCorruptionsGiveMeshErrorOrAMesh) {
  std::mt19937 rng(12345);
  const char* alphabet = "0123456789 -+./#\nvfte\t\x01nai";
  int rejected = 0, accepted = 0;
  for (const char* name : {"creased_cube.obj", "cube.off", "ngons.obj"}) {
    std::ifstream in(subdiv::test::model(name), std::ios::binary);
    const std::string original((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const bool obj = std::string(name).find(".obj") != std::string::npos;
    for (int iter = 0; iter < 700; ++iter) {
      std::string text = original;
      const int edits = 1 + static_cast<int>(rng() % 4);
      for (int e = 0; e < edits; ++e) {
        size_t at = rng() % text.size();
        switch (rng() % 3) {
          case 0:
            text[at] = alphabet[rng() % std::strlen(alphabet)];
            break;
          case 1:
            text.erase(at, 1 + rng() % 8);
            break;
          default:
            text.resize(at);
            break;  // truncate
        }
        if (text.empty()) break;
      }
      std::istringstream s(text);
      ReadOptions o;
      o.warn = [](const std::string&) {};
      o.split_nonmanifold = iter % 2 == 1;
      try {
        Polygons p = obj ? read_obj_polygons(s, "fuzz", o) : read_off_polygons(s, "fuzz", o);
        build_mesh(p, "fuzz", o);
        ++accepted;
      } catch (const MeshError& err) {
        ++rejected;
        const std::string msg = err.what();
        ASSERT_EQ(msg.rfind("fuzz", 0), 0u) << msg;
        ASSERT_EQ(msg.find('\n'), std::string::npos) << msg;
      }
    }
  }
  EXPECT_GT(rejected, 100);
  EXPECT_GT(accepted, 10);
}
