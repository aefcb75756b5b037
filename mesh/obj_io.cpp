// OBJ reading and writing, with OpenSubdiv's `t` tag lines (the dialect of its regression
// shapes, regression/common/shape_utils.cpp): `t name nInts/nFloats/nStrings ints floats strings`.
#include "mesh/line_reader.h"
#include "mesh/mesh_format.h"

#include <charconv>
#include <cmath>
#include <algorithm>
#include <iostream>
#include <set>

namespace subdiv {
namespace {

void default_warn(const std::string& s) { std::cerr << "warning: " << s << "\n"; }

// One index of an `f` token (position, texture or normal), as a 0-based index. Negative
// indices count back from the last element of its kind defined so far (-1 = last).
int obj_index(const LineReader& r, std::string_view tok, std::string_view a, size_t n_defined, const char* what,
              const char* element) {
  if (a.empty()) r.fail(std::string("face vertex '") + std::string(tok) + "' has no " + what + " index");
  long long i = r.to_int(a, what);
  if (i == 0) r.fail(std::string(what) + " 0 (OBJ indices start at 1)");
  if (i < 0) {
    long long k = static_cast<long long>(n_defined) + i;
    if (k < 0)
      r.fail(std::string(what) + " " + std::to_string(i) + " refers before the first " + element + " (" +
             std::to_string(n_defined) + " defined so far)");
    return static_cast<int>(k);
  }
  if (i > (1LL << 31) - 1) r.fail(std::string(what) + " " + std::to_string(i) + " is out of range");
  return static_cast<int>(i - 1);
}

// The parts of an `f` token `a`, `a/b`, `a//c` or `a/b/c`: position, texture (-1 when absent)
// and normal (-1 when absent) indices.
struct Corner {
  int v = -1, vt = -1, vn = -1;
};
Corner face_corner(const LineReader& r, std::string_view tok, size_t nv, size_t nvt, size_t nvn) {
  Corner c;
  const size_t s1 = tok.find('/');
  c.v = obj_index(r, tok, tok.substr(0, s1), nv, "face vertex index", "vertex");
  if (s1 == std::string_view::npos) return c;
  const size_t s2 = tok.find('/', s1 + 1);
  const std::string_view t = tok.substr(s1 + 1, s2 == std::string_view::npos ? std::string_view::npos : s2 - s1 - 1);
  if (!t.empty()) c.vt = obj_index(r, tok, t, nvt, "texture coordinate index", "texture coordinate");
  if (s2 == std::string_view::npos) {
    if (t.empty()) r.fail("face vertex '" + std::string(tok) + "' has an empty texture coordinate index");
    return c;
  }
  const std::string_view n = tok.substr(s2 + 1);
  if (n.find('/') != std::string_view::npos) r.fail("face vertex '" + std::string(tok) + "' has more than 3 indices");
  c.vn = obj_index(r, tok, n, nvn, "normal index", "normal");
  return c;
}

struct TagArgs {
  std::vector<long long> ints;
  std::vector<double> floats;
  std::vector<std::string_view> strings;
};

TagArgs parse_tag_args(const LineReader& r, const std::vector<std::string_view>& t) {
  if (t.size() < 3) r.fail("tag '" + std::string(t[1]) + "' has no nInts/nFloats/nStrings counts");
  std::string_view c = t[2];
  size_t s1 = c.find('/'), s2 = s1 == std::string_view::npos ? s1 : c.find('/', s1 + 1);
  if (s2 == std::string_view::npos)
    r.fail("tag counts '" + std::string(c) + "' are not of the form nInts/nFloats/nStrings");
  long long ni = r.to_int(c.substr(0, s1), "tag int count");
  long long nf = r.to_int(c.substr(s1 + 1, s2 - s1 - 1), "tag float count");
  long long ns = r.to_int(c.substr(s2 + 1), "tag string count");
  if (ni < 0 || nf < 0 || ns < 0) r.fail("negative tag counts '" + std::string(c) + "'");
  long long have = static_cast<long long>(t.size()) - 3;
  if (have != ni + nf + ns)
    r.fail("tag '" + std::string(t[1]) + "' declares " + std::to_string(ni + nf + ns) + " arguments (" +
           std::string(c) + ") but has " + std::to_string(have));
  TagArgs a;
  size_t k = 3;
  for (long long i = 0; i < ni; ++i) a.ints.push_back(r.to_int(t[k++], "tag int"));
  for (long long i = 0; i < nf; ++i) a.floats.push_back(r.to_double(t[k++], "tag float"));
  for (long long i = 0; i < ns; ++i) a.strings.push_back(t[k++]);
  return a;
}

double sharpness_arg(const LineReader& r, const TagArgs& a, size_t i, size_t n_items, const char* tag) {
  if (a.floats.size() != 1 && a.floats.size() != n_items)
    r.fail(std::string("tag '") + tag + "' needs one sharpness for all or one per element, got " +
           std::to_string(a.floats.size()) + " for " + std::to_string(n_items));
  double s = a.floats.size() == 1 ? a.floats[0] : a.floats[i];
  if (s < 0) r.fail(std::string("tag '") + tag + "' has negative sharpness " + std::to_string(s));
  return s;
}

void parse_tag(const LineReader& r, const std::vector<std::string_view>& t, Polygons& p,
               const std::function<void(const std::string&)>& warn, std::set<std::string>& warned) {
  if (t.size() < 2) r.fail("tag line 't' without a tag name");
  std::string name(t[1]);
  auto warn_once = [&](const std::string& msg) {
    if (warned.insert(name).second) warn(r.name() + ":" + std::to_string(r.line()) + ": " + msg);
  };
  if (name == "vertexedit" || name == "edgeedit" || name == "faceedit") {
    warn_once("hierarchical edit tag '" + name + "' is ignored (not supported by OpenSubdiv Far)");
    return;
  }
  TagArgs a = parse_tag_args(r, t);
  if (name == "crease") {
    if (a.ints.size() % 2) r.fail("tag 'crease' needs pairs of vertex indices, got " + std::to_string(a.ints.size()));
    size_t n = a.ints.size() / 2;
    for (size_t i = 0; i < n; ++i) {
      long long u = a.ints[2 * i], v = a.ints[2 * i + 1];
      if (u < 0 || v < 0 || u > INT32_MAX || v > INT32_MAX)
        r.fail("crease vertex index out of range (" + std::to_string(u) + ", " + std::to_string(v) + ")");
      p.creases.push_back({{static_cast<int>(u), static_cast<int>(v)}, sharpness_arg(r, a, i, n, "crease")});
      p.lines.creases.push_back(r.line());
    }
  } else if (name == "corner") {
    for (size_t i = 0; i < a.ints.size(); ++i) {
      if (a.ints[i] < 0 || a.ints[i] > INT32_MAX)
        r.fail("corner vertex index " + std::to_string(a.ints[i]) + " is out of range");
      p.corners.push_back({static_cast<int>(a.ints[i]), sharpness_arg(r, a, i, a.ints.size(), "corner")});
      p.lines.corners.push_back(r.line());
    }
  } else if (name == "hole") {
    for (long long f : a.ints) {
      if (f < 0 || f > INT32_MAX) r.fail("hole face index " + std::to_string(f) + " is out of range");
      p.holes.push_back(static_cast<int>(f));
      p.lines.holes.push_back(r.line());
    }
  } else if (name == "interpolateboundary") {
    if (a.ints.size() != 1 || a.ints[0] < 0 || a.ints[0] > 2)
      r.fail("tag 'interpolateboundary' needs one int: 0 none, 1 edge-and-corner, 2 edge-only");
    p.boundary = static_cast<BoundaryInterpolation>(a.ints[0]);
    p.boundary_tag_given = true;
  } else if (name == "creasemethod") {
    if (a.strings.size() != 1 || (a.strings[0] != "normal" && a.strings[0] != "chaikin"))
      r.fail("tag 'creasemethod' needs one string: normal or chaikin");
    p.crease_method = a.strings[0] == "chaikin" ? CreaseMethod::Chaikin : CreaseMethod::Uniform;
  } else if (name == "smoothtriangles") {
    if (a.strings.size() > 1 || (a.strings.size() == 1 && a.strings[0] != "catmark" && a.strings[0] != "smooth"))
      r.fail("tag 'smoothtriangles' takes one string: catmark or smooth");
    // OpenSubdiv's harness: the tag alone (no string) means smooth triangles.
    p.triangle_subdivision =
        a.strings.empty() || a.strings[0] == "smooth" ? TriangleSubdivision::Smooth : TriangleSubdivision::Catmark;
  } else if (name == "facevaryinginterpolateboundary") {
    if (a.ints.size() != 1 || a.ints[0] < 0 || a.ints[0] > 5)
      r.fail("tag 'facevaryinginterpolateboundary' needs one int 0..5: none, corners-only, corners-plus1, "
             "corners-plus2, boundaries, all");
    p.fvar_interpolation = static_cast<FVarInterpolation>(a.ints[0]);
    p.fvar_interpolation_given = true;
  } else if (name == "facevaryingpropagatecorners") {
    warn_once("tag '" + name + "' is ignored (OpenSubdiv Far does not support it)");
  } else {
    warn_once("unknown tag '" + name + "' is ignored");
  }
}

}  // namespace

namespace {

// Texture coordinates and normals as the file defines them, and the faces' indices into them.
struct ObjExtras {
  std::vector<double> vt;        // 3 per `vt` line (missing components 0)
  int vt_dim = 0;                // most components of a `vt` line
  std::vector<double> vn;        // 3 per `vn` line
  std::vector<int> vt_corner, vn_corner;  // per face corner, when the faces have them

  void add_vt(const LineReader& r, const std::vector<std::string_view>& t) {
    if (t.size() < 2 || t.size() > 4) r.fail("texture coordinate needs 1 to 3 values, got " + std::to_string(t.size() - 1));
    for (size_t i = 1; i < 4; ++i) vt.push_back(i < t.size() ? r.to_double(t[i], "texture coordinate") : 0.0);
    vt_dim = std::max(vt_dim, static_cast<int>(t.size()) - 1);
  }
  void add_vn(const LineReader& r, const std::vector<std::string_view>& t) {
    if (t.size() != 4) r.fail("normal needs 3 values, got " + std::to_string(t.size() - 1));
    for (size_t i = 1; i < 4; ++i) vn.push_back(r.to_double(t[i], "normal component"));
  }
  // A face has texture coordinates (normals) at every corner or at none (else an error). Faces
  // that disagree with each other drop the channel with a warning: a channel covers all faces.
  int vt_line = 0, vn_line = 0;          // a face with them
  int no_vt_line = 0, no_vn_line = 0;    // a face without them
  void check_face(const LineReader& r, const std::vector<Corner>& face) {
    const bool has_vt = face[0].vt >= 0, has_vn = face[0].vn >= 0;
    for (const Corner& c : face)
      if ((c.vt >= 0) != has_vt || (c.vn >= 0) != has_vn)
        r.fail(std::string("face mixes corners with and without ") +
               ((c.vt >= 0) != has_vt ? "texture coordinates" : "normals"));
    (has_vt ? vt_line : no_vt_line) = r.line();
    (has_vn ? vn_line : no_vn_line) = r.line();
    // Indices are kept only while every face so far has them (else the channel is dropped).
    if (has_vt && !no_vt_line)
      for (const Corner& c : face) vt_corner.push_back(c.vt);
    if (has_vn && !no_vn_line)
      for (const Corner& c : face) vn_corner.push_back(c.vn);
  }
  // Whether the channel is kept (every face has it); warns when some faces do and some do not.
  static bool keep(int with, int without, const char* what, const std::string& name,
                   const std::function<void(const std::string&)>& warn) {
    if (with && without)
      warn(name + ":" + std::to_string(std::max(with, without)) + ": some faces have " + what + " (line " +
           std::to_string(with) + ") and some do not (line " + std::to_string(without) + "): " + what + " dropped");
    return with && !without;
  }
};

// The channel of `indices` into `values` (3 numbers each, `dim` kept), indices checked against
// the count (positive ones can only be checked at the end of the file).
FaceVarying make_channel(const std::string& channel, const std::vector<double>& values, int dim,
                         const std::vector<int>& indices, const Polygons& p, const std::string& name, const char* what) {
  FaceVarying c;
  c.name = channel;
  c.dim = dim;
  const size_t n = values.size() / 3;
  c.values.reserve(n * size_t(dim));
  for (size_t i = 0; i < n; ++i)
    for (int d = 0; d < dim; ++d) c.values.push_back(values[3 * i + size_t(d)]);
  for (size_t f = 0; f < p.n_faces(); ++f)
    for (int k = p.face_offsets[f]; k < p.face_offsets[f + 1]; ++k)
      if (indices[k] >= static_cast<int>(n))
        throw mesh_error(name, p.lines.faces[f],
                         std::string(what) + " " + std::to_string(indices[k] + 1) + " is out of range (" +
                             std::to_string(n) + " defined)");
  c.corners = indices;
  return c;
}

}  // namespace

Polygons read_obj_polygons(std::istream& in, const std::string& name, const ReadOptions& opts) {
  auto warn = opts.warn ? opts.warn : default_warn;
  Polygons p;
  LineReader r(in, name);
  std::vector<std::string_view> t;
  std::vector<int> face;
  std::vector<Corner> corners;
  std::set<std::string> warned;
  ObjExtras x;
  while (r.next(t)) {
    if (t.empty()) continue;
    std::string_view key = t[0];
    if (key == "v") {
      if (t.size() < 4) r.fail("vertex needs 3 coordinates, got " + std::to_string(t.size() - 1));
      // A 4th value is the rational weight w, 3 more are a colour (common extension): ignored.
      p.points.push_back({r.to_coordinate(t[1]), r.to_coordinate(t[2]), r.to_coordinate(t[3])});
    } else if (key == "f") {
      if (t.size() < 4) r.fail("face needs at least 3 vertices, got " + std::to_string(t.size() - 1));
      face.clear();
      corners.clear();
      for (size_t i = 1; i < t.size(); ++i) {
        corners.push_back(face_corner(r, t[i], p.points.size(), x.vt.size() / 3, x.vn.size() / 3));
        face.push_back(corners.back().v);
      }
      x.check_face(r, corners);
      p.add_face(face.data(), static_cast<int>(face.size()));
      p.lines.faces.push_back(r.line());
    } else if (key == "t") {
      parse_tag(r, t, p, warn, warned);
    } else if (key == "vt") {
      x.add_vt(r, t);
    } else if (key == "vn") {
      x.add_vn(r, t);
    } else if (key == "vp" || key == "g" || key == "o" || key == "s" || key == "usemtl" ||
               key == "mtllib" || key == "usemap" || key == "maplib") {
      // parameter-space vertices, groups, smoothing groups, materials: not used here
    } else if (key == "l" || key == "p" || key == "curv" || key == "surf" || key == "cstype") {
      std::string k(key);
      if (warned.insert(k).second)
        warn(name + ":" + std::to_string(r.line()) + ": OBJ element '" + k + "' is ignored (only polygons are read)");
    } else {
      std::string k(key);
      if (warned.insert(k).second)
        warn(name + ":" + std::to_string(r.line()) + ": unknown OBJ keyword '" + k + "' is ignored");
    }
  }
  if (!r.saw_any_byte()) throw mesh_error(name, 0, "empty file");
  if (p.n_faces() == 0) throw mesh_error(name, r.line(), "no faces in the file");
  // Positive indices may only be checked once every vertex has been read.
  const int nv = static_cast<int>(p.points.size());
  for (size_t f = 0; f < p.n_faces(); ++f)
    for (int k = p.face_offsets[f]; k < p.face_offsets[f + 1]; ++k)
      if (p.face_vertices[k] >= nv)
        throw mesh_error(name, p.lines.faces[f],
                         "face vertex index " + std::to_string(p.face_vertices[k] + 1) + " is out of range (" +
                             std::to_string(nv) + " vertices)");
  if (ObjExtras::keep(x.vt_line, x.no_vt_line, "texture coordinates", name, warn))
    p.data.fvar.push_back(make_channel("uv", x.vt, std::max(x.vt_dim, 1), x.vt_corner, p, name, "texture coordinate index"));
  if (ObjExtras::keep(x.vn_line, x.no_vn_line, "normals", name, warn))
    p.data.fvar.push_back(make_channel("normal", x.vn, 3, x.vn_corner, p, name, "normal index"));
  check_tag_indices(p, name);
  return p;
}

void write_obj(const Polygons& p, std::ostream& out) {
  out << "# written by subdiv\n";
  for (const auto& q : p.points) {
    out << "v ", write_number(out, q[0]), out << ' ', write_number(out, q[1]), out << ' ', write_number(out, q[2]);
    out << '\n';
  }
  // OBJ holds two face-varying channels: texture coordinates (vt) and normals (vn).
  const FaceVarying* uv = p.data.channel("uv");
  const FaceVarying* nrm = p.data.channel("normal");
  if (nrm && nrm->dim != 3) nrm = nullptr;
  if (uv && uv->dim > 3) uv = nullptr;
  auto write_values = [&](const FaceVarying* c, const char* key) {
    if (!c) return;
    for (int i = 0, n = c->n_values(); i < n; ++i) {
      out << key;
      for (int d = 0; d < c->dim; ++d) out << ' ', write_number(out, c->values[size_t(i) * c->dim + d]);
      out << '\n';
    }
  };
  write_values(uv, "vt");
  write_values(nrm, "vn");
  for (size_t f = 0; f < p.n_faces(); ++f) {
    out << 'f';
    for (int k = p.face_offsets[f]; k < p.face_offsets[f + 1]; ++k) {
      out << ' ' << p.face_vertices[k] + 1;
      if (uv) out << '/' << uv->corners[k] + 1;
      if (nrm) out << (uv ? "/" : "//") << nrm->corners[k] + 1;
    }
    out << '\n';
  }
  for (const auto& [e, s] : p.creases)
    out << "t crease 2/1/0 " << e[0] << ' ' << e[1] << ' ', write_number(out, s), out << '\n';
  for (const auto& [v, s] : p.corners) out << "t corner 1/1/0 " << v << ' ', write_number(out, s), out << '\n';
  if (!p.holes.empty()) {
    out << "t hole " << p.holes.size() << "/0/0";
    for (int f : p.holes) out << ' ' << f;
    out << '\n';
  }
  if (p.boundary_tag_given || p.boundary != BoundaryInterpolation::EdgeOnly)
    out << "t interpolateboundary 1/0/0 " << static_cast<int>(p.boundary) << '\n';
  if (p.crease_method == CreaseMethod::Chaikin) out << "t creasemethod 0/0/1 chaikin\n";
  if (p.triangle_subdivision == TriangleSubdivision::Smooth) out << "t smoothtriangles 0/0/1 smooth\n";
  if (p.fvar_interpolation_given)
    out << "t facevaryinginterpolateboundary 1/0/0 " << static_cast<int>(p.fvar_interpolation) << '\n';
}

}  // namespace subdiv
