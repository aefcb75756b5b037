// mesh_io: format dispatch by extension, checks shared by the readers and writers.
#include "mesh/mesh_io.h"

#include "mesh/atomic_file.h"
#include "mesh/line_reader.h"
#include "mesh/mesh_format.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>

namespace subdiv {
namespace {

std::string lower_ext(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext;
}

}  // namespace

void check_tag_indices(const Polygons& p, const std::string& name) {
  const long long nv = static_cast<long long>(p.points.size()), nf = static_cast<long long>(p.n_faces());
  auto line = [](const std::vector<int>& lines, size_t i) { return i < lines.size() ? lines[i] : 0; };
  for (size_t i = 0; i < p.creases.size(); ++i) {
    auto [e, s] = p.creases[i];
    for (int v : e)
      if (v < 0 || v >= nv)
        throw mesh_error(
            name, line(p.lines.creases, i),
            "crease vertex " + std::to_string(v) + " (0-based) is out of range (" + std::to_string(nv) + " vertices)");
    if (e[0] == e[1])
      throw mesh_error(name, line(p.lines.creases, i), "crease joins vertex " + std::to_string(e[0]) + " to itself");
  }
  for (size_t i = 0; i < p.corners.size(); ++i)
    if (p.corners[i].first < 0 || p.corners[i].first >= nv)
      throw mesh_error(name, line(p.lines.corners, i),
                       "corner vertex " + std::to_string(p.corners[i].first) + " (0-based) is out of range (" +
                           std::to_string(nv) + " vertices)");
  for (size_t i = 0; i < p.holes.size(); ++i)
    if (p.holes[i] < 0 || p.holes[i] >= nf)
      throw mesh_error(
          name, line(p.lines.holes, i),
          "hole face " + std::to_string(p.holes[i]) + " (0-based) is out of range (" + std::to_string(nf) + " faces)");
}

void check_mesh_data(const Polygons& p, const std::string& name) {
  for (const auto& c : p.data.fvar) {
    if (c.dim < 1 || c.dim > 4 || c.values.size() % size_t(c.dim))
      throw MeshError(name + ": face-varying channel '" + c.name + "' has dimension " + std::to_string(c.dim) +
                      " and " + std::to_string(c.values.size()) + " numbers");
    if (c.corners.size() != p.face_vertices.size())
      throw MeshError(name + ": face-varying channel '" + c.name + "' has " + std::to_string(c.corners.size()) +
                      " corner indices for " + std::to_string(p.face_vertices.size()) + " face corners");
    const int nv = c.n_values();
    for (size_t k = 0; k < c.corners.size(); ++k)
      if (c.corners[k] < 0 || c.corners[k] >= nv) {
        size_t f = std::upper_bound(p.face_offsets.begin(), p.face_offsets.end(), int(k)) - p.face_offsets.begin() - 1;
        throw mesh_error(name, p.face_line(f),
                         "face-varying '" + c.name + "' index " + std::to_string(c.corners[k]) + " is out of range (" +
                             std::to_string(nv) + " values)");
      }
    for (double x : c.values)
      if (!std::isfinite(x)) throw MeshError(name + ": face-varying channel '" + c.name + "' has a non-finite value");
  }
  for (size_t i = 0; i < p.data.vertex_attributes.size(); ++i) {
    const auto& a = p.data.vertex_attributes[i];
    if (a.values.size() != p.points.size())
      throw MeshError(name + ": vertex attribute '" + a.name + "' has " + std::to_string(a.values.size()) +
                      " values for " + std::to_string(p.points.size()) + " vertices");
    for (size_t j = 0; j < i; ++j)
      if (p.data.vertex_attributes[j].name == a.name)
        throw MeshError(name + ": vertex attribute '" + a.name + "' is given twice");
  }
}

void write_number(std::ostream& out, double x) {
  char buf[32];
  auto res = std::to_chars(buf, buf + sizeof buf, x);
  out.write(buf, res.ptr - buf);
}

void check_writable(const Polygons& p, const std::string& name) {
  if (p.face_offsets.empty() || p.face_offsets.back() != static_cast<int>(p.face_vertices.size()))
    throw MeshError(name + ": inconsistent face offsets");
  const int nv = static_cast<int>(p.points.size());
  for (size_t f = 0; f < p.n_faces(); ++f) {
    if (p.face_size(f) < 3) throw MeshError(name + ": face " + std::to_string(f) + " has fewer than 3 vertices");
    for (int k = p.face_offsets[f]; k < p.face_offsets[f + 1]; ++k)
      if (p.face_vertices[k] < 0 || p.face_vertices[k] >= nv)
        throw MeshError(name + ": face " + std::to_string(f) + " uses vertex " + std::to_string(p.face_vertices[k]) +
                        " of " + std::to_string(nv));
  }
  for (size_t v = 0; v < p.points.size(); ++v)
    for (double x : p.points[v])
      if (!std::isfinite(x)) throw MeshError(name + ": vertex " + std::to_string(v) + " has a non-finite coordinate");
  check_tag_indices(p, name);
  check_mesh_data(p, name);
}

Polygons read_polygons(const std::string& path, const ReadOptions& opts) {
  std::string ext = lower_ext(path);
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw MeshError(path + ": is a directory, not a mesh file");
  if (ext != ".obj" && ext != ".off" && ext != ".ply")
    throw MeshError(path + ": unknown mesh format '" + ext + "' (expected .obj, .off or .ply)");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw MeshError(path + ": cannot open: " + std::strerror(errno));
  if (ext == ".ply") return read_ply_polygons(in, path, opts);
  return ext == ".obj" ? read_obj_polygons(in, path, opts) : read_off_polygons(in, path, opts);
}

Mesh read_mesh(const std::string& path, const ReadOptions& opts) {
  const Polygons p = read_polygons(path, opts);
  // The extent of the vertices the faces use (isolated vertices do not make a surface).
  std::vector<char> used(p.points.size(), 0);
  for (int v : p.face_vertices) used[v] = 1;
  double lo[3] = {HUGE_VAL, HUGE_VAL, HUGE_VAL}, hi[3] = {-HUGE_VAL, -HUGE_VAL, -HUGE_VAL};
  for (size_t v = 0; v < p.points.size(); ++v)
    if (used[v])
      for (int c = 0; c < 3; ++c) lo[c] = std::min(lo[c], p.points[v][c]), hi[c] = std::max(hi[c], p.points[v][c]);
  const double extent = std::max({hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]});
  char buf[128];
  if (extent == 0) {
    std::snprintf(buf, sizeof buf, "(%.17g, %.17g, %.17g)", lo[0], lo[1], lo[2]);
    throw MeshError(path + ": all vertices of the faces are at one point " + buf + ": there is no surface");
  }
  if (extent < kMinExtent) {
    std::snprintf(buf, sizeof buf, "%g", extent);
    throw MeshError(path + ": the mesh is " + buf + " across, less than 1e-100 (its curvature would overflow)");
  }
  return build_mesh(p, path, opts);
}

void write_polygons(const Polygons& p, const std::string& path, const WriteOptions& opts) {
  std::string ext = lower_ext(path);
  if (ext != ".obj" && ext != ".off" && ext != ".ply")
    throw MeshError(path + ": unknown output format '" + ext + "' (expected .obj, .off or .ply)");
  check_writable(p, path);
  const bool binary = ext == ".ply" && opts.binary;
  AtomicFile file(path, binary);
  if (ext == ".obj")
    write_obj(p, file.stream());
  else if (ext == ".off")
    write_off(p, file.stream(), opts);
  else
    write_ply(p, file.stream(), opts, path);
  file.commit();
}

bool ply_holds_uv(const FaceVarying& c) {
  if (c.name != "uv" || (c.dim != 2 && c.dim != 3)) return false;
  if (c.dim == 3)
    for (size_t i = 2; i < c.values.size(); i += 3)
      if (c.values[i] != 0.0) return false;
  return true;
}

std::string data_not_written(const MeshData& data, const std::string& path) {
  const std::string ext = lower_ext(path);
  std::vector<std::string> parts;
  for (const auto& c : data.fvar) {
    const bool kept = (ext == ".obj" && ((c.name == "uv" && c.dim <= 3) || (c.name == "normal" && c.dim == 3))) ||
                      (ext == ".ply" && ply_holds_uv(c));
    if (!kept) parts.push_back("face-varying '" + c.name + "' (" + std::to_string(c.dim) + " components)");
  }
  if (ext != ".ply" && !data.vertex_attributes.empty())
    parts.push_back(std::to_string(data.vertex_attributes.size()) + " vertex attributes");
  if (parts.empty()) return "";
  std::string list;
  for (size_t i = 0; i < parts.size(); ++i) list += (i ? ", " : "") + parts[i];
  return path + ": " + ext + " cannot hold " + list + ": not written";
}

void write_mesh(const Mesh& mesh, const std::string& path, const WriteOptions& opts) {
  write_polygons(to_polygons(mesh), path, opts);
}

}  // namespace subdiv
