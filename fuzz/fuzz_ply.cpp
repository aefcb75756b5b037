// libFuzzer target: the PLY writer (the project writes PLY but never reads it). The input is
// decoded into polygons with any bit patterns for coordinates and scalars, faces of 0 to 300
// vertices, indices and holes in and out of range, scalar names and counts that may clash, and
// colours. The writer must refuse with one line naming the file, or write a file that an
// independent reader below parses back exactly: header counts, body length, every coordinate bit
// for bit, every face.
#include "fuzz/fuzz_check.h"
#include "mesh/mesh_format.h"
#include "mesh/mesh_io.h"

#include <fuzzer/FuzzedDataProvider.h>

#include <cstdint>
#include <cstring>
#include <sstream>
#include <vector>

using namespace subdiv;

namespace {

double any_double(FuzzedDataProvider& in) {
  if (in.ConsumeBool()) return in.ConsumeFloatingPoint<double>();
  const std::uint64_t bits = in.ConsumeIntegral<std::uint64_t>();
  double x;
  std::memcpy(&x, &bits, sizeof x);
  return x;
}

struct Input {
  Polygons polys;
  WriteOptions opts;
};

Input decode(FuzzedDataProvider& in) {
  Input r;
  Polygons& p = r.polys;
  const int nv = in.ConsumeIntegralInRange(0, 48);
  for (int v = 0; v < nv; ++v) p.points.push_back({any_double(in), any_double(in), any_double(in)});
  const int nf = in.ConsumeIntegralInRange(0, 24);
  for (int f = 0; f < nf; ++f) {
    const int n = in.ConsumeBool() ? in.ConsumeIntegralInRange(0, 300) : in.ConsumeIntegralInRange(2, 6);
    std::vector<int> vs(n);
    for (int& v : vs) v = in.ConsumeIntegralInRange(-1, nv);
    p.add_face(vs.data(), n);
  }
  for (int h = in.ConsumeIntegralInRange(0, 3); h > 0; --h) p.holes.push_back(in.ConsumeIntegralInRange(-1, nf));
  for (int s = in.ConsumeIntegralInRange(0, 4); s > 0; --s) {
    PlyScalar sc{in.ConsumeRandomLengthString(6), {}, in.ConsumeBool()};
    const int count = in.ConsumeBool() ? nv : in.ConsumeIntegralInRange(0, nv + 1);
    for (int i = 0; i < count; ++i) sc.values.push_back(any_double(in));
    r.opts.vertex_scalars.push_back(std::move(sc));
  }
  if (in.ConsumeBool()) {
    const int count = in.ConsumeBool() ? nv : in.ConsumeIntegralInRange(0, nv + 1);
    for (int i = 0; i < count; ++i)
      r.opts.vertex_colors.push_back(
          {in.ConsumeIntegral<std::uint8_t>(), in.ConsumeIntegral<std::uint8_t>(), in.ConsumeIntegral<std::uint8_t>()});
  }
  r.opts.binary = in.ConsumeBool();
  r.opts.skip_holes = in.ConsumeBool();
  return r;
}

template <class T>
T take(const std::string& body, size_t& at) {
  fuzz::check(at + sizeof(T) <= body.size(), "binary PLY body ends early");
  T x;
  std::memcpy(&x, body.data() + at, sizeof x);
  at += sizeof x;
  return x;
}

// The faces the file should hold: all but holes when they are skipped.
std::vector<size_t> written_faces(const Input& in) {
  std::vector<char> skip(in.polys.n_faces(), 0);
  if (in.opts.skip_holes)
    for (int h : in.polys.holes) skip[h] = 1;
  std::vector<size_t> out;
  for (size_t f = 0; f < skip.size(); ++f)
    if (!skip[f]) out.push_back(f);
  return out;
}

void check_file(const Input& in, const std::string& file) {
  const Polygons& p = in.polys;
  const size_t end = file.find("end_header\n");
  fuzz::check(end != std::string::npos, "no end_header");
  std::istringstream header(file.substr(0, end));
  std::string word, kind;
  size_t nv = 0, nf = 0, props = 0;
  bool wide = false;
  while (header >> word) {
    if (word == "element") {
      header >> kind >> (kind == "vertex" ? nv : nf);
    } else if (word == "property") {
      header >> kind;
      if (kind == "list") {
        header >> kind;
        wide = kind == "int";
        header >> kind >> kind;
      } else {
        header >> kind, ++props;
      }
    }
  }
  const std::vector<size_t> faces = written_faces(in);
  fuzz::check(nv == p.points.size() && nf == faces.size(), "PLY header counts differ from the mesh");
  fuzz::check(props == 3 + in.opts.vertex_scalars.size() + 3 * !in.opts.vertex_colors.empty(), "property count");
  const std::string body = file.substr(end + 11);
  if (!in.opts.binary) {
    std::istringstream text(body);
    std::string line;
    for (const auto& q : p.points) {
      fuzz::check(static_cast<bool>(std::getline(text, line)), "ASCII PLY ends before its vertices");
      std::istringstream ls(line);
      std::vector<std::string> tok;
      for (std::string t; ls >> t;) tok.push_back(t);
      fuzz::check(tok.size() == props, "ASCII vertex line has " + std::to_string(tok.size()) + " values");
      for (int c = 0; c < 3; ++c)
        fuzz::check(std::strtod(tok[c].c_str(), nullptr) == q[c], "ASCII coordinate does not read back: " + tok[c]);
    }
    for (size_t f : faces) {
      fuzz::check(static_cast<bool>(std::getline(text, line)), "ASCII PLY ends before its faces");
      std::istringstream ls(line);
      int n = -1;
      ls >> n;
      fuzz::check(n == p.face_size(f), "ASCII face size differs");
      for (int k = 0, v = 0; k < n; ++k)
        fuzz::check(ls >> v && v == p.face_vertices[p.face_offsets[f] + k], "ASCII face index differs");
    }
    fuzz::check(!std::getline(text, line), "ASCII PLY has more lines than its header says");
    return;
  }
  size_t at = 0;
  for (size_t v = 0; v < nv; ++v) {
    for (double x : p.points[v]) {
      const double y = take<double>(body, at);
      fuzz::check(std::memcmp(&x, &y, sizeof x) == 0, "binary coordinate differs");
    }
    for (const auto& s : in.opts.vertex_scalars) at += s.as_float ? 4 : 8;
    at += 3 * !in.opts.vertex_colors.empty();
  }
  for (size_t f : faces) {
    const int n = wide ? take<std::int32_t>(body, at) : take<std::uint8_t>(body, at);
    fuzz::check(n == p.face_size(f), "face size differs");
    for (int k = 0; k < n; ++k)
      fuzz::check(take<std::int32_t>(body, at) == p.face_vertices[p.face_offsets[f] + k], "face index differs");
  }
  fuzz::check(at == body.size(), "binary PLY body is longer than its header says");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  FuzzedDataProvider provider(data, size);
  const Input in = decode(provider);
  const std::string name = "fuzz.ply";
  std::ostringstream out;
  try {
    check_writable(in.polys, name);
    write_ply(in.polys, out, in.opts, name);
  } catch (const MeshError& e) {
    fuzz::check_message(e.what(), name);
    return 0;
  }
  check_file(in, out.str());
  return 0;
}
