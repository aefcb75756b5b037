// OFF reading (OFF, COFF, NOFF, CNOFF, STOFF headers; '#' comments; per-vertex and
// per-face colours skipped) and writing. Reference: Geomview's OFF(5) description,
// http://www.geomview.org/docs/html/OFF.html. Each vertex and face is read from its own
// line, so errors can name the line.
#include "mesh/line_reader.h"
#include "mesh/mesh_format.h"

#include <algorithm>
#include <climits>
#include <cstdint>
#include <iostream>

namespace subdiv {
namespace {

bool is_off_keyword(std::string_view k) {
  if (k.size() < 3 || k.substr(k.size() - 3) != "OFF") return false;
  std::string_view pre = k.substr(0, k.size() - 3);
  if (pre.substr(0, 2) == "ST") pre.remove_prefix(2);
  if (!pre.empty() && pre[0] == 'C') pre.remove_prefix(1);
  if (!pre.empty() && pre[0] == 'N') pre.remove_prefix(1);
  return pre.empty();
}

}  // namespace

Polygons read_off_polygons(std::istream& in, const std::string& name, const ReadOptions& opts) {
  // The file size bounds what the header may declare: no allocation from its numbers alone.
  long long size = -1;
  in.seekg(0, std::ios::end);
  if (in) size = static_cast<long long>(in.tellg());
  in.clear();
  in.seekg(0, std::ios::beg);
  in.clear();  // a pipe cannot seek: read it from where it is, with the counts unchecked

  LineReader r(in, name);
  std::vector<std::string_view> t;
  auto next_nonempty = [&]() {
    while (r.next(t))
      if (!t.empty()) return true;
    return false;
  };
  if (!next_nonempty()) {
    if (!r.saw_any_byte()) throw mesh_error(name, 0, "empty file");
    throw mesh_error(name, r.line(), "no OFF header, only comments or blank lines");
  }
  size_t first = 0;
  if (is_off_keyword(t[0])) {
    first = 1;
    if (t.size() > 1 && t[1] == "BINARY") r.fail("binary OFF is not supported");
  } else if (t[0].size() >= 3 && t[0].substr(t[0].size() - 3) == "OFF") {
    r.fail("unsupported OFF variant '" + std::string(t[0]) + "' (4OFF and nOFF are not 3-D polygon meshes)");
  } else if (t[0].find_first_not_of("0123456789") != std::string_view::npos) {
    r.fail("not an OFF file: header is '" + std::string(t[0].substr(0, 20)) + "', expected OFF");
  }
  if (t.size() == first) {  // counts on the next line
    if (!next_nonempty()) r.fail("file ends before the vertex and face counts");
    first = 0;
  }
  if (t.size() < first + 2) r.fail("header needs vertex, face (and edge) counts");
  long long nv = r.to_int(t[first], "vertex count"), nf = r.to_int(t[first + 1], "face count");
  if (nv < 0 || nf < 0) r.fail("negative vertex or face count");
  const int header_line = r.line();
  if (nv > INT_MAX || nf > INT_MAX ||
      (size >= 0 && nv * 6 + nf * 8 > size + 1))  // "0 0 0\n" and "3 0 1 2\n" are the shortest lines
    r.fail("header declares " + std::to_string(nv) + " vertices and " + std::to_string(nf) +
           " faces, more than the file (" + std::to_string(size) + " bytes) can hold");
  if (nf == 0) r.fail("header declares no faces");

  Polygons p;
  // Without a known size (a pipe) the counts are unchecked: reserve a bounded amount only.
  const size_t cap = size >= 0 ? SIZE_MAX : size_t{1} << 20;
  p.points.reserve(std::min(static_cast<size_t>(nv), cap));
  p.face_offsets.reserve(std::min(static_cast<size_t>(nf) + 1, cap));
  p.lines.faces.reserve(std::min(static_cast<size_t>(nf), cap));
  auto ends_early = [&](const char* what, long long got, long long want) {
    throw mesh_error(name, r.line(),
                     "file ends after " + std::to_string(got) + " of " + std::to_string(want) + " " + what +
                         " declared in the header (line " + std::to_string(header_line) + ")");
  };
  for (long long i = 0; i < nv; ++i) {
    if (!next_nonempty()) ends_early("vertices", i, nv);
    if (t.size() < 3) r.fail("vertex needs 3 coordinates, got " + std::to_string(t.size()));
    p.points.push_back({r.to_coordinate(t[0]), r.to_coordinate(t[1]), r.to_coordinate(t[2])});
  }
  std::vector<int> face;
  for (long long f = 0; f < nf; ++f) {
    if (!next_nonempty()) ends_early("faces", f, nf);
    long long n = r.to_int(t[0], "face vertex count");
    if (n < 3) r.fail("face needs at least 3 vertices, got " + std::to_string(n));
    if (static_cast<long long>(t.size()) - 1 < n)
      r.fail("face declares " + std::to_string(n) + " vertices but lists " + std::to_string(t.size() - 1));
    face.clear();
    for (long long k = 1; k <= n; ++k) {
      long long v = r.to_int(t[k], "face vertex index");
      if (v < 0 || v >= nv)
        r.fail("face vertex index " + std::to_string(v) + " is out of range (0-based, " + std::to_string(nv) +
               " vertices)");
      face.push_back(static_cast<int>(v));
    }
    // Anything after the indices is the face's colour: skipped.
    p.add_face(face.data(), static_cast<int>(face.size()));
    p.lines.faces.push_back(r.line());
  }
  if (next_nonempty()) {
    auto warn = opts.warn ? opts.warn : [](const std::string& s) { std::cerr << "warning: " << s << "\n"; };
    warn(name + ":" + std::to_string(r.line()) + ": data after the last face is ignored");
  }
  return p;
}

void write_off(const Polygons& p, std::ostream& out, const WriteOptions& opts) {
  std::vector<char> skip(p.n_faces(), 0);
  if (opts.skip_holes)
    for (int f : p.holes) skip[f] = 1;
  size_t nf = 0;
  for (char s : skip) nf += !s;
  out << "OFF\n" << p.points.size() << ' ' << nf << " 0\n";
  for (const auto& q : p.points) {
    write_number(out, q[0]), out << ' ', write_number(out, q[1]), out << ' ', write_number(out, q[2]), out << '\n';
  }
  for (size_t f = 0; f < p.n_faces(); ++f) {
    if (skip[f]) continue;
    out << p.face_size(f);
    for (int k = p.face_offsets[f]; k < p.face_offsets[f + 1]; ++k) out << ' ' << p.face_vertices[k];
    out << '\n';
  }
}

}  // namespace subdiv
