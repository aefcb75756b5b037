// `subdiv curvature` and `subdiv tessellate`: vertex colours map back to the field values
// (against matplotlib's own viridis table), the legend's bar ends show the colours and
// numbers of the range used, statistics match the written values, undefined values at EVs
// are neutral, bad options fail with exit 1 and leave no file.
#include "cli_run.h"
#include "test_paths.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

namespace {

using subdiv::test::CliRun;
using subdiv::test::subdiv_binary;

CliRun subdiv(const std::string& args) { return subdiv::test::run_subdiv(args); }

std::filesystem::path temp_dir(const std::string& name) {
  auto d = std::filesystem::temp_directory_path() / ("subdiv_cli_curv_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// ASCII PLY: vertex properties by name (colours included).
struct Ply {
  std::vector<std::string> names;
  std::vector<std::vector<double>> rows;
  size_t faces = 0;
  int col(const std::string& n) const {
    for (size_t i = 0; i < names.size(); ++i)
      if (names[i] == n) return int(i);
    return -1;
  }
};
Ply read_ply(const std::string& path) {
  std::ifstream in(path);
  Ply p;
  std::string line;
  size_t nv = 0;
  bool in_vertex = false;
  while (std::getline(in, line) && line != "end_header") {
    std::istringstream ls(line);
    std::string a, b, c;
    ls >> a >> b >> c;
    if (a == "element") {
      in_vertex = b == "vertex";
      if (in_vertex) nv = std::stoul(c);
      if (b == "face") p.faces = std::stoul(c);
    } else if (a == "property" && in_vertex) {
      p.names.push_back(c);
    }
  }
  for (size_t i = 0; i < nv && std::getline(in, line); ++i) {
    std::istringstream ls(line);
    std::vector<double> row;
    std::string tok;
    while (ls >> tok) row.push_back(tok == "nan" || tok == "-nan" ? NAN : std::stod(tok));
    p.rows.push_back(row);
  }
  return p;
}

// matplotlib's viridis at t = i / 255 (8-bit) and the legend PNG's pixels at the given rows
// of column x, read by matplotlib (an independent decoder and colour table).
struct PyOut {
  std::vector<std::array<int, 3>> viridis;
  std::vector<std::array<int, 3>> pixels;
};
PyOut python_reference(const std::string& png, int x, const std::vector<int>& rows) {
  std::ostringstream script;
  script << "import numpy as np, matplotlib\nmatplotlib.use('Agg')\nimport matplotlib.image as mi\n"
         << "from matplotlib import colormaps\n"
         << "for c in colormaps['viridis'](np.linspace(0, 1, 256)): print(*[int(round(v * 255)) for v in c[:3]])\n"
         << "im = mi.imread('" << png << "')\n";
  for (int r : rows) script << "print(*[int(round(v * 255)) for v in im[" << r << ", " << x << ", :3]])\n";
  std::ofstream("/tmp/subdiv_curv_ref_" + std::to_string(::getpid()) + ".py") << script.str();
  CliRun r = subdiv::test::run_shell("/usr/bin/python3 /tmp/subdiv_curv_ref_" + std::to_string(::getpid()) + ".py");
  PyOut o;
  std::istringstream in(r.out);
  std::array<int, 3> c;
  int k = 0;
  while (in >> c[0] >> c[1] >> c[2]) (k++ < 256 ? o.viridis : o.pixels).push_back(c);
  return o;
}

int nearest(const std::vector<std::array<int, 3>>& table, const std::array<int, 3>& c) {
  int best = -1;
  double bd = 1e9;
  for (size_t i = 0; i < table.size(); ++i) {
    const double d =
        std::pow(table[i][0] - c[0], 2) + std::pow(table[i][1] - c[1], 2) + std::pow(table[i][2] - c[2], 2);
    if (d < bd) bd = d, best = int(i);
  }
  return best;
}

TEST(CliCurvature, TorusColoursMapBackToValuesAndLegendEnds) {
  ASSERT_FALSE(subdiv_binary().empty()) << "the subdiv CLI is not built (target subdiv_cli)";
  const auto dir = temp_dir("torus");
  const std::string model = subdiv::test::model("torus_grid.obj"), out = (dir / "torus.ply").string();
  // First the natural range, then a narrower explicit one so that both ends clamp.
  CliRun r0 = subdiv("curvature '" + model + "' --field mean --grid 4 --json -o '" + out + "'");
  ASSERT_EQ(r0.status, 0);
  const auto j0 = nlohmann::json::parse(r0.out);
  const double mn = j0["min"], mx = j0["max"], span = mx - mn;
  ASSERT_GT(span, 0);
  EXPECT_DOUBLE_EQ(j0["range"]["lo"].get<double>(), -j0["range"]["hi"].get<double>());  // signed: centred on 0
  const double lo = mn + 0.1 * span, hi = mx - 0.1 * span;
  char range[128];
  std::snprintf(range, sizeof range, "%.17g:%.17g", lo, hi);
  CliRun r = subdiv("curvature '" + model + "' --field mean --grid 4 --map viridis --range " + range + " --json -o '" +
                    out + "'");
  ASSERT_EQ(r.status, 0);
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["range"]["lo"].get<double>(), lo);
  EXPECT_EQ(j["range"]["hi"].get<double>(), hi);
  const Ply ply = read_ply(out);
  ASSERT_EQ(ply.rows.size(), j["vertices"].get<size_t>());
  const int cv = ply.col("value"), ch = ply.col("H"), cr = ply.col("red");
  ASSERT_GE(cv, 0);
  ASSERT_GE(ch, 0);
  ASSERT_GE(cr, 0);

  const auto& bar = j["legend"]["bar"];
  const int x = (bar["x0"].get<int>() + bar["x1"].get<int>()) / 2;
  const PyOut py = python_reference(j["legend"]["path"], x, {bar["top"].get<int>(), bar["bottom"].get<int>()});
  ASSERT_EQ(py.viridis.size(), 256u) << "python3 with matplotlib is needed for the reference";
  ASSERT_EQ(py.pixels.size(), 2u);

  // Colour -> nearest viridis entry -> value; the written field equals H.
  double worst = 0, vmin = 1e300, vmax = -1e300;
  int clamped_lo = 0, clamped_hi = 0;
  for (const auto& row : ply.rows) {
    const double v = row[cv];
    ASSERT_TRUE(std::isfinite(v));  // a regular torus has no EVs
    EXPECT_FLOAT_EQ(float(v), float(row[ch]));
    vmin = std::min(vmin, v), vmax = std::max(vmax, v);
    const std::array<int, 3> c{int(row[cr]), int(row[cr + 1]), int(row[cr + 2])};
    const double t = nearest(py.viridis, c) / 255.0;
    const double expect = std::clamp((v - lo) / (hi - lo), 0.0, 1.0);
    worst = std::max(worst, std::abs(t - expect));
    clamped_lo += v < lo;
    clamped_hi += v > hi;
  }
  EXPECT_LE(worst, 1.0 / 255.0);
  EXPECT_GT(clamped_lo, 0);
  EXPECT_GT(clamped_hi, 0);
  EXPECT_EQ(j["min"].get<double>(), vmin);
  EXPECT_EQ(j["max"].get<double>(), vmax);

  // Legend: the top row of the bar is viridis(1) = colour of hi, the bottom viridis(0) = of lo;
  // the end labels are the range's numbers.
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(py.pixels[0][k], py.viridis[255][k], 1) << "top";
    EXPECT_NEAR(py.pixels[1][k], py.viridis[0][k], 1) << "bottom";
  }
  const auto& ticks = j["legend"]["ticks"];
  ASSERT_EQ(ticks.size(), 5u);
  EXPECT_EQ(ticks.front()["value"].get<double>(), lo);
  EXPECT_EQ(ticks.back()["value"].get<double>(), hi);
  char lab[32];
  std::snprintf(lab, sizeof lab, "%.4g", std::abs(lo));  // the label shows U+2212 for a minus
  EXPECT_EQ(ticks.front()["label"].get<std::string>(), (lo < 0 ? "\u2212" : "") + std::string(lab));
  std::filesystem::remove_all(dir);
}

TEST(CliCurvature, UndefinedAtEVsIsNeutralAndExcluded) {
  ASSERT_FALSE(subdiv_binary().empty());
  const auto dir = temp_dir("cube");
  const std::string out = (dir / "cube.ply").string();
  CliRun r =
      subdiv("curvature '" + subdiv::test::model("cube.obj") + "' --field gauss --grid 4 --json -o '" + out + "'");
  ASSERT_EQ(r.status, 0);
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["undefined"].get<int>(), 8);  // the 8 valence-3 corners
  const Ply ply = read_ply(out);
  const int cv = ply.col("value"), cr = ply.col("red");
  int nan = 0;
  double sum = 0;
  int n = 0;
  for (const auto& row : ply.rows) {
    if (std::isnan(row[cv])) {
      ++nan;
      EXPECT_EQ(row[cr], 128);
      EXPECT_EQ(row[cr + 1], 128);
      EXPECT_EQ(row[cr + 2], 128);
    } else {
      sum += row[cv], ++n;
    }
  }
  EXPECT_EQ(nan, 8);
  EXPECT_EQ(j["count"].get<int>(), n);
  EXPECT_NEAR(j["mean"].get<double>(), sum / n, 1e-12 * std::abs(sum / n));
  // Where the extremes are: a vertex whose value is the max.
  const int am = j["argmax"]["vertex"];
  EXPECT_EQ(ply.rows[am][cv], j["max"].get<double>());
  EXPECT_TRUE(std::filesystem::exists(dir / "cube-legend.png"));
  std::filesystem::remove_all(dir);
}

// The vocabulary's magnitudes against the PLY's own H and K columns: willmore is H^2 (the
// integrand of integrate's Willmore energy), conformal is H^2 - K; both spellings of --range
// give the same file.
TEST(CliCurvature, WillmoreIsHSquaredAndConformalIsHSquaredMinusK) {
  ASSERT_FALSE(subdiv_binary().empty());
  const auto dir = temp_dir("willmore");
  const std::string model = subdiv::test::model("torus_grid.obj");
  double worst = 0;
  for (const std::string field : {"willmore", "conformal"}) {
    const std::string out = (dir / (field + ".ply")).string();
    CliRun r = subdiv("curvature '" + model + "' --field " + field + " --grid 4 -o '" + out + "'");
    ASSERT_EQ(r.status, 0) << r.err;
    const Ply ply = read_ply(out);
    const int cv = ply.col("value"), ch = ply.col("H"), ck = ply.col("K");
    ASSERT_GE(cv, 0);
    ASSERT_GE(ch, 0);
    ASSERT_GE(ck, 0);
    size_t n = 0;
    for (const auto& row : ply.rows) {
      if (!std::isfinite(row[cv])) continue;
      const double H = row[ch], K = row[ck];
      const double expect = field == "willmore" ? H * H : H * H - K;
      // The PLY stores floats: H, K and the value each within 2^-24 relative.
      const double tol = 4e-7 * (H * H + std::abs(K)) + 1e-30;
      worst = std::max(worst, std::abs(row[cv] - expect) / tol);
      ASSERT_NEAR(row[cv], expect, tol) << field;
      ++n;
    }
    EXPECT_GT(n, 100u);
    CliRun comma = subdiv("curvature '" + model + "' --field " + field + " --grid 4 --range 0.1,2 -o '" + out + "'");
    ASSERT_EQ(comma.status, 0) << comma.err;
    const std::string a = slurp(out);
    CliRun colon = subdiv("curvature '" + model + "' --field " + field + " --grid 4 --range 0.1:2 -o '" + out + "'");
    ASSERT_EQ(colon.status, 0) << colon.err;
    EXPECT_EQ(slurp(out), a);
  }
  std::printf("worst |value - definition| / float bound: %.3f\n", worst);
  std::filesystem::remove_all(dir);
}

TEST(CliCurvature, BadOptionsFailWithoutOutput) {
  ASSERT_FALSE(subdiv_binary().empty());
  const auto dir = temp_dir("bad");
  const std::string m = "'" + subdiv::test::model("cube.obj") + "'", out = (dir / "x.ply").string();
  for (const std::string args :
       {"--field nope", "--field mean --range 3:1", "--field mean --range 1", "--field mean --map rainbow",
        "--field willmore --log --range 0:1", "--field mean --percentile 60", "--field mean --range 1,2,3",
        "--field mean --range nan,1", "--field conformal --range 2,1"}) {
    CliRun r = subdiv("curvature " + m + " " + args + " -o '" + out + "'");
    EXPECT_EQ(r.status, 1) << args;
    EXPECT_FALSE(std::filesystem::exists(out)) << args;
    EXPECT_FALSE(std::filesystem::exists(dir / "x-legend.png")) << args;
  }
  std::filesystem::remove_all(dir);
}

TEST(CliTessellate, FieldsAndMeasuredDeviation) {
  ASSERT_FALSE(subdiv_binary().empty());
  const auto dir = temp_dir("tess");
  const std::string out = (dir / "t.ply").string();
  CliRun r =
      subdiv("tessellate '" + subdiv::test::model("torus_grid.obj") + "' --tolerance 1e-3 --json -o '" + out + "'");
  ASSERT_EQ(r.status, 0);
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_TRUE(j["tolerance_met"].get<bool>());
  EXPECT_LE(j["max_deviation"]["relative"].get<double>(), 1e-3);
  EXPECT_GT(j["max_deviation"]["relative"].get<double>(), 1e-5);
  const Ply ply = read_ply(out);
  for (const char* name : {"nx", "ny", "nz", "K", "H", "k1", "k2", "face", "u", "v"})
    EXPECT_GE(ply.col(name), 0) << name;
  EXPECT_EQ(ply.faces, j["triangles"].get<size_t>());
  // Unit normals; H = (k1 + k2) / 2, K = k1 k2 as written.
  const int nx = ply.col("nx"), K = ply.col("K"), H = ply.col("H"), k1 = ply.col("k1"), k2 = ply.col("k2");
  for (const auto& row : ply.rows) {
    EXPECT_NEAR(std::hypot(row[nx], row[nx + 1], row[nx + 2]), 1.0, 1e-6);
    EXPECT_NEAR(row[H], 0.5 * (row[k1] + row[k2]), 1e-5 * (1 + std::abs(row[H])));
    EXPECT_NEAR(row[K], row[k1] * row[k2], 1e-5 * (1 + std::abs(row[K])));
  }
  for (const std::string bad : {"", "--grid 4 --tolerance 1e-3", "--tolerance -1", "--grid 0"}) {
    std::filesystem::remove(out);
    CliRun b = subdiv("tessellate '" + subdiv::test::model("cube.obj") + "' " + bad + " -o '" + out + "'");
    EXPECT_EQ(b.status, 1) << bad;
    EXPECT_FALSE(std::filesystem::exists(out)) << bad;
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
