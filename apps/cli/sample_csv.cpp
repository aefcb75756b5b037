#include "apps/cli/sample_csv.h"

#include "apps/cli/commands.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace subdiv::cli {
namespace {

std::string trim(const std::string& s) {
  const size_t a = s.find_first_not_of(" \t\r"), b = s.find_last_not_of(" \t\r");
  return a == std::string::npos ? "" : s.substr(a, b - a + 1);
}

// One data row "face,u,v" (WHERE prefixes the message); range checks against EVAL.
Sample parse_row(const std::string& t, const std::string& where, const LimitEvaluator& eval) {
  std::stringstream ss(t);
  std::string a, b, c, extra;
  if (!std::getline(ss, a, ',') || !std::getline(ss, b, ',') || !std::getline(ss, c, ',') ||
      std::getline(ss, extra, ','))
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
  if (!std::isfinite(s.u) || !std::isfinite(s.v)) throw CliError(where + "(u, v) must be finite, got '" + t + "'");
  if (eval.face_method(s.face) == FaceMethod::Hole)
    throw CliError(where + "face " + std::to_string(s.face) + " is a hole");
  if (!eval.face_domain_contains(s.face, s.u, s.v))
    throw CliError(where + "(u, v) = (" + trim(b) + ", " + trim(c) + ") is outside the domain of face " +
                   std::to_string(s.face) + (eval.face_size(s.face) == 4 ? " ([0,1]^2)" : " (Bfr's quad sub-faces)"));
  return s;
}

}  // namespace

std::vector<Sample> read_samples(std::istream& in, const std::string& path, const LimitEvaluator& eval) {
  std::string line;
  int lineno = 0;
  std::vector<Sample> out;
  bool header = false;
  while (std::getline(in, line)) {
    ++lineno;
    const std::string t = trim(line);
    if (t.empty()) continue;
    const std::string where = path + ":" + std::to_string(lineno) + ": ";
    if (t.find('\0') != std::string::npos) throw CliError(where + "binary data (NUL byte) in a CSV file");
    if (!header) {
      std::string compact;
      for (char c : t)
        if (c != ' ' && c != '\t') compact += c;
      if (compact != "face,u,v")
        throw CliError(where + "expected the header 'face,u,v', got '" + t.substr(0, 80) + "'");
      header = true;
      continue;
    }
    out.push_back(parse_row(t, where, eval));
  }
  if (!header) throw CliError(path + ": empty (expected the header 'face,u,v')");
  return out;
}

std::vector<Sample> read_samples(const std::string& path, const LimitEvaluator& eval) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw CliError(path + ": is a directory, not a CSV file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw CliError(path + ": cannot open");
  return read_samples(in, path, eval);
}

}  // namespace subdiv::cli
