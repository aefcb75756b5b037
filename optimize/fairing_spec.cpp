// Parsing of the fairing specs: energy weights and vertex selections.
#include "optimize/fairing.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <sstream>
#include <stdexcept>

namespace subdiv::optimize {

namespace {

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::string cur;
  std::istringstream in(s);
  while (std::getline(in, cur, sep)) out.push_back(cur);
  if (!s.empty() && s.back() == sep) out.push_back("");
  return out;
}

std::string trim(const std::string& s) {
  const size_t b = s.find_first_not_of(" \t"), e = s.find_last_not_of(" \t");
  return b == std::string::npos ? "" : s.substr(b, e - b + 1);
}

bool parse_long(const std::string& s, long& out) {
  if (s.empty()) return false;
  char* end = nullptr;
  errno = 0;
  out = std::strtol(s.c_str(), &end, 10);
  return errno == 0 && end && *end == '\0';
}

}  // namespace

EnergyWeights parse_energy_spec(const std::string& spec) {
  EnergyWeights w;
  bool any = false;
  std::vector<const double*> seen;
  for (const std::string& raw : split(spec, ',')) {
    const std::string term = trim(raw);
    const size_t eq = term.find('=');
    if (term.empty() || eq == std::string::npos)
      throw std::invalid_argument("'" + term + "' is not NAME=WEIGHT (e.g. area=1,willmore=0.1)");
    const std::string name = trim(term.substr(0, eq)), value = trim(term.substr(eq + 1));
    char* end = nullptr;
    const double x = std::strtod(value.c_str(), &end);
    if (value.empty() || !end || *end != '\0' || !std::isfinite(x))
      throw std::invalid_argument("weight of '" + name + "' is not a finite number: '" + value + "'");
    if (x < 0) throw std::invalid_argument("weight of '" + name + "' is negative: " + value);
    double* slot = name == "area"                                  ? &w.area
                   : name == "willmore"                            ? &w.willmore
                   : (name == "thinplate" || name == "thin-plate") ? &w.thinplate
                   : name == "fidelity"                            ? &w.fidelity
                                                                   : nullptr;
    if (!slot)
      throw std::invalid_argument("unknown energy '" + name + "' (known: area, willmore, thinplate, fidelity)");
    for (const double* s : seen)
      if (s == slot) throw std::invalid_argument("energy '" + name + "' is given twice: give each term once");
    seen.push_back(slot);
    *slot = x;
    any = any || x > 0;
  }
  if (!any) throw std::invalid_argument("no energy term has a positive weight");
  return w;
}

std::vector<char> parse_vertex_selection(const Mesh& mesh, const std::string& spec) {
  const long V = static_cast<long>(mesh.n_vertices());
  std::vector<char> sel(static_cast<size_t>(V), 0);
  for (const std::string& raw : split(spec, ',')) {
    const std::string tok = trim(raw);
    if (tok == "boundary") {
      bool any = false;
      for (auto v : mesh.poly.vertices())
        if (mesh.poly.is_boundary(v)) sel[v.idx()] = 1, any = true;
      if (!any) throw std::invalid_argument("'boundary': the mesh is closed, it has no boundary vertex");
      continue;
    }
    if (tok == "all") {
      std::fill(sel.begin(), sel.end(), 1);
      continue;
    }
    long a = 0, b = 0;
    const size_t dash = tok.find('-', 1);
    bool ok;
    if (dash == std::string::npos) {
      ok = parse_long(tok, a);
      b = a;
    } else {
      ok = parse_long(tok.substr(0, dash), a) && parse_long(tok.substr(dash + 1), b);
    }
    if (!ok) throw std::invalid_argument("'" + tok + "' is not an index, a range A-B, 'boundary' or 'all'");
    if (a > b) throw std::invalid_argument("range '" + tok + "' is empty (start after end)");
    if (a < 0 || b >= V)
      throw std::invalid_argument("index " + std::to_string(a < 0 ? a : b) + " out of range [0, " +
                                  std::to_string(V - 1) + "]");
    for (long i = a; i <= b; ++i) sel[i] = 1;
  }
  return sel;
}

const char* solver_name(Solver s) {
  switch (s) {
    case Solver::LevenbergMarquardt:
      return "lm";
    case Solver::Dogleg:
      return "dogleg";
    case Solver::LBFGS:
      return "lbfgs";
    case Solver::NonlinearCG:
      return "ncg";
  }
  return "?";
}

const char* keep_name(Keep k) {
  switch (k) {
    case Keep::None:
      return "none";
    case Keep::Volume:
      return "volume";
    case Keep::Area:
      return "area";
  }
  return "?";
}

const char* status_name(FairingStatus s) {
  switch (s) {
    case FairingStatus::Converged:
      return "converged";
    case FairingStatus::MaxIterations:
      return "max_iterations";
    case FairingStatus::Interrupted:
      return "interrupted";
    case FairingStatus::NonFinite:
      return "non_finite";
    case FairingStatus::Degenerate:
      return "degenerate";
    case FairingStatus::QuadratureMismatch:
      return "quadrature_mismatch";
    case FairingStatus::Failed:
      return "failed";
  }
  return "?";
}

}  // namespace subdiv::optimize
