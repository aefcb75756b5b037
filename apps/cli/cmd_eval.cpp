// `subdiv eval IN (--at SAMPLES.csv | --grid N) -o OUT.csv`: exact limit-surface evaluation
// (subdiv/limit_eval.h) at given (face, u, v) samples or on an N x N grid per face (per
// sub-face for n-gons), with the differential geometry of each point
// (subdiv/differential.h). (u, v) is OpenSubdiv Bfr's parameterization of the face.
// SAMPLES.csv has the header `face,u,v`; a bad row (not three numbers, face out of range,
// a hole face, (u, v) outside the face's domain) is an error naming the row, and no output
// is written. The `exact` column is 1 for exact evaluation, 0 for approximate.
#include "apps/cli/commands.h"
#include "mesh/atomic_file.h"
#include "mesh/mesh_io.h"
#include "subdiv/differential.h"
#include "subdiv/limit_eval.h"

#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>
#include <vector>

namespace subdiv::cli {
namespace {

struct EvalArgs {
  std::string input, samples, output;
  int grid = 0;
};

struct Sample {
  int face;
  double u, v;
};

std::string trim(const std::string& s) {
  const size_t a = s.find_first_not_of(" \t\r"), b = s.find_last_not_of(" \t\r");
  return a == std::string::npos ? "" : s.substr(a, b - a + 1);
}

std::vector<Sample> read_samples(const std::string& path, const LimitEvaluator& eval) {
  std::ifstream in(path);
  if (!in) throw CliError(path + ": cannot open");
  std::string line;
  int lineno = 0;
  std::vector<Sample> out;
  bool header = false;
  while (std::getline(in, line)) {
    ++lineno;
    std::string t = trim(line);
    if (t.empty()) continue;
    const std::string where = path + ":" + std::to_string(lineno) + ": ";
    if (!header) {
      std::string compact;
      for (char c : t)
        if (c != ' ' && c != '\t') compact += c;
      if (compact != "face,u,v") throw CliError(where + "expected the header 'face,u,v', got '" + t + "'");
      header = true;
      continue;
    }
    std::stringstream ss(t);
    std::string a, b, c, extra;
    if (!std::getline(ss, a, ',') || !std::getline(ss, b, ',') || !std::getline(ss, c, ',') || std::getline(ss, extra, ','))
      throw CliError(where + "expected 'face,u,v', got '" + t + "'");
    Sample s;
    try {
      size_t ia = 0, ib = 0, ic = 0;
      const long f = std::stol(trim(a), &ia);
      s.u = std::stod(trim(b), &ib);
      s.v = std::stod(trim(c), &ic);
      if (ia != trim(a).size() || ib != trim(b).size() || ic != trim(c).size()) throw std::invalid_argument("");
      if (f < 0 || f >= eval.n_faces())
        throw CliError(where + "face " + trim(a) + " out of range [0, " + std::to_string(eval.n_faces()) + ")");
      s.face = static_cast<int>(f);
    } catch (const CliError&) {
      throw;
    } catch (const std::exception&) {
      throw CliError(where + "expected an integer face and two numbers, got '" + t + "'");
    }
    if (eval.face_method(s.face) == FaceMethod::Hole) throw CliError(where + "face " + std::to_string(s.face) + " is a hole");
    if (!eval.face_domain_contains(s.face, s.u, s.v))
      throw CliError(where + "(u, v) = (" + trim(b) + ", " + trim(c) + ") is outside the domain of face " +
                     std::to_string(s.face) + (eval.face_size(s.face) == 4 ? " ([0,1]^2)" : " (Bfr's quad sub-faces)"));
    out.push_back(s);
  }
  if (!header) throw CliError(path + ": empty (expected the header 'face,u,v')");
  return out;
}

std::vector<Sample> grid_samples(const LimitEvaluator& eval, int N) {
  std::vector<Sample> out;
  auto coord = [N](int i) { return N == 1 ? 0.5 : double(i) / (N - 1); };
  for (int f = 0; f < eval.n_faces(); ++f) {
    if (eval.face_method(f) == FaceMethod::Hole) continue;
    const int n = eval.face_size(f);
    if (n == 4) {
      for (int j = 0; j < N; ++j)
        for (int i = 0; i < N; ++i) out.push_back({f, coord(i), coord(j)});
      continue;
    }
    const int udim = n < 10 ? 2 + (n > 4) : 1 + static_cast<int>(std::sqrt(float(n - 1)));
    for (int k = 0; k < n; ++k)
      for (int j = 0; j < N; ++j)
        for (int i = 0; i < N; ++i) out.push_back({f, k % udim + 0.5 * coord(i), k / udim + 0.5 * coord(j)});
  }
  return out;
}

int run_eval(const EvalArgs& a) {
  if (lower_extension(a.output) != ".csv") throw CliError(a.output + ": output must be a .csv file");
  if (a.samples.empty() == (a.grid == 0)) throw CliError("give exactly one of --at SAMPLES.csv and --grid N");
  if (a.samples.empty() && a.grid < 1) throw CliError("--grid must be >= 1, got " + std::to_string(a.grid));
  const Mesh mesh = read_mesh(a.input);
  const LimitEvaluator eval(mesh);
  const std::vector<Sample> samples = a.samples.empty() ? grid_samples(eval, a.grid) : read_samples(a.samples, eval);
  ensure_parent_dir(a.output);
  AtomicFile file(a.output);
  std::ostream& out = file.stream();
  out << "face,u,v,x,y,z,du_x,du_y,du_z,dv_x,dv_y,dv_z,duu_x,duu_y,duu_z,duv_x,duv_y,duv_z,dvv_x,dvv_y,dvv_z,"
         "nx,ny,nz,K,H,k1,k2,exact\n";
  char buf[64];
  auto num = [&](double x) {
    std::snprintf(buf, sizeof buf, "%.17g", x);
    out << buf;
  };
  int approximate = 0;
  for (const Sample& s : samples) {
    const LimitPoint p = eval.evaluate(s.face, s.u, s.v);
    const Differential d = differential(p);  // uses p.duu_c.. (accurate near EVs)
    out << s.face << ',';
    num(s.u);
    out << ',';
    num(s.v);
    for (const Vec3* w : {&p.P, &p.Du, &p.Dv, &p.Duu, &p.Duv, &p.Dvv, &d.normal})
      for (int c = 0; c < 3; ++c) {
        out << ',';
        num((*w)[c]);
      }
    for (double x : {d.K, d.H, d.k1, d.k2}) {
      out << ',';
      num(x);
    }
    out << ',' << (p.exact ? 1 : 0) << '\n';
    approximate += !p.exact;
  }
  file.commit();
  std::cout << "wrote " << a.output << ": " << samples.size() << " points";
  if (approximate) std::cout << " (" << approximate << " approximate: faces near boundaries, creases or holes)";
  std::cout << "\n";
  return 0;
}

SUBDIV_REGISTER_COMMAND(eval, "eval", "Exact limit-surface evaluation at (face, u, v) samples or on a grid",
                        [](CLI::App& sub) {
  auto a = std::make_shared<EvalArgs>();
  sub.add_option("input", a->input, "Input mesh (.obj, .off)")->required();
  sub.add_option("--at", a->samples, "CSV of samples with header face,u,v");
  sub.add_option("--grid", a->grid, "N x N grid per face (per sub-face for n-gons)");
  sub.add_option("-o,--output", a->output, "Output .csv")->required();
  return [a]() { return run_eval(*a); };
});

}  // namespace
}  // namespace subdiv::cli
