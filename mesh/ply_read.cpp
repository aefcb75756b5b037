// PLY reading (http://paulbourke.net/dataformats/ply/): ASCII, binary little- and big-endian.
// What is kept: the vertex positions (properties x, y, z of any numeric type, in any order among
// other vertex properties), the faces (the list property vertex_indices or vertex_index), every
// other scalar vertex property by name with its type (colours, normals, u v / s t / texture_u
// texture_v, curvature, any scalar: Polygons::data.vertex_attributes) and the per-corner texture
// coordinates of a face list property `texcoord` (2 numbers a corner; equal pairs at one vertex
// share a value, so seams are where the pairs differ). Lists on vertices and other elements
// (edges, materials) are read past. PLY has no OpenSubdiv tags. Errors name the file and the
// header line, or the element and its index in the body (binary) / the line (ASCII).
#include "mesh/line_reader.h"
#include "mesh/mesh_format.h"

#include <algorithm>
#include <array>
#include <climits>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <istream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

namespace subdiv {
namespace {

enum class Type { Int8, UInt8, Int16, UInt16, Int32, UInt32, Float32, Float64 };

bool parse_type(const std::string& s, Type& t) {
  static const std::pair<const char*, Type> names[] = {
      {"char", Type::Int8},     {"int8", Type::Int8},     {"uchar", Type::UInt8},     {"uint8", Type::UInt8},
      {"short", Type::Int16},   {"int16", Type::Int16},   {"ushort", Type::UInt16},   {"uint16", Type::UInt16},
      {"int", Type::Int32},     {"int32", Type::Int32},   {"uint", Type::UInt32},     {"uint32", Type::UInt32},
      {"float", Type::Float32}, {"float32", Type::Float32}, {"double", Type::Float64}, {"float64", Type::Float64}};
  for (const auto& [n, ty] : names)
    if (s == n) return t = ty, true;
  return false;
}

int type_size(Type t) {
  switch (t) {
    case Type::Int8:
    case Type::UInt8:
      return 1;
    case Type::Int16:
    case Type::UInt16:
      return 2;
    case Type::Int32:
    case Type::UInt32:
    case Type::Float32:
      return 4;
    case Type::Float64:
      return 8;
  }
  return 1;
}

bool is_integer(Type t) { return t != Type::Float32 && t != Type::Float64; }

struct Property {
  std::string name;
  Type type = Type::Float64;
  bool list = false;
  Type count_type = Type::UInt8;
};

struct Element {
  std::string name;
  long long count = 0;
  std::vector<Property> props;
  int header_line = 0;
};

enum class Format { Ascii, BinaryLittle, BinaryBig };

struct Header {
  Format format = Format::Ascii;
  std::vector<Element> elements;
  int lines = 0;  // header lines, "end_header" included
};

[[noreturn]] void fail(const std::string& name, int line, const std::string& msg) { throw mesh_error(name, line, msg); }

std::vector<std::string> words(const std::string& line) {
  std::istringstream ss(line);
  std::vector<std::string> w;
  for (std::string s; ss >> s;) w.push_back(s);
  return w;
}

Header read_header(std::istream& in, const std::string& name) {
  Header h;
  std::string line;
  auto next = [&]() {
    if (!std::getline(in, line)) fail(name, h.lines, "the file ends inside the PLY header (no end_header)");
    ++h.lines;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.size() > 4096) fail(name, h.lines, "header line longer than 4096 characters");
  };
  if (in.peek() == std::char_traits<char>::eof()) fail(name, 0, "empty file");
  next();
  if (line != "ply") fail(name, 1, "not a PLY file: the first line is not 'ply'");
  bool have_format = false;
  for (;;) {
    next();
    const std::vector<std::string> w = words(line);
    if (w.empty() || w[0] == "comment" || w[0] == "obj_info") continue;
    if (w[0] == "end_header") break;
    if (w[0] == "format") {
      if (w.size() != 3 || w[2] != "1.0") fail(name, h.lines, "expected 'format ascii|binary_little_endian|binary_big_endian 1.0'");
      if (w[1] == "ascii") h.format = Format::Ascii;
      else if (w[1] == "binary_little_endian") h.format = Format::BinaryLittle;
      else if (w[1] == "binary_big_endian") h.format = Format::BinaryBig;
      else fail(name, h.lines, "unknown PLY format '" + w[1] + "'");
      have_format = true;
    } else if (w[0] == "element") {
      if (w.size() != 3) fail(name, h.lines, "expected 'element NAME COUNT'");
      Element e;
      e.name = w[1];
      e.header_line = h.lines;
      try {
        size_t used = 0;
        e.count = std::stoll(w[2], &used);
        if (used != w[2].size() || e.count < 0) throw std::invalid_argument("");
      } catch (const std::exception&) {
        fail(name, h.lines, "element count '" + w[2] + "' is not a count");
      }
      h.elements.push_back(e);
    } else if (w[0] == "property") {
      if (h.elements.empty()) fail(name, h.lines, "property before any element");
      Property p;
      if (w.size() == 5 && w[1] == "list") {
        p.list = true;
        if (!parse_type(w[2], p.count_type) || !is_integer(p.count_type) || !parse_type(w[3], p.type))
          fail(name, h.lines, "bad list property types '" + w[2] + " " + w[3] + "'");
        p.name = w[4];
      } else if (w.size() == 3) {
        if (!parse_type(w[1], p.type)) fail(name, h.lines, "unknown property type '" + w[1] + "'");
        p.name = w[2];
      } else {
        fail(name, h.lines, "expected 'property TYPE NAME' or 'property list COUNT_TYPE TYPE NAME'");
      }
      h.elements.back().props.push_back(p);
    } else {
      fail(name, h.lines, "unknown header keyword '" + w[0].substr(0, 40) + "'");
    }
  }
  if (!have_format) fail(name, h.lines, "no 'format' line in the PLY header");
  return h;
}

// Values of one element, one after the other, from the ASCII body (a line an element) or the
// binary one; each value as double (integers of up to 32 bits are exact in a double).
class BodyReader {
 public:
  BodyReader(std::istream& in, const std::string& name, Format f, int first_line)
      : in_(in), name_(name), format_(f), lines_(in, name, first_line) {
    swap_ = (f == Format::BinaryBig) == host_little();
  }

  // Starts element `index` of `e` (ASCII: reads its line).
  void begin(const Element& e, long long index) {
    element_ = &e, index_ = index;
    if (format_ != Format::Ascii) return;
    do {
      if (!lines_.next(tokens_)) where_fail("the file ends before " + e.name + " " + std::to_string(index));
    } while (tokens_.empty());
    next_token_ = 0;
  }
  // Checks that an ASCII line held nothing more.
  void end() {
    if (format_ == Format::Ascii && next_token_ != tokens_.size())
      where_fail("more values than the header's properties of " + element_->name);
  }

  // The next value. ASCII: a number (nan and inf allowed: the per-vertex fields the project
  // writes carry them, flagged); integer types must hold an integer. The callers check that
  // what they keep is finite.
  double value(Type t) {
    if (format_ == Format::Ascii) {
      if (next_token_ >= tokens_.size()) where_fail("fewer values than the header's properties of " + element_->name);
      const std::string_view tok = tokens_[next_token_++];
      const std::string text(tok.substr(0, 64));
      char* end = nullptr;
      const double x = std::strtod(text.c_str(), &end);
      if (tok.size() > 64 || end != text.c_str() + text.size())
        where_fail("'" + text.substr(0, 30) + "' is not a number");
      if (is_integer(t) && (!std::isfinite(x) || x != std::floor(x) || x < -2147483648.0 || x > 4294967295.0))
        where_fail("'" + text.substr(0, 30) + "' is not an integer of its property's type");
      return x;
    }
    unsigned char b[8];
    const int n = type_size(t);
    if (!read_bytes(b, n)) where_fail("the file ends inside " + element_->name + " " + std::to_string(index_));
    if (swap_) std::reverse(b, b + n);
    switch (t) {
      case Type::Int8: return static_cast<std::int8_t>(b[0]);
      case Type::UInt8: return b[0];
      case Type::Int16: return load<std::int16_t>(b);
      case Type::UInt16: return load<std::uint16_t>(b);
      case Type::Int32: return load<std::int32_t>(b);
      case Type::UInt32: return load<std::uint32_t>(b);
      case Type::Float32: return load<float>(b);
      case Type::Float64: return load<double>(b);
    }
    return 0;
  }

  [[noreturn]] void where_fail(const std::string& msg) const {
    if (format_ == Format::Ascii) fail(name_, lines_.line(), msg);
    fail(name_, 0, element_->name + " " + std::to_string(index_) + ": " + msg);
  }
  int line() const { return format_ == Format::Ascii ? lines_.line() : 0; }
  bool ascii_has_more() { return format_ == Format::Ascii && next_nonempty(); }
  // Binary: bytes left after the last element (buffered or still in the stream).
  bool binary_has_more() {
    return format_ != Format::Ascii && (pos_ < len_ || in_.peek() != std::char_traits<char>::eof());
  }

 private:
  // Binary bodies are read in 64 KiB blocks: value by value through std::istream::read was about
  // 15% of reading a binary PLY (docs/BENCHMARKS.md, Reading PLY).
  bool read_bytes(unsigned char* out, int n) {
    if (len_ - pos_ < size_t(n)) {
      if (len_ > pos_) std::memmove(buf_.data(), buf_.data() + pos_, len_ - pos_);
      len_ -= pos_, pos_ = 0;
      if (buf_.size() < kBlock) buf_.resize(kBlock);
      in_.read(buf_.data() + len_, std::streamsize(kBlock - len_));
      len_ += size_t(in_.gcount());
      if (len_ < size_t(n)) return false;
    }
    std::memcpy(out, buf_.data() + pos_, size_t(n));
    pos_ += size_t(n);
    return true;
  }
  static constexpr size_t kBlock = 1 << 16;
  std::vector<char> buf_;
  size_t pos_ = 0, len_ = 0;

  template <class T>
  static double load(const unsigned char* b) {
    T v;
    std::memcpy(&v, b, sizeof v);
    return static_cast<double>(v);
  }
  static bool host_little() {
    const std::uint16_t one = 1;
    unsigned char c;
    std::memcpy(&c, &one, 1);
    return c == 1;
  }
  bool next_nonempty() {
    while (lines_.next(tokens_))
      if (!tokens_.empty()) return true;
    return false;
  }
  std::istream& in_;
  const std::string& name_;
  Format format_;
  LineReader lines_;
  std::vector<std::string_view> tokens_;
  size_t next_token_ = 0;
  bool swap_ = false;
  const Element* element_ = nullptr;
  long long index_ = 0;
};

// The smallest number of bytes an element can take in the body (binary: fixed parts and list
// counts; ASCII: one character and a separator a value): the file size bounds the counts.
long long min_element_bytes(const Element& e, Format f) {
  long long n = 0;
  for (const Property& p : e.props) n += f == Format::Ascii ? 2 : p.list ? type_size(p.count_type) : type_size(p.type);
  return std::max<long long>(n, 1);
}

// The face-varying channel of per-corner (u, v) pairs: pairs equal at one vertex share a value.
FaceVarying weld_corner_values(const Polygons& p, const std::vector<double>& uv, bool single) {
  FaceVarying c;
  c.name = "uv";
  c.dim = 2;
  c.single_precision = single;
  c.corners.resize(p.face_vertices.size());
  std::vector<int> first(p.points.size(), -1), next;  // per vertex: its values, chained
  std::vector<int> owner;
  for (size_t k = 0; k < p.face_vertices.size(); ++k) {
    const int v = p.face_vertices[k];
    const double a = uv[2 * k], b = uv[2 * k + 1];
    int found = -1;
    for (int i = first[v]; i >= 0 && found < 0; i = next[i])
      if (c.values[2 * size_t(i)] == a && c.values[2 * size_t(i) + 1] == b) found = i;
    if (found < 0) {
      found = c.n_values();
      c.values.push_back(a), c.values.push_back(b);
      next.push_back(first[v]);
      first[v] = found;
    }
    c.corners[k] = found;
  }
  return c;
}

}  // namespace

Polygons read_ply_polygons(std::istream& in, const std::string& name, const ReadOptions& opts) {
  (void)opts;
  long long size = -1;
  in.seekg(0, std::ios::end);
  if (in) size = static_cast<long long>(in.tellg());
  in.clear();
  in.seekg(0, std::ios::beg);
  in.clear();
  const Header h = read_header(in, name);
  const Element* vertex = nullptr;
  const Element* face = nullptr;
  long long body_min = 0;
  for (const Element& e : h.elements) {
    if (e.name == "vertex" && !vertex) vertex = &e;
    if (e.name == "face" && !face) face = &e;
    const long long m = min_element_bytes(e, h.format);
    if (e.count > (LLONG_MAX / 4) / m) fail(name, e.header_line, "element count " + std::to_string(e.count) + " too large");
    body_min += e.count * m;
  }
  if (!vertex) fail(name, h.lines, "no vertex element in the PLY header");
  if (!face || face->count == 0) fail(name, h.lines, "no faces: the PLY file declares no face element or 0 faces");
  if (vertex->count > INT_MAX || face->count > INT_MAX)
    fail(name, vertex->count > INT_MAX ? vertex->header_line : face->header_line, "more than 2^31 - 1 elements");
  if (size >= 0 && body_min > size)
    fail(name, h.lines,
         "the header declares more elements than the file (" + std::to_string(size) + " bytes) can hold");
  int ix = -1, iy = -1, iz = -1, iface = -1, itex = -1;
  // What each vertex property feeds: 0..2 the position, 3 + k attribute k, -1 nothing (lists).
  std::vector<int> vslot(vertex->props.size(), -1);
  Polygons p;
  for (size_t i = 0; i < vertex->props.size(); ++i) {
    const Property& pr = vertex->props[i];
    for (size_t j = 0; j < i; ++j)
      if (vertex->props[j].name == pr.name)
        fail(name, vertex->header_line, "vertex property '" + pr.name.substr(0, 40) + "' is declared twice");
    int* slot = pr.name == "x" ? &ix : pr.name == "y" ? &iy : pr.name == "z" ? &iz : nullptr;
    if (slot && pr.list) fail(name, vertex->header_line, "vertex property " + pr.name + " is a list");
    if (slot) {
      *slot = static_cast<int>(i);
      vslot[i] = slot == &ix ? 0 : slot == &iy ? 1 : 2;
    } else if (!pr.list) {
      // Kept by name and written back: a header word of printable ASCII.
      if (!std::all_of(pr.name.begin(), pr.name.end(), [](unsigned char ch) { return ch > ' ' && ch < 127; }))
        fail(name, vertex->header_line, "vertex property name is not printable ASCII");
      vslot[i] = 3 + static_cast<int>(p.data.vertex_attributes.size());
      p.data.vertex_attributes.push_back({pr.name, {}, static_cast<PlyType>(pr.type)});
    }
  }
  if (ix < 0 || iy < 0 || iz < 0) fail(name, vertex->header_line, "the vertex element has no x, y and z properties");
  for (size_t i = 0; i < face->props.size(); ++i) {
    if (face->props[i].list && (face->props[i].name == "vertex_indices" || face->props[i].name == "vertex_index"))
      iface = static_cast<int>(i);
    if (face->props[i].list && face->props[i].name == "texcoord") {
      if (is_integer(face->props[i].type)) fail(name, face->header_line, "face texcoord values are not floating point");
      itex = static_cast<int>(i);
    }
  }
  if (iface < 0) fail(name, face->header_line, "the face element has no vertex_indices list");
  if (!is_integer(face->props[iface].type)) fail(name, face->header_line, "face vertex indices are not integers");

  const size_t cap = size >= 0 ? SIZE_MAX : size_t{1} << 20;
  p.points.reserve(std::min(static_cast<size_t>(vertex->count), cap));
  p.face_offsets.reserve(std::min(static_cast<size_t>(face->count) + 1, cap));
  for (auto& a : p.data.vertex_attributes) a.values.reserve(std::min(static_cast<size_t>(vertex->count), cap));
  BodyReader body(in, name, h.format, h.lines);
  std::vector<int> indices;
  std::vector<double> tex, corner_tex;  // this face's texcoord list; all corners' pairs
  bool tex_float = itex >= 0 && face->props[itex].type == Type::Float32;
  for (const Element& e : h.elements) {
    const bool is_vertex = &e == vertex;
    for (long long k = 0; k < e.count; ++k) {
      body.begin(e, k);
      std::array<double, 3> xyz{0, 0, 0};
      indices.clear();
      tex.clear();
      int line = body.line();
      for (size_t i = 0; i < e.props.size(); ++i) {
        const Property& pr = e.props[i];
        if (!pr.list) {
          const double x = body.value(pr.type);
          if (!is_vertex) continue;
          const int slot = vslot[i];
          if (slot >= 0 && slot < 3) {
            if (!std::isfinite(x) || std::abs(x) > kMaxCoordinate)
              body.where_fail("vertex coordinate " + std::to_string(x) + " is not finite or above " +
                              std::to_string(kMaxCoordinate) + " in magnitude");
            xyz[slot] = x;
          } else if (slot >= 3) {
            // A float property holds a float: as the binary reader sees it (positions keep the text's double).
            p.data.vertex_attributes[slot - 3].values.push_back(pr.type == Type::Float32 ? double(float(x)) : x);
          }
          continue;
        }
        const double n = body.value(pr.count_type);
        if (n < 0 || n > 1e6) body.where_fail("list length " + std::to_string(n) + " is not in 0..10^6");
        if (&e == face && static_cast<int>(i) == itex) {
          for (long long j = 0; j < static_cast<long long>(n); ++j) {
            const double v = body.value(pr.type);
            if (!std::isfinite(v)) body.where_fail("face texcoord value is not finite");
            tex.push_back(pr.type == Type::Float32 ? double(float(v)) : v);
          }
          continue;
        }
        const bool keep = &e == face && static_cast<int>(i) == iface;
        if (keep && n < 3) body.where_fail("face needs at least 3 vertices, got " + std::to_string(static_cast<long long>(n)));
        for (long long j = 0; j < static_cast<long long>(n); ++j) {
          const double v = body.value(pr.type);
          if (!keep) continue;
          if (v < 0 || v >= static_cast<double>(vertex->count))
            body.where_fail("face vertex index " + std::to_string(static_cast<long long>(v)) +
                            " is out of range (0-based, " + std::to_string(vertex->count) + " vertices)");
          indices.push_back(static_cast<int>(v));
        }
      }
      body.end();
      if (&e == vertex) p.points.push_back(xyz);
      if (&e == face) {
        if (itex >= 0 && tex.size() != 2 * indices.size())
          body.where_fail("face texcoord list has " + std::to_string(tex.size()) + " values for " +
                          std::to_string(indices.size()) + " corners (2 a corner)");
        p.add_face(indices.data(), static_cast<int>(indices.size()));
        p.lines.faces.push_back(line);
        corner_tex.insert(corner_tex.end(), tex.begin(), tex.end());
      }
    }
  }
  if (itex >= 0) p.data.fvar.push_back(weld_corner_values(p, corner_tex, tex_float));
  if (body.ascii_has_more()) fail(name, body.line(), "data after the last element declared in the header");
  if (body.binary_has_more()) fail(name, 0, "bytes after the last element declared in the header");
  return p;
}

}  // namespace subdiv
