#include "render/core/surface_pick.h"

#include <algorithm>
#include <cmath>

namespace subdiv::render {

namespace {

// Patches of the tessellation: one per quad, n per n-gon (Bfr's sub-faces); holes none.
size_t count_patches(const Mesh& mesh) {
  size_t n = 0;
  for (auto f : mesh.poly.faces()) {
    if (size_t(f.idx()) < mesh.face_hole.size() && mesh.face_hole[f.idx()]) continue;
    const size_t k = mesh.poly.valence(f);
    n += k == 4 ? 1 : k;
  }
  return n;
}

int auto_samples(const Mesh& mesh) {
  constexpr size_t kMaxTriangles = size_t(1) << 20;
  const size_t patches = std::max<size_t>(1, count_patches(mesh));
  for (int n : {8, 4, 2})
    if (patches * 2 * size_t(n) * size_t(n) <= kMaxTriangles) return n;
  return 1;
}

glm::dvec3 to_glm(const Vec3& p) { return {p[0], p[1], p[2]}; }

// The component of `p - origin` across the unit direction `d`.
glm::dvec3 across(const glm::dvec3& p, const glm::dvec3& origin, const glm::dvec3& d) {
  const glm::dvec3 r = p - origin;
  return r - glm::dot(r, d) * d;
}

}  // namespace

SurfacePicker::SurfacePicker(const Mesh& mesh, int samples_per_edge)
    : eval_(mesh), samples_per_edge_(samples_per_edge > 0 ? samples_per_edge : auto_samples(mesh)) {
  TessellateOptions o;
  o.mode = TessMode::Uniform;
  o.grid = samples_per_edge_;
  o.primitive = TessPrimitive::Triangles;
  o.fields = false;
  o.measure_samples = 0;
  tess_ = tessellate(mesh, eval_, o);
  diagonal_ = std::max(tess_.diagonal, 1e-300);
  if (tess_.n_polygons() == 0) return;
  SurfaceMesh s;
  s.positions.reserve(tess_.polygons.points.size());
  for (const auto& p : tess_.polygons.points) s.positions.emplace_back(float(p[0]), float(p[1]), float(p[2]));
  s.triangles.reserve(tess_.polygons.face_vertices.size());
  for (int i : tess_.polygons.face_vertices) s.triangles.push_back(std::uint32_t(i));
  scene_ = std::make_unique<RayScene>(s);
}

SurfacePicker::~SurfacePicker() = default;

std::optional<SurfacePick> SurfacePicker::pick(const glm::dvec3& origin, const glm::dvec3& direction) const {
  const double len = glm::length(direction);
  if (!scene_ || !(len > 0) || !std::isfinite(len)) return std::nullopt;
  const glm::dvec3 d = direction / len;
  Ray ray;
  ray.origin = glm::vec3(origin), ray.direction = glm::vec3(d);
  RayHit hit;
  scene_->intersect(&ray, 1, &hit, false);
  if (hit.triangle < 0) return std::nullopt;

  // (u, v) in the base face from the hit's barycentrics over the triangle's corners.
  SurfacePick out;
  const size_t t = size_t(hit.triangle), c0 = size_t(tess_.polygons.face_offsets[t]);
  out.face = tess_.polygon_face[t];
  const double b[3] = {1.0 - double(hit.u) - double(hit.v), double(hit.u), double(hit.v)};
  double uc = 0, vc = 0;  // the triangle's centroid: which sub-face square it lies in
  for (int k = 0; k < 3; ++k) {
    out.u += b[k] * tess_.corner_uv[c0 + k][0], out.v += b[k] * tess_.corner_uv[c0 + k][1];
    uc += tess_.corner_uv[c0 + k][0] / 3.0, vc += tess_.corner_uv[c0 + k][1] / 3.0;
  }
  // Gauss-Newton stays in that patch: a quad's unit square, or the n-gon's sub-face, the square
  // [i, i + 0.5] x [j, j + 0.5] of Bfr's layout (limit_eval.h) that holds the triangle.
  const double cell = eval_.face_size(out.face) == 4 ? 1.0 : 0.5;
  const double u0 = std::floor(uc), v0 = std::floor(vc);
  auto clamp_to_patch = [&](double& u, double& v) {
    u = std::clamp(u, u0, u0 + cell), v = std::clamp(v, v0, v0 + cell);
  };
  clamp_to_patch(out.u, out.v);

  LimitPoint p = eval_.evaluate(out.face, out.u, out.v);
  double offset = glm::length(across(to_glm(p.P), origin, d));
  const double tolerance = 1e-12 * diagonal_;
  constexpr int kMaxSteps = 20;
  for (int step = 0; step < kMaxSteps && offset > tolerance && !p.at_ev; ++step) {
    // Minimise |across(P(u, v))|^2: the normal equations of the 2 x 2 least-squares step.
    const glm::dvec3 r = across(to_glm(p.P), origin, d);
    const glm::dvec3 a = across(to_glm(p.Du), glm::dvec3(0.0), d), c = across(to_glm(p.Dv), glm::dvec3(0.0), d);
    const double aa = glm::dot(a, a), ac = glm::dot(a, c), cc = glm::dot(c, c);
    const double det = aa * cc - ac * ac;
    if (!(std::abs(det) > 1e-300) || !std::isfinite(det)) break;
    const double ar = glm::dot(a, r), cr = glm::dot(c, r);
    double du = -(cc * ar - ac * cr) / det, dv = -(aa * cr - ac * ar) / det;
    const double step_len = std::hypot(du, dv), max_len = 0.25 * cell;  // no leaps across the patch
    if (step_len > max_len) du *= max_len / step_len, dv *= max_len / step_len;
    double un = out.u + du, vn = out.v + dv;
    clamp_to_patch(un, vn);
    if (un == out.u && vn == out.v) break;
    const LimitPoint q = eval_.evaluate(out.face, un, vn);
    const double q_offset = glm::length(across(to_glm(q.P), origin, d));
    if (!(q_offset < offset)) break;  // no progress (e.g. the crossing lies in the next face)
    p = q, offset = q_offset, out.u = un, out.v = vn, out.newton_steps = step + 1;
  }
  out.position = p.P;
  out.geometry = differential(p);
  out.distance = glm::dot(to_glm(p.P) - origin, d);
  out.ray_offset = offset;
  out.exact = p.exact;
  return out;
}

PickRay pixel_ray(const glm::mat4& view_proj, int width, int height, double x, double y) {
  const glm::dmat4 inv = glm::inverse(glm::dmat4(view_proj));
  const double nx = 2.0 * x / std::max(width, 1) - 1.0, ny = 1.0 - 2.0 * y / std::max(height, 1);
  const glm::dvec4 n = inv * glm::dvec4(nx, ny, -1.0, 1.0), f = inv * glm::dvec4(nx, ny, 1.0, 1.0);
  PickRay r;
  r.origin = glm::dvec3(n) / n.w;
  r.direction = glm::normalize(glm::dvec3(f) / f.w - r.origin);
  return r;
}

namespace {

void add_segment(LineSet& l, const glm::dvec3& a, const glm::dvec3& b) {
  const auto i = std::uint32_t(l.positions.size());
  l.positions.emplace_back(a), l.positions.emplace_back(b);
  l.segments.push_back(i), l.segments.push_back(i + 1);
}

bool finite(const Vec3& v) { return std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]); }

}  // namespace

PickMarker pick_marker(const SurfacePick& pick, double length) {
  PickMarker m;
  const glm::dvec3 p = to_glm(pick.position);
  const Differential& g = pick.geometry;
  const double h = 0.5 * length;
  if (finite(g.tangent_u) && finite(g.tangent_v)) {
    const glm::dvec3 a = 0.08 * length * to_glm(g.tangent_u), b = 0.08 * length * to_glm(g.tangent_v);
    const glm::dvec3 corners[4] = {p + a + b, p - a + b, p - a - b, p + a - b};
    for (int k = 0; k < 4; ++k) add_segment(m.point, corners[k], corners[(k + 1) % 4]);
  }
  if (!g.undefined_at_ev && finite(g.dir1) && finite(g.dir2)) {
    add_segment(m.dir1, p - h * to_glm(g.dir1), p + h * to_glm(g.dir1));
    add_segment(m.dir2, p - h * to_glm(g.dir2), p + h * to_glm(g.dir2));
  }
  return m;
}

}  // namespace subdiv::render
