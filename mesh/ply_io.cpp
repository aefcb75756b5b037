// PLY writing, ASCII or binary (http://paulbourke.net/dataformats/ply/): positions as
// double, the mesh's vertex attributes with their own types, optional per-vertex scalars (float
// or double) and uchar colours, faces as `list uchar int vertex_indices` (`list int int` when a
// face has more than 255 vertices) and the "uv" channel as a per-corner `texcoord` list.
#include "mesh/mesh_format.h"

#include <algorithm>
#include <charconv>
#include <cstdint>
#include <cstdio>
#include <cmath>
#include <cstring>
#include <limits>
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

namespace {

const char* type_name(PlyType t) {
  switch (t) {
    case PlyType::Int8: return "char";
    case PlyType::UInt8: return "uchar";
    case PlyType::Int16: return "short";
    case PlyType::UInt16: return "ushort";
    case PlyType::Int32: return "int";
    case PlyType::UInt32: return "uint";
    case PlyType::Float32: return "float";
    case PlyType::Float64: return "double";
  }
  return "double";
}

template <class T>
T to_int(double x) {  // rounded and clamped to T's range (refined colours are not integers)
  const double lo = static_cast<double>(std::numeric_limits<T>::min());
  const double hi = static_cast<double>(std::numeric_limits<T>::max());
  return static_cast<T>(std::min(hi, std::max(lo, std::nearbyint(x))));
}

// One value of a column, binary (host order, as the header declares) or ASCII.
void put_value(std::ostream& out, PlyType t, double x, bool binary) {
  char buf[32];
  switch (t) {
    case PlyType::Int8: binary ? put(out, to_int<std::int8_t>(x)) : void(out << int(to_int<std::int8_t>(x))); return;
    case PlyType::UInt8: binary ? put(out, to_int<std::uint8_t>(x)) : void(out << int(to_int<std::uint8_t>(x))); return;
    case PlyType::Int16: binary ? put(out, to_int<std::int16_t>(x)) : void(out << to_int<std::int16_t>(x)); return;
    case PlyType::UInt16: binary ? put(out, to_int<std::uint16_t>(x)) : void(out << to_int<std::uint16_t>(x)); return;
    case PlyType::Int32: binary ? put(out, to_int<std::int32_t>(x)) : void(out << to_int<std::int32_t>(x)); return;
    case PlyType::UInt32: binary ? put(out, to_int<std::uint32_t>(x)) : void(out << to_int<std::uint32_t>(x)); return;
    case PlyType::Float32: {
      // A float property is written with float precision, as a reader would see it in binary.
      const float f = static_cast<float>(x);
      if (binary) return put(out, f);
      auto res = std::to_chars(buf, buf + sizeof buf, f);
      out.write(buf, res.ptr - buf);
      return;
    }
    case PlyType::Float64:
      if (binary) return put(out, x);
      write_number(out, x);
      return;
  }
}

struct Column {
  std::string name;
  PlyType type;
  const std::vector<double>* values;
};

}  // namespace

void write_ply(const Polygons& p, std::ostream& out, const WriteOptions& opts, const std::string& name) {
  const size_t nv = p.points.size();
  const bool colors = !opts.vertex_colors.empty();
  if (colors && opts.vertex_colors.size() != nv)
    throw MeshError(name + ": " + std::to_string(opts.vertex_colors.size()) + " vertex colours for " +
                    std::to_string(nv) + " vertices");
  // Columns after x y z: the mesh's own attributes (unless the options give one of that name
  // anew), the options' scalars, the options' colours.
  std::vector<Column> cols;
  std::set<std::string> given;
  for (const auto& s : opts.vertex_scalars) given.insert(s.name);
  if (colors) given.insert({"red", "green", "blue"});
  for (const auto& a : p.data.vertex_attributes)
    if (!given.count(a.name)) cols.push_back({a.name, a.type, &a.values});
  for (const auto& s : opts.vertex_scalars) cols.push_back({s.name, s.as_float ? PlyType::Float32 : PlyType::Float64, &s.values});
  std::vector<double> rgb[3];
  if (colors) {
    for (int c = 0; c < 3; ++c) {
      rgb[c].resize(nv);
      for (size_t v = 0; v < nv; ++v) rgb[c][v] = opts.vertex_colors[v][c];
      cols.push_back({c == 0 ? "red" : c == 1 ? "green" : "blue", PlyType::UInt8, &rgb[c]});
    }
  }
  std::set<std::string> names{"x", "y", "z"};
  for (const auto& s : cols) {
    if (s.values->size() != nv)
      throw MeshError(name + ": vertex scalar '" + escaped(s.name) + "' has " + std::to_string(s.values->size()) +
                      " values for " + std::to_string(nv) + " vertices");
    // A header word: printable ASCII without spaces (a newline or NUL would break the header).
    const bool printable =
        std::all_of(s.name.begin(), s.name.end(), [](unsigned char c) { return c > ' ' && c < 127; });
    if (s.name.empty() || !printable || !names.insert(s.name).second)
      throw MeshError(name + ": vertex scalar name '" + escaped(s.name) +
                      "' is empty, is not printable ASCII without spaces, or is used twice");
  }
  const FaceVarying* uv = p.data.channel("uv");
  if (uv && !ply_holds_uv(*uv)) uv = nullptr;
  const PlyType uv_type = uv && uv->single_precision ? PlyType::Float32 : PlyType::Float64;
  std::vector<char> skip(p.n_faces(), 0);
  if (opts.skip_holes)
    for (int f : p.holes) skip[f] = 1;
  size_t nf = 0;
  int max_degree = 0;
  for (size_t f = 0; f < p.n_faces(); ++f)
    if (!skip[f]) ++nf, max_degree = std::max(max_degree, p.face_size(f));
  const bool wide_count = max_degree > 255;
  const bool wide_tex = 2 * max_degree > 255;
  const bool binary = opts.binary;

  out << "ply\nformat "
      << (!binary                ? "ascii"
          : host_little_endian() ? "binary_little_endian"
                                 : "binary_big_endian")
      << " 1.0\ncomment written by subdiv\n";
  out << "element vertex " << nv << "\nproperty double x\nproperty double y\nproperty double z\n";
  for (const auto& c : cols) out << "property " << type_name(c.type) << ' ' << c.name << '\n';
  out << "element face " << nf << "\nproperty list " << (wide_count ? "int" : "uchar") << " int vertex_indices\n";
  if (uv) out << "property list " << (wide_tex ? "int " : "uchar ") << type_name(uv_type) << " texcoord\n";
  out << "end_header\n";

  for (size_t v = 0; v < nv; ++v) {
    const auto& q = p.points[v];
    for (int d = 0; d < 3; ++d) {
      if (!binary && d) out << ' ';
      put_value(out, PlyType::Float64, q[d], binary);
    }
    for (const auto& c : cols) {
      if (!binary) out << ' ';
      put_value(out, c.type, (*c.values)[v], binary);
    }
    if (!binary) out << '\n';
  }
  for (size_t f = 0; f < p.n_faces(); ++f) {
    if (skip[f]) continue;
    const int n = p.face_size(f);
    if (binary) {
      wide_count ? put(out, static_cast<std::int32_t>(n)) : put(out, static_cast<std::uint8_t>(n));
      for (int k = p.face_offsets[f]; k < p.face_offsets[f + 1]; ++k)
        put(out, static_cast<std::int32_t>(p.face_vertices[k]));
      if (uv) wide_tex ? put(out, static_cast<std::int32_t>(2 * n)) : put(out, static_cast<std::uint8_t>(2 * n));
    } else {
      out << n;
      for (int k = p.face_offsets[f]; k < p.face_offsets[f + 1]; ++k) out << ' ' << p.face_vertices[k];
      if (uv) out << ' ' << 2 * n;
    }
    if (uv)
      for (int k = p.face_offsets[f]; k < p.face_offsets[f + 1]; ++k)
        for (int d = 0; d < 2; ++d) {
          if (!binary) out << ' ';
          put_value(out, uv_type, uv->values[size_t(uv->dim) * size_t(uv->corners[k]) + d], binary);
        }
    if (!binary) out << '\n';
  }
}

}  // namespace subdiv
