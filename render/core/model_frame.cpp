#include "render/core/model_frame.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <stdexcept>

namespace subdiv::render {
namespace {

// Thresholds of the rule in the header (fractions of the bounding-box diagonal or extents).
constexpr double kFlat = 0.05;           // rule 1: extent / largest extent
constexpr double kRestBelow = 0.01;      // rule 2: min >= -1% of the diagonal ...
constexpr double kRestAbove = 0.05;      // ... and <= +5%
constexpr double kRestHeight = 0.3;      // ... with max >= 30% of the diagonal
constexpr double kBaseCos = 0.94;        // rule 3: normal within 20 degrees of the axis
constexpr double kBaseBand = 0.03;       // ... face within 3% of the diagonal of the outermost point
constexpr double kBaseArea = 0.02;       // ... at least 2% of the area
constexpr double kRimBand = 0.10;        // rule 3: the boundary within 10% of the extent at one end ...
constexpr double kRimLength = 0.25;      // ... at least a quarter of the box's edge sum long
constexpr double kFootOfRim = 0.5;       // rule 4: a foot at least half the rim ring's flat area
constexpr double kSymmetryEqual = 0.01;  // rule 5: two extents equal within 1%
constexpr double kSymmetryOther = 0.10;  // ... the third 10% different
constexpr double kLongAxis = 1.15;       // front: one horizontal extent 15% longer
constexpr double kHeightTie = 0.02;      // front: mean heights within 2% of the height: a tie

int axis_of(UpAxis a) { return (int(a) - 1) / 2; }
double sign_of(UpAxis a) { return (int(a) - 1) % 2 == 0 ? 1.0 : -1.0; }
UpAxis signed_axis(int axis, double sign) { return UpAxis(1 + 2 * axis + (sign < 0 ? 1 : 0)); }
glm::dvec3 vector_of(UpAxis a) {
  glm::dvec3 v(0.0);
  v[axis_of(a)] = sign_of(a);
  return v;
}

struct FaceSample {
  glm::dvec3 centroid, normal;  // unit normal (Newell)
  double area;
  double lo[3], hi[3];  // the face's extent along each axis
};

struct Shape {
  glm::dvec3 min{1e300}, max{-1e300};
  double diag = 0, area = 0;
  std::vector<FaceSample> faces;
  std::vector<std::vector<glm::dvec3>> polygons;  // the faces' points (those of `faces`, in order)
  std::vector<glm::dvec3> rim;                     // midpoints of the boundary edges
  std::vector<double> rim_length;                  // their lengths
};

Shape analyse(const Mesh& mesh) {
  Shape s;
  for (auto v : mesh.poly.vertices()) {
    const Vec3& p = mesh.poly.point(v);
    for (int i = 0; i < 3; ++i) s.min[i] = std::min(s.min[i], p[i]), s.max[i] = std::max(s.max[i], p[i]);
  }
  s.diag = glm::length(s.max - s.min);
  for (auto f : mesh.poly.faces()) {
    if (size_t(f.idx()) < mesh.face_hole.size() && mesh.face_hole[size_t(f.idx())]) continue;
    FaceSample fs{glm::dvec3(0.0), glm::dvec3(0.0), 0, {1e300, 1e300, 1e300}, {-1e300, -1e300, -1e300}};
    std::vector<glm::dvec3> pts;
    for (auto v : mesh.poly.fv_range(f)) {
      const Vec3& p = mesh.poly.point(v);
      pts.emplace_back(p[0], p[1], p[2]);
    }
    for (const glm::dvec3& a : pts) {
      fs.centroid += a;
      for (int k = 0; k < 3; ++k) fs.lo[k] = std::min(fs.lo[k], a[k]), fs.hi[k] = std::max(fs.hi[k], a[k]);
    }
    const Vec3 twice_area = newell_vector(int(pts.size()), [&](int i) -> const glm::dvec3& { return pts[size_t(i)]; });
    fs.normal = glm::dvec3(twice_area[0], twice_area[1], twice_area[2]);
    const double len = glm::length(fs.normal);
    if (pts.size() < 3 || !(len > 0)) continue;
    fs.area = 0.5 * len;
    fs.normal /= len;
    fs.centroid /= double(pts.size());
    s.area += fs.area;
    s.faces.push_back(fs);
    s.polygons.push_back(std::move(pts));
  }
  for (auto e : mesh.poly.edges()) {
    const auto h0 = mesh.poly.halfedge_handle(e, 0), h1 = mesh.poly.halfedge_handle(e, 1);
    auto hole = [&](OpenMesh::HalfedgeHandle h) {
      const auto f = mesh.poly.face_handle(h);
      return !f.is_valid() || (size_t(f.idx()) < mesh.face_hole.size() && mesh.face_hole[size_t(f.idx())]);
    };
    if (hole(h0) == hole(h1)) continue;  // interior (or wholly in holes)
    const Vec3 a = mesh.poly.point(mesh.poly.from_vertex_handle(h0)), b = mesh.poly.point(mesh.poly.to_vertex_handle(h0));
    s.rim.emplace_back(0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1]), 0.5 * (a[2] + b[2]));
    s.rim_length.push_back((a - b).norm());
  }
  return s;
}

// Rule 3 (open rim): an open shell whose boundary lies within kRimBand of the extent at one end
// of an axis, at least kRimLength of the box's perimeter long, rests on that rim: a helmet, bell
// or dome stands on its opening. Returns the down direction, or Auto when there is no such rim.
UpAxis rim_down(const Shape& s) {
  double total = 0;
  for (double l : s.rim_length) total += l;
  const glm::dvec3 ext = s.max - s.min;
  if (!(total >= kRimLength * 2.0 * (ext.x + ext.y + ext.z))) return UpAxis::Auto;
  UpAxis best = UpAxis::Auto;
  double best_spread = 1e300;
  for (int k = 0; k < 3; ++k) {
    if (!(ext[k] > 0)) continue;
    double lo = 1e300, hi = -1e300;
    for (const glm::dvec3& p : s.rim) lo = std::min(lo, p[k]), hi = std::max(hi, p[k]);
    const double spread = (hi - lo) / ext[k];
    if (spread > kRimBand || spread >= best_spread) continue;
    if (hi <= s.min[k] + kRimBand * ext[k]) best = signed_axis(k, -1), best_spread = spread;
    else if (lo >= s.max[k] - kRimBand * ext[k]) best = signed_axis(k, 1), best_spread = spread;
  }
  return best;
}

// Whether the polygon `pts`, projected along axis k, contains the box centre's projection (on its
// boundary counts: a foot's fan or grid often has a vertex at the centre).
bool covers_centre(const std::vector<glm::dvec3>& pts, int k, const glm::dvec3& centre, double eps) {
  const int a = (k + 1) % 3, b = (k + 2) % 3;
  const glm::dvec2 c(centre[a], centre[b]);
  bool inside = false;
  for (size_t i = 0, j = pts.size() - 1; i < pts.size(); j = i++) {
    const glm::dvec2 p(pts[i][a], pts[i][b]), q(pts[j][a], pts[j][b]);
    const glm::dvec2 d = q - p;
    const double t = glm::dot(d, d) > 0 ? std::clamp(glm::dot(c - p, d) / glm::dot(d, d), 0.0, 1.0) : 0.0;
    if (glm::length(c - (p + t * d)) <= eps) return true;
    if ((p.y > c.y) != (q.y > c.y) && c.x < (q.x - p.x) * (c.y - p.y) / (q.y - p.y) + p.x) inside = !inside;
  }
  return inside;
}

// Area of the outermost faces facing `down` (rule 4), as a fraction of the total; `disc`: one of
// them covers the centre of the box's footprint (a foot, not the ring of a rim around a cavity).
double base_area(const Shape& s, UpAxis down, bool* disc = nullptr) {
  const int k = axis_of(down);
  const double sg = sign_of(down), extreme = sg > 0 ? s.max[k] : s.min[k], band = kBaseBand * s.diag;
  const glm::dvec3 centre = 0.5 * (s.min + s.max);
  double a = 0;
  if (disc) *disc = false;
  for (size_t i = 0; i < s.faces.size(); ++i) {
    const FaceSample& f = s.faces[i];
    const double far = sg > 0 ? extreme - f.lo[k] : f.hi[k] - extreme;  // farthest vertex from the extreme
    if (sg * f.normal[k] > kBaseCos && far < band) {
      a += f.area;
      if (disc && !*disc) *disc = covers_centre(s.polygons[i], k, centre, 1e-9 * s.diag);
    }
  }
  return s.area > 0 ? a / s.area : 0.0;
}

UpAxis auto_up(const Shape& s, std::string& reason) {
  const glm::dvec3 ext = s.max - s.min;
  const double largest = std::max({ext.x, ext.y, ext.z});
  for (int k = 0; k < 3; ++k)
    if (ext[k] < kFlat * largest) return reason = "flat model", signed_axis(k, 1);
  int resting = -1, n_resting = 0;
  for (int k = 0; k < 3; ++k)
    if (s.min[k] >= -kRestBelow * s.diag && s.min[k] <= kRestAbove * s.diag && s.max[k] >= kRestHeight * s.diag)
      resting = k, ++n_resting;
  if (n_resting == 1) return reason = std::string("resting on ") + "xyz"[resting] + " = 0", signed_axis(resting, 1);
  if (const UpAxis down = rim_down(s); down != UpAxis::Auto)
    return reason = "open rim at " + up_axis_name(down) + ": a shell stands on its opening",
           signed_axis(axis_of(down), -sign_of(down));
  UpAxis best_down = UpAxis::NegY, best_disc_down = UpAxis::Auto;
  double best = -1, best_disc = -1;
  // Downward candidates -x, +x, -y, +y, -z, +z: a tie between opposite sides (a symmetric slab)
  // keeps the negative one, so such a model stands up along +axis; 1% counts as a tie.
  for (const UpAxis down : {UpAxis::NegX, UpAxis::PosX, UpAxis::NegY, UpAxis::PosY, UpAxis::NegZ, UpAxis::PosZ}) {
    bool disc = false;
    const double a = base_area(s, down, &disc);
    if (a > 1.01 * best + 1e-12) best = a, best_down = down;
    if (disc && a > 1.01 * best_disc + 1e-12) best_disc = a, best_disc_down = down;
  }
  // A bowl: the largest flat end is the ring of its rim around the cavity, the foot (a disc over
  // the footprint's centre) nearly as large; it stands on the foot.
  if (best_disc_down != best_down && best_disc >= kBaseArea && best_disc >= kFootOfRim * best &&
      axis_of(best_disc_down) == axis_of(best_down))
    return reason = "flat foot (not the rim ring at " + up_axis_name(best_down) + ")",
           signed_axis(axis_of(best_disc_down), -sign_of(best_disc_down));
  if (best >= kBaseArea && best > 2.0 * base_area(s, UpAxis::NegY))
    return reason = "flat base", signed_axis(axis_of(best_down), -sign_of(best_down));
  for (int k = 0; k < 3; ++k) {
    const double a = ext[(k + 1) % 3], b = ext[(k + 2) % 3];
    if (std::abs(a - b) <= kSymmetryEqual * std::max(a, b) &&
        std::abs(ext[k] - a) > kSymmetryOther * std::max(a, ext[k]))
      return reason = "symmetry axis", signed_axis(k, 1);
  }
  return reason = "convention", UpAxis::PosY;
}

UpAxis auto_front(const Shape& s, UpAxis up, std::string& reason) {
  const int u = axis_of(up);
  const int a = (u + 1) % 3, b = (u + 2) % 3;
  const glm::dvec3 ext = s.max - s.min;
  const double ea = ext[a], eb = ext[b];
  if (std::max(ea, eb) >= kLongAxis * std::min(ea, eb)) {
    const int l = ea > eb ? a : b;
    const double mid = 0.5 * (s.min[l] + s.max[l]), upsign = sign_of(up);
    double h[2] = {0, 0}, w[2] = {0, 0};  // [0]: - end, [1]: + end
    for (const FaceSample& f : s.faces) {
      const int side = f.centroid[l] >= mid ? 1 : 0;
      h[side] += f.area * upsign * f.centroid[u], w[side] += f.area;
    }
    if (w[0] > 0 && w[1] > 0) {
      const double d = h[1] / w[1] - h[0] / w[0];
      if (std::abs(d) >= kHeightTie * ext[u]) {
        reason += ", front: the higher end of the long axis";
        return signed_axis(l, d > 0 ? 1 : -1);
      }
      reason += ", front: the + end of the long axis (both ends equally high)";
      return signed_axis(l, 1);
    }
  }
  reason += ", front by convention";
  if (u == 2) return UpAxis::NegY;
  return UpAxis::PosZ;
}

}  // namespace

const char* const kUpAxisHelp =
    "The model's up axis: x | y | z (signed: -z) | auto (default: a flat or resting base, a symmetry axis, else +y; "
    "docs/RENDERING.md, Framing)";

UpAxis parse_up_axis(const std::string& text) {
  std::string t;
  for (char c : text) t += char(std::tolower(static_cast<unsigned char>(c)));
  if (t == "auto") return UpAxis::Auto;
  double sign = 1;
  if (!t.empty() && (t[0] == '+' || t[0] == '-')) sign = t[0] == '-' ? -1 : 1, t.erase(0, 1);
  if (t.size() == 1 && t[0] >= 'x' && t[0] <= 'z') return signed_axis(t[0] - 'x', sign);
  throw std::invalid_argument("expected x, y, z (optionally signed: -z) or auto, got '" + text + "'");
}

std::string up_axis_name(UpAxis axis) {
  if (axis == UpAxis::Auto) return "auto";
  return std::string(sign_of(axis) > 0 ? "+" : "-") + "xyz"[axis_of(axis)];
}

std::string ModelFrame::describe() const {
  return "up " + up_axis_name(up) + ", front " + up_axis_name(front) + " (" + reason + ")";
}

ModelFrame model_frame(const Mesh& mesh, UpAxis up) {
  const Shape s = analyse(mesh);
  ModelFrame f;
  if (up == UpAxis::Auto) {
    f.up = auto_up(s, f.reason);
  } else {
    f.up = up, f.reason = "--up";
  }
  f.front = auto_front(s, f.up, f.reason);
  const glm::dvec3 u = vector_of(f.up), fr = vector_of(f.front), r = glm::cross(u, fr);
  f.rotation = glm::transpose(glm::dmat3(r, u, fr));  // rows: right, up, front
  return f;
}

void apply_model_frame(Mesh& mesh, const ModelFrame& frame) {
  if (frame.is_identity()) return;
  for (auto v : mesh.poly.vertices()) {
    const Vec3& p = mesh.poly.point(v);
    const glm::dvec3 q = frame.rotation * glm::dvec3(p[0], p[1], p[2]);
    mesh.poly.set_point(v, Vec3(q.x, q.y, q.z));
  }
}

}  // namespace subdiv::render
