// `subdiv eval IN (--at SAMPLES.csv | --grid N) -o OUT.csv`: exact limit-surface evaluation
// (subdiv/eval/limit_eval.h) at given (face, u, v) samples or on an N x N grid per face (per
// sub-face for n-gons), with the differential geometry of each point
// (subdiv/eval/differential.h). (u, v) is OpenSubdiv Bfr's parameterization of the face.
// SAMPLES.csv has the header `face,u,v`; a bad row (not three numbers, face out of range,
// a hole face, (u, v) outside the face's domain) is an error naming the row, and no output
// is written. The `exact` column is 1 for exact evaluation, 0 for approximate; the `flags`
// column marks EV points (nan derivatives and curvature), degenerate normals, overflowed
// curvature and approximate points (apps/cli/point_flags.h). Normals are always unit vectors.
#include "apps/cli/commands.h"
#include "apps/cli/guards.h"
#include "apps/cli/point_flags.h"
#include "apps/cli/sample_csv.h"
#include "mesh/atomic_file.h"
#include "mesh/mesh_io.h"
#include "subdiv/eval/differential.h"
#include "subdiv/eval/limit_eval.h"

#include <nlohmann/json.hpp>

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
  bool quiet = false, json = false;
};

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
  if (a.grid > 0) check_eval_grid(mesh, a.grid, a.output);
  const LimitEvaluator eval(mesh);
  const std::vector<Sample> samples = a.samples.empty() ? grid_samples(eval, a.grid) : read_samples(a.samples, eval);
  ensure_parent_dir(a.output);
  AtomicFile file(a.output);
  std::ostream& out = file.stream();
  out << "face,u,v,x,y,z,du_x,du_y,du_z,dv_x,dv_y,dv_z,duu_x,duu_y,duu_z,duv_x,duv_y,duv_z,dvv_x,dvv_y,dvv_z,"
         "nx,ny,nz,K,H,k1,k2,exact,flags\n";
  char buf[64];
  auto num = [&](double x) {
    std::snprintf(buf, sizeof buf, "%.17g", x);
    out << buf;
  };
  FlagCounts counts;
  for (const Sample& s : samples) {
    const LimitPoint p = eval.evaluate(s.face, s.u, s.v);
    const Differential d = differential(p);  // uses p.duu_c.. (accurate near EVs)
    const int flags = (p.at_ev || d.undefined_at_ev ? kFlagEv : 0) | (d.degenerate ? kFlagDegenerateNormal : 0) |
                      (d.overflow ? kFlagOverflow : 0) | (p.exact ? 0 : kFlagApproximate);
    const Vec3 normal = std::abs(d.normal.norm() - 1) < 1e-6 ? d.normal : face_fallback_normal(mesh, s.face);
    out << s.face << ',';
    num(s.u);
    out << ',';
    num(s.v);
    for (const Vec3* w : {&p.P, &p.Du, &p.Dv, &p.Duu, &p.Duv, &p.Dvv, &normal})
      for (int c = 0; c < 3; ++c) {
        out << ',';
        num((*w)[c]);
      }
    for (double x : {d.K, d.H, d.k1, d.k2}) {
      out << ',';
      num(x);
    }
    out << ',' << (p.exact ? 1 : 0) << ',' << flags << '\n';
    counts.add(flags);
  }
  file.commit();
  if (a.json) {
    nlohmann::json j;
    j["output"] = a.output;
    j["points"] = samples.size();
    j["flagged"] = counts.summary();
    std::cout << j.dump(2) << "\n";
    return 0;
  }
  if (a.quiet) return 0;
  std::cout << "wrote " << a.output << ": " << samples.size() << " points";
  if (!counts.summary().empty()) std::cout << " (flagged: " << counts.summary() << "; see the flags column)";
  std::cout << "\n";
  return 0;
}

SUBDIV_REGISTER_COMMAND(eval, "eval", "Exact limit-surface evaluation at (face, u, v) samples or on a grid",
                        [](CLI::App& sub) {
                          auto a = std::make_shared<EvalArgs>();
                          sub.add_option("input", a->input, "Input mesh (.obj, .off, .ply)")->required();
                          sub.add_option("--at", a->samples, "CSV of samples with header face,u,v");
                          sub.add_option("--grid", a->grid,
                                         "N x N grid per face (per sub-face for n-gons), 1..100000 (refused when the "
                                         "output cannot fit on disk)")
                              ->check(CLI::Range(1, 100000));
                          sub.add_option("-o,--output", a->output, "Output .csv")->required();
                          sub.add_flag("-q,--quiet", a->quiet, "No 'wrote' line");
                          sub.add_flag("--json", a->json, "Print what was written as JSON (output, points, flagged)");
                          return [a]() { return run_eval(*a); };
                        });

}  // namespace
}  // namespace subdiv::cli
