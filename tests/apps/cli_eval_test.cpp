// `subdiv eval`: the CSV equals the library's evaluation (a regular face of a torus also
// against a direct B-spline formula is in tests/subdiv), bad sample rows are one-line
// errors naming the row, with exit 1 and no output file.
#include "cli_run.h"
#include "mesh/mesh_io.h"
#include "subdiv/eval/limit_eval.h"
#include "test_paths.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <unistd.h>

namespace fs = std::filesystem;
using namespace subdiv;

namespace {

class CliEval : public ::testing::Test {
 protected:
  void SetUp() override {
    work = fs::temp_directory_path() / ("subdiv_cli_eval_" + std::to_string(::getpid()));
    fs::create_directories(work);
    ASSERT_FALSE(test::subdiv_binary().empty()) << "the subdiv CLI is not built (target subdiv_cli)";
    // A cube (8 valence-3 EVs): every face a Stam patch.
    std::ofstream(work / "cube.obj")
        << "v -1 -1 -1\nv 1 -1 -1\nv 1 1 -1\nv -1 1 -1\nv -1 -1 1\nv 1 -1 1\nv 1 1 1\nv -1 1 1\n"
           "f 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 2 3 7 6\nf 3 4 8 7\nf 4 1 5 8\n";
  }
  void TearDown() override { fs::remove_all(work); }
  // Exit status of `subdiv ARGS` run in the work directory; its stderr into *err when asked.
  int run(const std::string& args, std::string* err = nullptr) {
    const test::CliRun r = test::run_subdiv(args, test::Stderr::Capture, work);
    if (err) *err = r.err;
    return r.status;
  }
  fs::path work;
};

std::vector<std::vector<double>> read_csv(const fs::path& p, std::string& header) {
  std::ifstream in(p);
  std::getline(in, header);
  std::vector<std::vector<double>> rows;
  std::string line;
  while (std::getline(in, line)) {
    std::vector<double> r;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) r.push_back(std::strtod(cell.c_str(), nullptr));
    rows.push_back(r);
  }
  return rows;
}

}  // namespace

TEST_F(CliEval, SamplesEqualLibrary) {
  std::ofstream(work / "s.csv") << "face,u,v\n0,0.5,0.5\n3,0.25,0.75\n5,1e-300,1e-300\n2,0,0\n";
  ASSERT_EQ(run("eval cube.obj --at s.csv -o out.csv"), 0);
  std::string header;
  const auto rows = read_csv(work / "out.csv", header);
  EXPECT_EQ(header,
            "face,u,v,x,y,z,du_x,du_y,du_z,dv_x,dv_y,dv_z,duu_x,duu_y,duu_z,duv_x,duv_y,duv_z,dvv_x,dvv_y,dvv_z,"
            "nx,ny,nz,K,H,k1,k2,exact,flags");
  ASSERT_EQ(rows.size(), 4u);
  const Mesh m = read_mesh((work / "cube.obj").string());
  const LimitEvaluator eval(m);
  int ev_rows = 0;
  for (const auto& r : rows) {
    ASSERT_EQ(r.size(), 30u);
    const LimitPoint p = eval.evaluate(static_cast<int>(r[0]), r[1], r[2]);
    for (int c = 0; c < 3; ++c) {
      EXPECT_EQ(r[3 + c], p.P[c]);
      if (!p.at_ev) {
        EXPECT_EQ(r[6 + c], p.Du[c]);
      }
    }
    EXPECT_EQ(r[28], 1.0);
    // Unit normal everywhere, the EV corner included.
    EXPECT_NEAR(r[21] * r[21] + r[22] * r[22] + r[23] * r[23], 1.0, 1e-12);
    // flags: 1 exactly at the EV corner (its nan curvature is flagged), 0 elsewhere on the cube.
    EXPECT_EQ(r[29], p.at_ev ? 1.0 : 0.0);
    ev_rows += p.at_ev;
    if (!p.at_ev) {
      EXPECT_TRUE(std::isfinite(r[24]) && std::isfinite(r[25])) << "unflagged row with non-finite K or H";
    }
  }
  EXPECT_EQ(ev_rows, 1);  // sample "2,0,0" is a cube corner
}

TEST_F(CliEval, GridCountsPoints) {
  ASSERT_EQ(run("eval cube.obj --grid 4 -o g.csv"), 0);
  std::string header;
  EXPECT_EQ(read_csv(work / "g.csv", header).size(), 6u * 16u);
}

TEST_F(CliEval, BadRowsNameTheRowAndWriteNothing) {
  const std::pair<const char*, const char*> cases[] = {
      {"face,u,v\n0,0.5,0.5\n6,0.5,0.5\n", "s.csv:3:"},  // face out of range
      {"face,u,v\n0,0.5,1.5\n", "s.csv:2:"},             // outside the domain
      {"face,u,v\n0,0.5\n", "s.csv:2:"},                 // too few columns
      {"face,u,v\n0,a,0.5\n", "s.csv:2:"},               // not a number
      {"x,y,z\n0,0.5,0.5\n", "s.csv:1:"},                // wrong header
  };
  for (auto [text, where] : cases) {
    std::ofstream(work / "s.csv") << text;
    std::string err;
    EXPECT_EQ(run("eval cube.obj --at s.csv -o bad.csv", &err), 1) << text;
    EXPECT_NE(err.find(where), std::string::npos) << err;
    EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
    EXPECT_FALSE(fs::exists(work / "bad.csv"));
  }
}
