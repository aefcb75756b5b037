// limit_eval: see the header for what it is for and the methods per face.
//
// Construction (topology analysis, classification) is in limit_eval_build.cpp, the shared
// inside in internal/limit_eval_impl.h; this file evaluates.
#include "subdiv/eval/internal/limit_eval_impl.h"

namespace subdiv {

using namespace internal;

LimitPoint evaluate_ev_patch(int valence, const Vec3* points, double u, double v) {
  const StamEigen& E = stam_eigen(valence);
  const StamPatch sp = make_stam_patch(E, std::vector<Vec3>(points, points + E.size));
  LimitPoint p;
  fill_limit_point(eval_stam(sp, u, v), p);
  return p;
}

LimitEvaluator::~LimitEvaluator() = default;
LimitEvaluator::LimitEvaluator(LimitEvaluator&&) noexcept = default;
LimitEvaluator& LimitEvaluator::operator=(LimitEvaluator&&) noexcept = default;

int LimitEvaluator::n_faces() const { return impl_->topo.n_faces(); }
int LimitEvaluator::face_size(int f) const { return impl_->topo.face_size(f); }
FaceMethod LimitEvaluator::face_method(int f) const {
  if (f < 0 || f >= n_faces()) throw std::out_of_range("LimitEvaluator::face_method: face " + std::to_string(f));
  return impl_->faces[f].method();
}
bool LimitEvaluator::face_is_exact(int f) const {
  const FaceMethod m = face_method(f);
  return m != FaceMethod::Hole && (m != FaceMethod::Iterated || impl_->iterated);
}
const LimitEvaluator::Stats& LimitEvaluator::stats() const { return impl_->stats; }

bool LimitEvaluator::face_domain_contains(int f, double u, double v) const {
  if (f < 0 || f >= n_faces() || impl_->faces[f].method() == FaceMethod::Hole) return false;
  if (!(u >= 0 && v >= 0)) return false;  // also rejects NaN
  const int n = face_size(f);
  if (n == 4) return u <= 1 && v <= 1;
  const int udim = subface_udim(n);
  for (int k = 0; k < n; ++k) {
    const double ut = k % udim, vt = k / udim;
    if (u >= ut && u <= ut + 0.5 && v >= vt && v <= vt + 0.5) return true;
  }
  return false;
}

LimitPoint LimitEvaluator::evaluate(int f, double u, double v) const {
  LimitPoint p;
  const double uv[2] = {u, v};
  evaluate(f, uv, 1, &p);
  return p;
}

namespace {

[[noreturn]] void throw_outside(int f, double u, double v) {
  throw EvalError("(u, v) = (" + std::to_string(u) + ", " + std::to_string(v) + ") outside the domain of face " +
                  std::to_string(f));
}

}  // namespace

LimitPoint LimitEvaluator::evaluate_near_corner(int f, int corner, double x, double y, int subface) const {
  if (f < 0 || f >= n_faces()) return evaluate(f, 0, 0);  // throws the range error
  const int n = face_size(f);
  if ((subface < 0 ? n != 4 : subface >= n || n == 4) || corner < 0 || corner > 3)
    throw EvalError("face " + std::to_string(f) + ": corner " + std::to_string(corner) +
                    (subface < 0 ? " of a quad" : " of sub-face " + std::to_string(subface) + " of an n-gon") +
                    " expected");
  if (!(x >= 0 && y >= 0)) throw_outside(f, x, y);
  const Impl& I = *impl_;
  double u, v;
  quad_corner_uv(corner, x, y, u, v);
  if (subface >= 0) {  // the sub-face's square in face coordinates
    const int udim = subface_udim(n);
    u = subface % udim + 0.5 * u;
    v = subface / udim + 0.5 * v;
  }
  if (I.faces[f].kind != FaceKind::Iterate || !I.iterated || !(x <= 1 && y <= 1)) return evaluate(f, u, v);
  LimitPoint p;
  I.iterated->evaluate_near_corner(f, corner, x, y, p, subface);
  return p;
}

void LimitEvaluator::evaluate(int f, const double* uv, int count, LimitPoint* out) const {
  const Impl& I = *impl_;
  if (f < 0 || f >= n_faces())
    throw EvalError("face " + std::to_string(f) + " out of range [0, " + std::to_string(n_faces()) + ")");
  const FaceSlot& slot = I.faces[f];
  if (slot.kind == FaceKind::Hole) throw EvalError("face " + std::to_string(f) + " is a hole");
  if (count <= 0) return;
  if (slot.kind == FaceKind::BSpline) {  // a quad: the unit square
    const Vec3* cp = I.bspline_tile(f);
    for (int i = 0; i < count; ++i) {
      const double u = uv[2 * i], v = uv[2 * i + 1];
      if (!(u >= 0 && v >= 0 && u <= 1 && v <= 1)) throw_outside(f, u, v);
      bspline_point(cp, u, v, 0, out[i]);
    }
    return;
  }
  if (slot.kind == FaceKind::Stam) {  // a quad, one patch in frame `rot`
    const StamPatch& sp = I.stam_patch(f);
    const int rot = slot.rot;
    for (int i = 0; i < count; ++i) {
      const double u = uv[2 * i], v = uv[2 * i + 1];
      if (!(u >= 0 && v >= 0 && u <= 1 && v <= 1)) throw_outside(f, u, v);
      LimitPoint& p = out[i];
      double s, t;
      to_own(rot, u, v, s, t);
      if (cached_point(sp, s, t, 0, p)) continue;
      fill_limit_point(eval_stam(sp, s, t, rot), p);
    }
    return;
  }
  const Node* root = nullptr;
  if (slot.kind == FaceKind::Tree) {
    if (slot.state.load(std::memory_order_acquire) != kReady) I.publish(f);
    root = &I.nodes[I.tree_faces[slot.data].root];
  }
  for (int i = 0; i < count; ++i) {
    const double u = uv[2 * i], v = uv[2 * i + 1];
    if (!face_domain_contains(f, u, v)) throw_outside(f, u, v);
    LimitPoint& p = out[i];
    if (slot.kind == FaceKind::Iterate) {
      if (!I.iterated) throw EvalError("face " + std::to_string(f) + " needs local iteration (disabled)");
      p = LimitPoint{};
      I.iterated->evaluate(f, u, v, p);
      continue;
    }
    const Node* node = root;
    if (node->kind == NodeKind::SplitSub) {  // Bfr's sub-face choice (convertCoordToSubFace)
      const int n = face_size(f), udim = subface_udim(n);
      int ut = std::max(0, std::min(static_cast<int>(u + 0.25), udim - 1));
      int vt = std::max(0, static_cast<int>(v + 0.25));
      if (vt * udim + ut >= n) vt = n / udim - 1 + (ut < n % udim);
      node = &I.nodes[node->data + vt * udim + ut];
    }
    while (node->kind == NodeKind::Split4) {
      const double scale = double(1 << node->level);
      const double a = (u - node->u0) * scale, b = (v - node->v0) * scale;
      const int qa = a >= 0.5, qb = b >= 0.5;
      const int q = qa ? (qb ? 2 : 1) : (qb ? 3 : 0);  // quadrant as a frame index
      node = &I.nodes[node->data + (q - node->rot + 4) % 4];
    }
    const double scale = double(1 << node->level);
    const double a = (u - node->u0) * scale, b = (v - node->v0) * scale;
    double s, t;
    to_own(node->rot, a, b, s, t);
    Local L;
    if (node->kind == NodeKind::BSpline) {  // stored aligned (rot 0): (s, t) = (a, b)
      bspline_point(I.bspline[node->data].data(), s, t, node->level, p);
      continue;
    } else {
      if (cached_point(I.stam[node->data], s, t, node->level, p)) continue;
      L = eval_stam(I.stam[node->data], s, t, node->rot);
    }
    L.exp += node->level;
    L.level += node->level;
    fill_limit_point(L, p);
  }
}

LimitPoint evaluate_at_vertex(const LimitEvaluator& eval, const Mesh& mesh, int vertex) {
  const PolyMesh& m = mesh.poly;
  auto vh = m.vertex_handle(vertex);
  for (auto f : m.vf_range(vh)) {
    if (eval.face_method(f.idx()) == FaceMethod::Hole) continue;
    int k = 0;
    for (auto w : m.fv_ccw_range(f)) {
      if (w == vh) break;
      ++k;
    }
    const int n = eval.face_size(f.idx());
    double u, v;
    if (n == 4) {
      u = (k == 1 || k == 2);
      v = (k >= 2);
    } else {
      const int udim = subface_udim(n);
      u = k % udim;
      v = k / udim;
    }
    return eval.evaluate(f.idx(), u, v);
  }
  throw EvalError("vertex " + std::to_string(vertex) + " has no non-hole face");
}

}  // namespace subdiv
