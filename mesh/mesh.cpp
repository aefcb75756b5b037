#include "mesh/mesh.h"

namespace subdiv {

void Mesh::sync_tags() {
  edge_sharpness.resize(poly.n_edges(), 0.0);
  vertex_sharpness.resize(poly.n_vertices(), 0.0);
  face_hole.resize(poly.n_faces(), 0);
}

bool Mesh::has_tags() const {
  for (double s : edge_sharpness)
    if (s > 0) return true;
  for (double s : vertex_sharpness)
    if (s > 0) return true;
  for (char h : face_hole)
    if (h) return true;
  return boundary != BoundaryInterpolation::EdgeOnly || crease_method != CreaseMethod::Uniform ||
         triangle_subdivision != TriangleSubdivision::Catmark;
}

void Polygons::add_face(std::initializer_list<int> vs) {
  face_vertices.insert(face_vertices.end(), vs.begin(), vs.end());
  face_offsets.push_back(static_cast<int>(face_vertices.size()));
}

void Polygons::add_face(const int* vs, int n) {
  face_vertices.insert(face_vertices.end(), vs, vs + n);
  face_offsets.push_back(static_cast<int>(face_vertices.size()));
}

Polygons to_polygons(const Mesh& mesh) {
  Polygons out;
  const PolyMesh& m = mesh.poly;
  out.points.reserve(m.n_vertices());
  for (auto v : m.vertices()) {
    const Vec3& p = m.point(v);
    out.points.push_back({p[0], p[1], p[2]});
  }
  out.face_offsets.reserve(m.n_faces() + 1);
  for (auto f : m.faces()) {
    for (auto v : m.fv_ccw_range(f)) out.face_vertices.push_back(v.idx());
    out.face_offsets.push_back(static_cast<int>(out.face_vertices.size()));
  }
  for (auto e : m.edges()) {
    double s = e.idx() < static_cast<int>(mesh.edge_sharpness.size()) ? mesh.edge_sharpness[e.idx()] : 0.0;
    if (s > 0) {
      auto h = m.halfedge_handle(e, 0);
      out.creases.push_back({{m.from_vertex_handle(h).idx(), m.to_vertex_handle(h).idx()}, s});
    }
  }
  for (size_t v = 0; v < mesh.vertex_sharpness.size(); ++v)
    if (mesh.vertex_sharpness[v] > 0) out.corners.push_back({static_cast<int>(v), mesh.vertex_sharpness[v]});
  for (size_t f = 0; f < mesh.face_hole.size(); ++f)
    if (mesh.face_hole[f]) out.holes.push_back(static_cast<int>(f));
  out.boundary = mesh.boundary;
  out.crease_method = mesh.crease_method;
  out.triangle_subdivision = mesh.triangle_subdivision;
  out.boundary_tag_given = mesh.boundary != BoundaryInterpolation::EdgeOnly;
  out.data = mesh.data;  // corners are in the same face order as face_vertices above
  out.fvar_interpolation = mesh.fvar_interpolation;
  out.fvar_interpolation_given = mesh.fvar_interpolation_given;
  return out;
}

}  // namespace subdiv
