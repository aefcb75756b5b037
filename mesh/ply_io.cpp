// PLY writing, ASCII or binary (http://paulbourke.net/dataformats/ply/): positions as
// double, optional per-vertex scalars (float or double) and uchar colours, faces as
// `list uchar int vertex_indices` (`list int int` when a face has more than 255 vertices).
#include "mesh/mesh_format.h"

#include <algorithm>
#include <charconv>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <set>

namespace subdiv {
namespace {

bool host_little_endian() {
  const std::uint16_t one = 1;
  unsigned char b;
  std::memcpy(&b, &one, 1);
  return b == 1;
}

// NAME with bytes outside printable ASCII as \xHH, so that a message stays one line.
std::string escaped(const std::string& name) {
  std::string out;
  for (unsigned char c : name) {
    if (c >= ' ' && c < 127) {
      out += static_cast<char>(c);
    } else {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02x", c);
      out += buf;
    }
  }
  return out;
}

template <class T>
void put(std::ostream& out, T v) {
  out.write(reinterpret_cast<const char*>(&v), sizeof v);  // host order, declared in the header
}

}  // namespace

void write_ply(const Polygons& p, std::ostream& out, const WriteOptions& opts, const std::string& name) {
  const size_t nv = p.points.size();
  std::set<std::string> names{"x", "y", "z", "red", "green", "blue"};
  for (const auto& s : opts.vertex_scalars) {
    if (s.values.size() != nv)
      throw MeshError(name + ": vertex scalar '" + escaped(s.name) + "' has " + std::to_string(s.values.size()) +
                      " values for " + std::to_string(nv) + " vertices");
    // A header word: printable ASCII without spaces (a newline or NUL would break the header).
    const bool printable =
        std::all_of(s.name.begin(), s.name.end(), [](unsigned char c) { return c > ' ' && c < 127; });
    if (s.name.empty() || !printable || !names.insert(s.name).second)
      throw MeshError(name + ": vertex scalar name '" + escaped(s.name) +
                      "' is empty, is not printable ASCII without spaces, or is used twice");
  }
  const bool colors = !opts.vertex_colors.empty();
  if (colors && opts.vertex_colors.size() != nv)
    throw MeshError(name + ": " + std::to_string(opts.vertex_colors.size()) + " vertex colours for " +
                    std::to_string(nv) + " vertices");
  std::vector<char> skip(p.n_faces(), 0);
  if (opts.skip_holes)
    for (int f : p.holes) skip[f] = 1;
  size_t nf = 0;
  int max_degree = 0;
  for (size_t f = 0; f < p.n_faces(); ++f)
    if (!skip[f]) ++nf, max_degree = std::max(max_degree, p.face_size(f));
  const bool wide_count = max_degree > 255;

  out << "ply\nformat "
      << (!opts.binary           ? "ascii"
          : host_little_endian() ? "binary_little_endian"
                                 : "binary_big_endian")
      << " 1.0\ncomment written by subdiv\n";
  out << "element vertex " << nv << "\nproperty double x\nproperty double y\nproperty double z\n";
  for (const auto& s : opts.vertex_scalars) out << "property " << (s.as_float ? "float " : "double ") << s.name << '\n';
  if (colors) out << "property uchar red\nproperty uchar green\nproperty uchar blue\n";
  out << "element face " << nf << "\nproperty list " << (wide_count ? "int" : "uchar") << " int vertex_indices\n";
  out << "end_header\n";

  for (size_t v = 0; v < nv; ++v) {
    const auto& q = p.points[v];
    if (opts.binary) {
      for (double x : q) put(out, x);
      for (const auto& s : opts.vertex_scalars)
        s.as_float ? put(out, static_cast<float>(s.values[v])) : put(out, s.values[v]);
      if (colors) out.write(reinterpret_cast<const char*>(opts.vertex_colors[v].data()), 3);
    } else {
      write_number(out, q[0]), out << ' ', write_number(out, q[1]), out << ' ', write_number(out, q[2]);
      for (const auto& s : opts.vertex_scalars) {
        out << ' ';
        // A float property is written with float precision, as a reader would see it in binary.
        if (s.as_float) {
          float x = static_cast<float>(s.values[v]);
          char buf[32];
          auto res = std::to_chars(buf, buf + sizeof buf, x);
          out.write(buf, res.ptr - buf);
        } else {
          write_number(out, s.values[v]);
        }
      }
      if (colors)
        for (auto c : opts.vertex_colors[v]) out << ' ' << static_cast<int>(c);
      out << '\n';
    }
  }
  for (size_t f = 0; f < p.n_faces(); ++f) {
    if (skip[f]) continue;
    const int n = p.face_size(f);
    if (opts.binary) {
      wide_count ? put(out, static_cast<std::int32_t>(n)) : put(out, static_cast<std::uint8_t>(n));
      for (int k = p.face_offsets[f]; k < p.face_offsets[f + 1]; ++k)
        put(out, static_cast<std::int32_t>(p.face_vertices[k]));
    } else {
      out << n;
      for (int k = p.face_offsets[f]; k < p.face_offsets[f + 1]; ++k) out << ' ' << p.face_vertices[k];
      out << '\n';
    }
  }
}

}  // namespace subdiv
