#include "render/core/cage_tags.h"

namespace subdiv::render {

namespace {

glm::vec3 to_vec3(const Vec3& p) { return {float(p[0]), float(p[1]), float(p[2])}; }

void add_segment(LineSet& l, const glm::vec3& a, const glm::vec3& b) {
  const auto i = std::uint32_t(l.positions.size());
  l.positions.push_back(a), l.positions.push_back(b);
  l.segments.push_back(i), l.segments.push_back(i + 1);
}

}  // namespace

CageTagLines cage_tag_lines(const Mesh& mesh, double corner_size) {
  CageTagLines out;
  const PolyMesh& m = mesh.poly;
  for (auto e : m.edges()) {
    const size_t i = size_t(e.idx());
    const double s = i < mesh.edge_sharpness.size() ? mesh.edge_sharpness[i] : 0.0;
    if (!(s > 0)) continue;
    const auto h = m.halfedge_handle(e, 0);
    const glm::vec3 a = to_vec3(m.point(m.from_vertex_handle(h))), b = to_vec3(m.point(m.to_vertex_handle(h)));
    const bool infinite = s >= kInfiniteSharpness;
    add_segment(infinite ? out.infinitely_sharp : out.semi_sharp, a, b);
    ++(infinite ? out.n_infinitely_sharp : out.n_semi_sharp);
  }
  const float h = 0.5f * float(corner_size);
  for (auto v : m.vertices()) {
    const size_t i = size_t(v.idx());
    if (!(i < mesh.vertex_sharpness.size() && mesh.vertex_sharpness[i] > 0)) continue;
    const glm::vec3 p = to_vec3(m.point(v));
    for (int axis = 0; axis < 3; ++axis) {
      glm::vec3 d(0.0f);
      d[axis] = h;
      add_segment(out.corners, p - d, p + d);
    }
    ++out.n_corners;
  }
  return out;
}

}  // namespace subdiv::render
