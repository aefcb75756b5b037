// build_mesh: validate a polygon list and build the OpenMesh half-edge mesh with its tags.
#include "mesh/line_reader.h"
#include "mesh/mesh_format.h"
#include "mesh/mesh_io.h"
#include "mesh/polygon_manifold.h"

#include <OpenMesh/Core/System/omstream.hh>

#include <cstdint>
#include <iostream>
#include <numeric>
#include <unordered_map>

namespace subdiv {

namespace {

// Face-varying channels and vertex attributes of `polys` onto `mesh` (built from `p`: polys or
// its manifold repair). Corners follow the Mesh's fv_ccw_range order (a face's first corner is
// found by its vertex, should OpenMesh start a face elsewhere).
void carry_data(const Polygons& polys, const Polygons& p, const ManifoldRepair& origin, Mesh& mesh,
                const std::string& name, const ReadOptions& opts) {
  check_mesh_data(polys, name);
  if (polys.data.empty()) return;
  const PolyMesh& m = mesh.poly;
  mesh.data.vertex_attributes = polys.data.vertex_attributes;
  for (auto& a : mesh.data.vertex_attributes) {
    std::vector<double> v(m.n_vertices());
    for (size_t i = 0; i < v.size(); ++i) v[i] = a.values[origin.vertex_origin[i]];
    a.values = std::move(v);
  }
  if (polys.data.fvar.empty()) return;
  // A repair that split or dropped faces loses the corner correspondence.
  bool same_faces = p.n_faces() == polys.n_faces() && p.face_vertices.size() == polys.face_vertices.size();
  for (size_t f = 0; same_faces && f < p.n_faces(); ++f) same_faces = origin.face_origin[f] == static_cast<int>(f);
  if (!same_faces) {
    auto warn = opts.warn ? opts.warn : [](const std::string& s) { std::cerr << "warning: " << s << "\n"; };
    warn(name + ": the non-manifold repair split or removed faces: face-varying data (texture coordinates, normals) dropped");
    return;
  }
  // Rotation of each face between the Polygons corner order and fv_ccw_range.
  std::vector<int> order;
  order.reserve(p.face_vertices.size());
  for (auto f : m.faces()) {
    const int b = p.face_offsets[f.idx()], n = p.face_size(f.idx());
    const int first = m.fv_ccw_range(f).begin()->idx();
    int r = 0;
    while (r < n && p.face_vertices[b + r] != first) ++r;
    if (r == n) r = 0;
    for (int i = 0; i < n; ++i) order.push_back(b + (r + i) % n);
  }
  mesh.data.fvar = polys.data.fvar;
  for (auto& c : mesh.data.fvar) {
    std::vector<int> corners(order.size());
    for (size_t k = 0; k < order.size(); ++k) corners[k] = c.corners[order[k]];
    c.corners = std::move(corners);
  }
}

}  // namespace

Mesh build_mesh(const Polygons& polys, const std::string& name, const ReadOptions& opts) {
  check_tag_indices(polys, name);
  for (size_t f = 0; f < polys.n_faces(); ++f)
    if (polys.face_size(f) < 3)
      throw mesh_error(name, polys.face_line(f),
                       "face needs at least 3 vertices, got " + std::to_string(polys.face_size(f)));
  const Polygons* src = &polys;
  Polygons repaired;
  ManifoldRepair origin;
  if (auto problem = find_manifold_problem(polys)) {
    if (!opts.split_nonmanifold) throw mesh_error(name, polys.face_line(problem->face), problem->message());
    auto warn = opts.warn ? opts.warn : [](const std::string& s) { std::cerr << "warning: " << s << "\n"; };
    repaired = polys;
    origin = make_manifold(repaired, name, warn);
    src = &repaired;
  }
  const Polygons& p = *src;
  if (origin.vertex_origin.empty()) {
    origin.vertex_origin.resize(p.points.size());
    std::iota(origin.vertex_origin.begin(), origin.vertex_origin.end(), 0);
    origin.face_origin.resize(p.n_faces());
    std::iota(origin.face_origin.begin(), origin.face_origin.end(), 0);
  }

  Mesh mesh;
  mesh.source = name;
  PolyMesh& m = mesh.poly;
  m.reserve(p.points.size(), p.face_vertices.size() / 2 + p.points.size(), p.n_faces());
  for (const auto& q : p.points) m.add_vertex(Vec3(q[0], q[1], q[2]));  // handle i = input vertex i
  std::vector<PolyMesh::VertexHandle> fv;
  omerr().disable();  // the checks above name the problem; OpenMesh's own message would be noise
  for (size_t f = 0; f < p.n_faces(); ++f) {
    fv.clear();
    for (int k = p.face_offsets[f]; k < p.face_offsets[f + 1]; ++k)
      fv.push_back(PolyMesh::VertexHandle(p.face_vertices[k]));
    if (!m.add_face(fv).is_valid()) {
      omerr().enable();
      throw mesh_error(name, p.face_line(f), "OpenMesh cannot add this face (complex edge or vertex)");
    }
  }
  omerr().enable();
  mesh.sync_tags();

  // Tags refer to input indices; after a repair an input vertex or face may have copies.
  auto key = [](std::uint64_t a, std::uint64_t b) { return std::min(a, b) << 32 | std::max(a, b); };
  std::unordered_map<std::uint64_t, std::vector<int>> edges_of;  // input vertex pair -> edges
  if (!polys.creases.empty()) {
    edges_of.reserve(m.n_edges());
    for (auto e : m.edges()) {
      auto h = m.halfedge_handle(e, 0);
      edges_of[key(origin.vertex_origin[m.from_vertex_handle(h).idx()],
                   origin.vertex_origin[m.to_vertex_handle(h).idx()])]
          .push_back(e.idx());
    }
  }
  for (size_t i = 0; i < p.creases.size(); ++i) {
    auto [ab, s] = p.creases[i];
    auto it = edges_of.find(key(ab[0], ab[1]));
    if (it == edges_of.end())
      throw mesh_error(name, i < p.lines.creases.size() ? p.lines.creases[i] : 0,
                       "crease edge " + std::to_string(ab[0]) + "-" + std::to_string(ab[1]) +
                           " (0-based vertices) is not an edge of the mesh");
    for (int e : it->second) mesh.edge_sharpness[e] = s;  // a later tag for the same edge wins
  }
  if (!p.corners.empty()) {
    std::vector<double> corner(polys.points.size(), 0.0);
    for (auto [v, s] : p.corners) corner[v] = s;
    for (size_t v = 0; v < m.n_vertices(); ++v) mesh.vertex_sharpness[v] = corner[origin.vertex_origin[v]];
  }
  if (!p.holes.empty()) {
    std::vector<char> hole(polys.n_faces(), 0);
    for (int f : p.holes) hole[f] = 1;
    for (size_t f = 0; f < m.n_faces(); ++f) mesh.face_hole[f] = hole[origin.face_origin[f]];
  }
  mesh.boundary = p.boundary;
  mesh.crease_method = p.crease_method;
  mesh.triangle_subdivision = p.triangle_subdivision;
  mesh.fvar_interpolation = p.fvar_interpolation;
  mesh.fvar_interpolation_given = p.fvar_interpolation_given;
  carry_data(polys, p, origin, mesh, name, opts);
  return mesh;
}

}  // namespace subdiv
