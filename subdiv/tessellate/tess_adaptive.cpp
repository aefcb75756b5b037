// Adaptive tessellation: one restricted quadtree per patch (a base quad, or one quad sub-face
// of an n-gon), refined where the measured deviation exceeds the tolerance.
//
// Each patch starts as an R x R grid of root cells. Levels are counted as *edge levels*: a
// cell of edge level l spans 1/(R 2^l) of a base edge (quad patch: depth l; n-gon sub-face,
// half an edge wide: depth l - 1). The trees are balanced:
// leaves sharing a side (inside a patch, across an n-gon's spokes and across base edges)
// differ by at most one edge level, enforced when a cell is split (coarser neighbours are
// split first, recursively). A leaf whose neighbour across a side is finer has that side's
// midpoint as a vertex: it is emitted as a fan around its centre (transition cell), any
// other leaf as a quad (split along its shorter diagonal for triangles). So there are no
// cracks and no T-junctions.
//
// Every vertex has one canonical name (base vertex; base edge and integer position along it;
// or face-interior point, an n-gon's spoke and centre points named once) and is evaluated from
// one owning face at its (u, v) there, so both sides of a shared edge hold bitwise-equal points,
// during refinement and in the output.
//
// Refinement: all roots are measured (each leaf's own polygons, order-`measure_samples`
// barycentric lattice against the flat triangles, exactly the triangles it will emit), every
// leaf above the tolerance is split, and only leaves that are new or whose transition sides
// changed are measured again; rounds until none is above (or max_level). The result's
// deviation is the maximum over the leaves' measurements: the measured deviation of the
// output itself. build_adaptive() at the end chooses R.
#include "subdiv/tessellate/internal/tess_internal.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cstdint>
#include <limits>
#include <memory>
#include <string>

namespace subdiv::tess {
namespace {

// Patch-local and edge coordinates are integers in [0, ONE], ONE = R 2^kBits (R: root grid);
// 16 bits hold the centres of the finest cells (quad depth 14, n-gon sub-face depth 13).
constexpr int kBits = 16;
// Root-grid probes refine to this multiple of the tolerance (build_adaptive).
constexpr double kProbe = 4;

struct Node {
  int child = -1;  // first of four children ((0,0), (1,0), (0,1), (1,1)), -1 for a leaf
  int i = 0, j = 0, depth = 0;
  unsigned char sig = 0;  // bit s: the neighbour across side s (bottom, right, top, left) is finer
  bool measured = false, queued = false;
  double dev = 0, wu = 0, wv = 0;  // measured deviation and where (face u, v)
};

struct Patch {
  int f = 0, k = 0, n = 4, off = 0, first = 0;  // face, sub-face, face size, depth -> edge level, patch of sub-face 0
  std::vector<Node> nodes;
};

struct Cell {
  int p = 0, d = 0, i = 0, j = 0;
};

struct Ref {
  int p, node;
};

// A vertex's canonical name: kind 0 base vertex (id), 1 base edge (id, position along the
// canonical direction in (0, ONE)), 2 face-interior point (id = face, pos = (sub-face, I, J)).
struct Canon {
  int kind, id;
  int64_t pos;
  bool operator<(const Canon& o) const { return kind != o.kind ? kind < o.kind : id != o.id ? id < o.id : pos < o.pos; }
  bool operator==(const Canon& o) const { return kind == o.kind && id == o.id && pos == o.pos; }
};

using IJ = std::array<int, 2>;

class Quadtrees {
 public:
  // Every patch starts as an R x R grid of root cells (edge level 0 for quads).
  Quadtrees(const BaseTopology& T, const LimitEvaluator& eval, const TessellateOptions& o, double tol, int R)
      : T_(T), eval_(eval), opts_(o), tol_(tol), R_(R), ONE_(R << kBits), first_(T.n_faces(), -1) {
    for (int f = 0; f < T.n_faces(); ++f) {
      if (T.hole[f]) continue;
      const int n = T.size(f);
      first_[f] = static_cast<int>(patches_.size());
      for (int k = 0; k < (n == 4 ? 1 : n); ++k) {
        Patch P;
        P.f = f, P.k = k, P.n = n, P.off = n == 4 ? 0 : 1, P.first = first_[f];
        P.nodes.resize(size_t(R) * R);
        for (int r = 0; r < R * R; ++r) P.nodes[r].i = r % R, P.nodes[r].j = r / R;
        leaves_ += size_t(R) * R;
        patches_.push_back(std::move(P));
      }
    }
  }

  // Rounds of measure and split; returns the number of rounds so far, or 0 when abandoned because
  // the leaves would emit more than `give_up` triangles (2 per leaf is a lower bound).
  // Continues from the current leaves (the roots, or a tree refined to a looser tolerance).
  int refine(size_t give_up) {
    std::vector<Ref> todo;
    for (int p = 0; p < int(patches_.size()); ++p)
      for (int x = 0; x < int(patches_[p].nodes.size()); ++x) {
        Node& nd = patches_[p].nodes[x];
        nd.queued = nd.child < 0;  // (a max_passes stop can leave flags behind)
        if (nd.child < 0) todo.push_back({p, x});
      }
    if (2 * leaves_ > give_up) return 0;
    for (;;) {
      tbb::parallel_for(size_t(0), todo.size(), [&](size_t x) { update(todo[x]); });
      ++rounds_;
      if (rounds_ >= opts_.max_passes) break;
      std::vector<Ref> split_these;
      for (const Ref& r : todo) {
        Node& nd = node(r);
        nd.queued = false;
        if (nd.child < 0 && nd.dev > tol_ && nd.depth + patches_[r.p].off < opts_.max_level) split_these.push_back(r);
      }
      todo.clear();
      for (const Ref& r : split_these)
        if (node(r).child < 0) split(r.p, r.node, todo);
      if (todo.empty()) break;
      if (2 * leaves_ > give_up) return 0;
    }
    return rounds_;
  }

  void set_tolerance(double tol) { tol_ = tol; }
  int root_grid() const { return R_; }

  // Triangles the current leaves will emit: 2 per quad leaf, one per fan side.
  size_t triangles() const {
    size_t n = 0;
    for (const Patch& P : patches_)
      for (const Node& nd : P.nodes)
        if (nd.child < 0) n += nd.sig ? 4 + __builtin_popcount(nd.sig) : 2;
    return n;
  }

  // The finished tessellation from the current leaves.
  void build(const Mesh& mesh, Tessellation& t) {
    const int nf = T_.n_faces();
    // 1. Per face: the polygons as canonical names with their corner (u, v).
    std::vector<std::vector<Canon>> keys(nf);
    std::vector<FaceOut> out(nf);
    tbb::parallel_for(0, nf, [&](int f) {
      if (first_[f] < 0) return;
      std::vector<IJ> pts;
      std::vector<char> sz;
      for (int p = first_[f]; p < first_[f] + (T_.size(f) == 4 ? 1 : T_.size(f)); ++p)
        for (const Node& nd : patches_[p].nodes) {
          if (nd.child >= 0) continue;
          pts.clear();
          sz.clear();
          leaf_polygons({p, nd.depth, nd.i, nd.j}, nd.sig, pts, sz);
          for (const IJ& q : pts) {
            keys[f].push_back(canon(p, q[0], q[1]));
            out[f].uv.push_back(local_uv(p, q));
          }
          out[f].size.insert(out[f].size.end(), sz.begin(), sz.end());
        }
    });
    // 2. Names each face numbers: owned base edges' positions and its interior points.
    std::vector<std::vector<int64_t>> edge_pos(T_.edge_owner.size()), inner(nf);
    tbb::parallel_for(0, nf, [&](int f) {
      for (const Canon& c : keys[f]) {
        if (c.kind == 1 && T_.edge_owner[c.id] == f) edge_pos[c.id].push_back(c.pos);
        if (c.kind == 2) inner[f].push_back(c.pos);
      }
      auto uniq = [](std::vector<int64_t>& v) {
        std::sort(v.begin(), v.end());
        v.erase(std::unique(v.begin(), v.end()), v.end());
      };
      for (int k = 0; k < T_.size(f); ++k) {
        const int e = T_.edges[T_.offset[f] + k];
        if (T_.edge_owner[e] == f && T_.edge_owner_local[e] == k) uniq(edge_pos[e]);
      }
      uniq(inner[f]);
    });
    // 3. Global numbering: base vertices, then edge samples, then face interiors.
    std::vector<int> vid(T_.vertex_owner.size(), -1), eoff(edge_pos.size()), foff(nf);
    long long count = 0;
    for (size_t v = 0; v < vid.size(); ++v)
      if (T_.vertex_owner[v] >= 0) vid[v] = int(count++);
    for (size_t e = 0; e < edge_pos.size(); ++e) eoff[e] = int(count), count += edge_pos[e].size();
    for (int f = 0; f < nf; ++f) foff[f] = int(count), count += inner[f].size();
    if (count > std::numeric_limits<int>::max()) throw EvalError("tessellation too large (more than 2^31 vertices)");
    Records rec;
    rec.resize(size_t(count));
    for (size_t v = 0; v < vid.size(); ++v)
      if (vid[v] >= 0) record(rec, vid[v], {0, int(v), 0});
    tbb::parallel_for(0, nf, [&](int f) {
      for (int k = 0; k < T_.size(f); ++k) {
        const int e = T_.edges[T_.offset[f] + k];
        if (T_.edge_owner[e] == f && T_.edge_owner_local[e] == k)
          for (size_t x = 0; x < edge_pos[e].size(); ++x) record(rec, eoff[e] + int(x), {1, e, edge_pos[e][x]});
      }
      for (size_t x = 0; x < inner[f].size(); ++x) record(rec, foff[f] + int(x), {2, f, inner[f][x]});
      out[f].fv.resize(keys[f].size());
      for (size_t x = 0; x < keys[f].size(); ++x) {
        const Canon& c = keys[f][x];
        const std::vector<int64_t>& list = c.kind == 1 ? edge_pos[c.id] : inner[f];
        if (c.kind == 0) {
          out[f].fv[x] = vid[c.id];
          continue;
        }
        const auto it = std::lower_bound(list.begin(), list.end(), c.pos);
        if (it == list.end() || *it != c.pos)  // both sides of an edge must name the same samples
          throw EvalError("internal error: unmatched edge sample (face " + std::to_string(f) + ")");
        out[f].fv[x] = (c.kind == 1 ? eoff[c.id] : foff[f]) + int(it - list.begin());
      }
    });
    finish(mesh, eval_, std::move(rec), out, opts_, t);
    // Per face: its finest edge level; the deviation: the largest leaf measurement.
    t.face_level.assign(nf, -1);
    DeviationSample worst;
    for (const Patch& P : patches_)
      for (const Node& nd : P.nodes) {
        if (nd.child >= 0) continue;
        t.face_level[P.f] = std::max(t.face_level[P.f], nd.depth + P.off);
        if (nd.dev > worst.distance) worst = {nd.dev, P.f, nd.wu, nd.wv};
      }
    t.max_deviation = worst;
  }

 private:
  Node& node(const Ref& r) { return patches_[r.p].nodes[r.node]; }

  // Leaf (or deepest node) containing cell (d, i, j) of patch p.
  int locate(const Cell& c) const {
    const std::vector<Node>& N = patches_[c.p].nodes;
    int at = (c.j >> c.d) * R_ + (c.i >> c.d);
    for (int l = 0; l < c.d && N[at].child >= 0; ++l) {
      const int b = c.d - 1 - l;
      at = N[at].child + ((c.i >> b) & 1) + 2 * ((c.j >> b) & 1);
    }
    return at;
  }

  // The equal-sized cell across side s (0 bottom, 1 right, 2 top, 3 left). Returns 0 when there
  // is none (a boundary or a hole's rim), 1 with nb set, 2 when the other side is finer than
  // any cell of that size (a quad root against an n-gon's half-edge sub-faces).
  int neighbour(const Cell& c, int s, Cell& nb) const {
    const Patch& P = patches_[c.p];
    const int S = R_ << c.d, ni = c.i + (s == 1) - (s == 3), nj = c.j + (s == 2) - (s == 0);
    if (ni >= 0 && ni < S && nj >= 0 && nj < S) {
      nb = {c.p, c.d, ni, nj};
      return 1;
    }
    if (P.n == 4) {
      const int idx = s == 0 ? c.i : s == 1 ? c.j : s == 2 ? S - 1 - c.i : S - 1 - c.j;
      return across_edge(P.f, s, c.d, idx, nb);
    }
    if (s == 1) {  // spoke k: sub-face k's (1, t) is sub-face k+1's (t, 1)
      nb = {P.first + (P.k + 1) % P.n, c.d, c.j, S - 1};
      return 1;
    }
    if (s == 2) {  // spoke k-1: sub-face k's (s, 1) is sub-face k-1's (1, s)
      nb = {P.first + (P.k + P.n - 1) % P.n, c.d, S - 1, c.i};
      return 1;
    }
    if (s == 0) return across_edge(P.f, P.k, c.d + 1, c.i, nb);                    // first half of edge k
    return across_edge(P.f, (P.k + P.n - 1) % P.n, c.d + 1, 2 * S - 1 - c.j, nb);  // second half of edge k-1
  }

  // Segment idx (counted from corner kl) at edge level l of face f's edge kl, seen from the
  // face across it (which runs the edge the other way).
  int across_edge(int f, int kl, int l, int idx, Cell& nb) const {
    const int e = T_.edges[T_.offset[f] + kl];
    const int s = T_.edge_face[e][0] == f && T_.edge_face_local[e][0] == kl ? 1 : 0;
    const int g = T_.edge_face[e][s], kg = T_.edge_face_local[e][s];
    if (g < 0) return 0;
    const int ig = (R_ << l) - 1 - idx, n = T_.size(g);
    if (n == 4) {
      const int S = R_ << l;
      const int i = kg == 0 ? ig : kg == 1 ? S - 1 : kg == 2 ? S - 1 - ig : 0;
      const int j = kg == 0 ? 0 : kg == 1 ? ig : kg == 2 ? S - 1 : S - 1 - ig;
      nb = {first_[g], l, i, j};
      return 1;
    }
    if (l == 0) return 2;
    const int S = R_ << (l - 1);
    nb = ig < S ? Cell{first_[g] + kg, l - 1, ig, 0} : Cell{first_[g] + (kg + 1) % n, l - 1, 0, S - 1 - (ig - S)};
    return 1;
  }

  unsigned char signature(const Cell& c) const {
    unsigned char sig = 0;
    for (int s = 0; s < 4; ++s) {
      Cell nb;
      const int r = neighbour(c, s, nb);
      if (r == 2) sig |= 1 << s;
      if (r != 1) continue;
      const Node& m = patches_[nb.p].nodes[locate(nb)];
      if (m.depth == nb.d && m.child >= 0) sig |= 1 << s;
    }
    return sig;
  }

  // Splits leaf `at` of patch p, first splitting coarser neighbours (balance); new leaves and
  // neighbours whose transition sides change go to todo.
  void split(int p, int at, std::vector<Ref>& todo) {
    const Node cur = patches_[p].nodes[at];
    const Cell c{p, cur.depth, cur.i, cur.j};
    for (int s = 0; s < 4; ++s) {
      Cell nb;
      if (neighbour(c, s, nb) != 1) continue;
      const int m = locate(nb);
      if (patches_[nb.p].nodes[m].depth < nb.d) split(nb.p, m, todo);
    }
    std::vector<Node>& N = patches_[p].nodes;
    const int base = static_cast<int>(N.size());
    for (int q = 0; q < 4; ++q) {
      Node ch;
      ch.depth = cur.depth + 1;
      ch.i = 2 * cur.i + (q & 1);
      ch.j = 2 * cur.j + (q >> 1);
      ch.queued = true;
      N.push_back(ch);
      todo.push_back({p, base + q});
    }
    N[at].child = base;
    leaves_ += 3;
    for (int s = 0; s < 4; ++s) {
      Cell nb;
      if (neighbour(c, s, nb) != 1) continue;
      const int m = locate(nb);
      Node& mn = patches_[nb.p].nodes[m];
      if (mn.child < 0 && mn.depth == nb.d && !mn.queued) {
        mn.queued = true;
        todo.push_back({nb.p, m});
      }
    }
  }

  // Re-measures a leaf if it is new or its transition sides changed.
  void update(const Ref& r) {
    Node& nd = node(r);
    if (nd.child >= 0) return;
    const Cell c{r.p, nd.depth, nd.i, nd.j};
    const unsigned char sig = signature(c);
    if (nd.measured && sig == nd.sig) return;
    nd.sig = sig;
    measure(c, nd);
    nd.measured = true;
  }

  // Corner points of leaf c's polygons: a quad, or with finer sides a fan around the centre
  // through those sides' midpoints.
  static void leaf_polygons(const Cell& c, unsigned char sig, std::vector<IJ>& pts, std::vector<char>& sz) {
    const int h = 1 << (kBits - c.d), x0 = c.i * h, y0 = c.j * h, x1 = x0 + h, y1 = y0 + h, xm = x0 + h / 2,
              ym = y0 + h / 2;
    if (!sig) {
      pts.insert(pts.end(), {IJ{x0, y0}, IJ{x1, y0}, IJ{x1, y1}, IJ{x0, y1}});
      sz.push_back(4);
      return;
    }
    IJ loop[8];
    int L = 0;
    loop[L++] = {x0, y0};
    if (sig & 1) loop[L++] = {xm, y0};
    loop[L++] = {x1, y0};
    if (sig & 2) loop[L++] = {x1, ym};
    loop[L++] = {x1, y1};
    if (sig & 4) loop[L++] = {xm, y1};
    loop[L++] = {x0, y1};
    if (sig & 8) loop[L++] = {x0, ym};
    for (int a = 0; a < L; ++a) {
      pts.insert(pts.end(), {IJ{xm, ym}, loop[a], loop[(a + 1) % L]});
      sz.push_back(3);
    }
  }

  UV local_uv(int p, const IJ& q) const {
    const Patch& P = patches_[p];
    return face_uv(P.n, P.k, double(q[0]) / ONE_, double(q[1]) / ONE_);
  }

  int64_t pack(int k, int I, int J) const { return (int64_t(k) * (ONE_ + 1) + I) * (ONE_ + 1) + J; }

  // Canonical name of point (I, J) of patch p.
  Canon canon(int p, int I, int J) const {
    const Patch& P = patches_[p];
    const int n = P.n, f = P.f, k = P.k;
    if (n == 4) {
      if (J == 0) return on_edge(f, 0, I);
      if (I == ONE_) return on_edge(f, 1, J);
      if (J == ONE_) return on_edge(f, 2, ONE_ - I);
      if (I == 0) return on_edge(f, 3, ONE_ - J);
      return {2, f, pack(0, I, J)};
    }
    if (J == 0) return on_edge(f, k, I / 2);
    if (I == 0) return on_edge(f, (k + n - 1) % n, ONE_ - J / 2);
    if (I == ONE_ && J == ONE_) return {2, f, pack(0, ONE_, ONE_)};  // the centre
    if (I == ONE_) return {2, f, pack(k, ONE_, J)};                  // spoke k
    if (J == ONE_) return {2, f, pack((k + n - 1) % n, ONE_, I)};    // spoke k-1, as sub-face k-1 names it
    return {2, f, pack(k, I, J)};
  }
  // Point at position q (from corner kl, in [0, ONE_]) along face f's edge kl.
  Canon on_edge(int f, int kl, int q) const {
    const int n = T_.size(f), o = T_.offset[f];
    if (q == 0) return {0, T_.verts[o + kl], 0};
    if (q == ONE_) return {0, T_.verts[o + (kl + 1) % n], 0};
    return {1, T_.edges[o + kl], T_.fwd[o + kl] ? q : ONE_ - q};
  }

  // Where a named point is evaluated: its owning face and (u, v) there.
  void where(const Canon& c, int& f, UV& uv) const {
    if (c.kind == 2) {
      f = c.id;
      const int64_t W = int64_t(ONE_) + 1;
      const int n = T_.size(f), k = int(c.pos / (W * W)), I = int(c.pos / W % W), J = int(c.pos % W);
      uv = face_uv(n, k, double(I) / ONE_, double(J) / ONE_);
      return;
    }
    if (c.kind == 0) {
      f = T_.vertex_owner[c.id];
      const int k = T_.vertex_owner_corner[c.id], n = T_.size(f);
      const UV sq[4] = {UV{0, 0}, UV{1, 0}, UV{1, 1}, UV{0, 1}};
      uv = n == 4 ? sq[k] : face_uv(n, k, 0, 0);
      return;
    }
    f = T_.edge_owner[c.id];
    const int kl = T_.edge_owner_local[c.id], n = T_.size(f);
    const int q = T_.fwd[T_.offset[f] + kl] ? int(c.pos) : ONE_ - int(c.pos);
    const double a = double(q) / ONE_;
    if (n == 4) {
      uv = kl == 0 ? UV{a, 0} : kl == 1 ? UV{1, a} : kl == 2 ? UV{1 - a, 1} : UV{0, 1 - a};
    } else if (2 * q <= ONE_) {
      uv = face_uv(n, kl, double(2 * q) / ONE_, 0);
    } else {
      uv = face_uv(n, (kl + 1) % n, 0, double(2 * (ONE_ - q)) / ONE_);
    }
  }
  void record(Records& rec, int i, const Canon& c) const {
    int f;
    UV uv;
    where(c, f, uv);
    rec.set(i, f, uv);
  }

  // Measures leaf c's polygons (as finish() will emit them) against the limit surface.
  void measure(const Cell& c, Node& nd) const {
    std::vector<IJ> pts;
    std::vector<char> sz;
    leaf_polygons(c, nd.sig, pts, sz);
    IJ seen[9];
    Vec3 pos[9];
    int ns = 0;
    auto at = [&](const IJ& q) -> const Vec3& {
      for (int x = 0; x < ns; ++x)
        if (seen[x] == q) return pos[x];
      int f;
      UV uv;
      where(canon(c.p, q[0], q[1]), f, uv);
      seen[ns] = q;
      pos[ns] = eval_.evaluate(f, uv[0], uv[1]).P;
      return pos[ns++];
    };
    const int f = patches_[c.p].f, order = std::max(opts_.measure_samples, 2);
    DeviationSample best;
    size_t in = 0;
    for (char s : sz) {
      const IJ* q = &pts[in];
      UV u[4];
      Vec3 P[4];
      for (int a = 0; a < s; ++a) u[a] = local_uv(c.p, q[a]), P[a] = at(q[a]);
      auto tri = [&](int a, int b, int d) {
        triangle_deviation(eval_, f, P[a], P[b], P[d], u[a], u[b], u[d], order, best);
      };
      if (s == 3) {
        tri(0, 1, 2);
      } else if (opts_.primitive == TessPrimitive::Quads || split_02(P[0], P[1], P[2], P[3])) {
        tri(0, 1, 2), tri(0, 2, 3);  // Quads: measured as measure_deviation fans them
      } else {
        tri(0, 1, 3), tri(1, 2, 3);
      }
      in += s;
    }
    nd.dev = best.distance, nd.wu = best.u, nd.wv = best.v;
  }

  const BaseTopology& T_;
  const LimitEvaluator& eval_;
  const TessellateOptions& opts_;
  double tol_;
  int R_, ONE_;
  size_t leaves_ = 0;
  int rounds_ = 0;          // measure-and-split rounds so far, over all refine() calls
  std::vector<int> first_;  // per face its first patch (-1 for holes)
  std::vector<Patch> patches_;
};

}  // namespace

void build_adaptive(const Mesh& mesh, const LimitEvaluator& eval, const BaseTopology& T, const TessellateOptions& opts,
                    Tessellation& t, ProgressCounter* progress) {
  auto report = [&](size_t per_mille) {
    if (progress) progress->report(per_mille);
  };
  // Root grid: fixed, or chosen among the odd R in 1..15 (with the dyadic levels every
  // N = R 2^L, steps of at most 1/8 above N = 8): every R is refined to 4x the tolerance (the
  // probe, about a quarter of the work; triangles scale about as 1/tolerance, so the ranking
  // mostly holds), then the best probe's tree, and the second's unless the best leads by 10%
  // (all of them when the probes are under 20,000 triangles, where an R larger than the
  // probe needs is misranked), is refined on to the tolerance; the fewest triangles win. A
  // try is abandoned once it has more leaves than the best so far has triangles / 2 (probes:
  // 4x the best probe's triangles).
  std::vector<std::pair<size_t, std::unique_ptr<Quadtrees>>> tries;
  if (opts.root_grid > 0) {
    tries.push_back({0, std::make_unique<Quadtrees>(T, eval, opts, t.tolerance, opts.root_grid)});
  } else {
    size_t best = std::numeric_limits<size_t>::max();
    size_t patches = 0;  // quads one, n-gons n
    for (int f = 0; f < T.n_faces(); ++f)
      if (!T.hole[f]) patches += T.size(f) == 4 ? 1 : T.size(f);
    for (int R = 1; R <= 15; R += 2) {
      // Its roots alone (2 triangles each) already over the give-up bound: not even built
      // (on a 24,576-face sphere the roots of R = 3..15 were 1 GB of nodes to first touch).
      if (best != std::numeric_limits<size_t>::max() && 2 * patches * R * R > 4 * best) break;
      auto Q = std::make_unique<Quadtrees>(T, eval, opts, kProbe * t.tolerance, R);
      if (Q->refine(best == std::numeric_limits<size_t>::max() ? best : 4 * best) == 0) continue;
      const size_t tris = Q->triangles();
      best = std::min(best, tris);
      tries.push_back({tris, std::move(Q)});
      report(size_t(300 * (R + 1) / 16));
    }
    report(300);
    std::sort(tries.begin(), tries.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    size_t keep = best < 20000 ? tries.size() : 2;
    if (tries.size() > 1 && keep == 2 && double(tries[1].first) > 1.1 * double(tries[0].first)) keep = 1;
    tries.resize(std::min(keep, tries.size()));
  }
  Quadtrees* win = nullptr;
  size_t best_tris = std::numeric_limits<size_t>::max();
  for (size_t i = 0; i < tries.size(); ++i) {
    Quadtrees& Q = *tries[i].second;
    Q.set_tolerance(t.tolerance);
    const int rounds = Q.refine(best_tris);
    report(300 + 550 * (i + 1) / tries.size());
    if (rounds == 0) continue;
    const size_t tris = Q.triangles();
    if (tris < best_tris) win = &Q, best_tris = tris, t.passes = rounds, t.root_grid = Q.root_grid();
  }
  if (win && opts.root_grid == 0 && opts.primitive == TessPrimitive::Triangles &&
      build_strips(mesh, eval, T, opts, best_tris, t))
    return;
  win->build(mesh, t);
  t.layout = TessLayout::Quadtree;
  t.tolerance_met = t.max_deviation.distance <= t.tolerance;
}

}  // namespace subdiv::tess
