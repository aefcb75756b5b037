// limit_eval: see the header for what it is for and the methods per face.
//
// How construction got its cost (docs/BENCHMARKS.md, "Limit evaluation"): at first the
// constructor built every face's patch (hash-map half-edge twins, per-face vector
// allocations while gathering, Stam coefficients and 6 cached levels per EV patch): 3.6 us
// a face, 88 ms for the 24,576-face sphere, mostly first touch of fresh memory (2.5-10 us
// per 4 KiB page on the development VM, 0.07 ms per 2 MiB huge page). Now it is split as Bfr's factory and
// surfaces are: the constructor reads the topology straight from OpenMesh into one arena
// (huge pages when large), classifies every face from per-vertex data, and builds only what
// the classification depends on (node trees of locally refined faces, in parallel, and
// sharp B-splines); regular and Stam patches, and the Stam leaves of locally refined
// faces, are built on their face's first evaluation (FaceSlot::state),
// 1.7-2 ms for that sphere, cold or warm. The B-spline tiles of locally refined faces and
// Stam's cached sub-patches are stored in the base-aligned frame, so that their derivatives
// need no rotation and results go straight into the LimitPoint.
#include "subdiv/eval/limit_eval.h"

#include "subdiv/eval/internal/bspline_patch.h"
#include "subdiv/eval/internal/face_neighborhood.h"
#include "subdiv/eval/internal/limit_iterate.h"
#include "subdiv/eval/internal/sharp_patch.h"
#include "subdiv/refine/topology.h"
#include "subdiv/eval/internal/stam_eigen.h"
#include "subdiv/eval/internal/stam_patch.h"

#ifdef __linux__
#include <sys/mman.h>
#endif

#include <algorithm>
#include <array>
#include <atomic>
#include <cstdlib>
#include <new>
#include <stdexcept>
#include <thread>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <string>
#include <unordered_map>

#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

namespace subdiv {

using namespace patch;

LimitPoint evaluate_ev_patch(int valence, const Vec3* points, double u, double v) {
  const StamEigen& E = stam_eigen(valence);
  const StamPatch sp = make_stam_patch(E, std::vector<Vec3>(points, points + E.size));
  LimitPoint p;
  fill_limit_point(eval_stam(sp, u, v), p);
  return p;
}

namespace {

// A point of a B-spline tile stored in the base-aligned frame, at tile level `level`.
inline void bspline_point(const Vec3* cp, double s, double t, int level, LimitPoint& p) {
  fill_bspline_point(eval_bspline_patch(cp, s, t), level, p);
}

enum class NodeKind : std::uint8_t { BSpline, Stam, Split4, SplitSub, Iterate };

struct Node {
  NodeKind kind = NodeKind::BSpline;
  std::uint8_t rot = 0;   // own frame (leaves: patch frame) relative to the base axes
  std::int8_t level = 0;  // the node covers a square of side 2^-level
  double u0 = 0, v0 = 0;  // its lower left corner in the base face's (u, v)
  int data = -1;          // leaf: patch index; split: first child node
};

// Bfr's quad sub-face tiling of an n-gon: tiles per row.
int subface_udim(int n) { return n < 10 ? 2 + (n > 4) : 1 + static_cast<int>(std::sqrt(float(n - 1))); }

// One block of zeroed memory for the evaluator's arrays, so that building an evaluator
// touches as few fresh pages as possible: on Linux a 2 MiB-aligned anonymous mapping with
// MADV_HUGEPAGE when it is large (one huge-page fault instead of 512 small ones), else calloc.
class Arena {
 public:
  Arena() = default;
  // Zeroed storage of at least `bytes` (once per arena).
  void allocate(size_t bytes) {
    if (bytes == 0 || data_) return;
#ifdef __linux__
    constexpr size_t kHuge = size_t(2) << 20;
    if (bytes >= (size_t(1) << 20)) {
      const size_t size = (bytes + kHuge - 1) & ~(kHuge - 1);
      void* raw = mmap(nullptr, size + kHuge, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
      if (raw != MAP_FAILED) {
        char* r = static_cast<char*>(raw);
        char* a = reinterpret_cast<char*>((reinterpret_cast<std::uintptr_t>(r) + kHuge - 1) & ~(kHuge - 1));
        if (a > r) munmap(r, a - r);
        if (r + size + kHuge > a + size) munmap(a + size, (r + size + kHuge) - (a + size));
        madvise(a, size, MADV_HUGEPAGE);
        data_ = a;
        mapped_ = size;
        return;
      }
    }
#endif
    data_ = static_cast<char*>(std::calloc(1, bytes));
    if (!data_) throw std::bad_alloc();
  }
  Arena(const Arena&) = delete;
  Arena& operator=(const Arena&) = delete;
  ~Arena() {
#ifdef __linux__
    if (mapped_) {
      munmap(data_, mapped_);
      return;
    }
#endif
    std::free(data_);
  }
  char* data() const { return data_; }

 private:
  char* data_ = nullptr;
  size_t mapped_ = 0;
};

// Bump allocation of arrays in an Arena (64-byte aligned, zeroed).
struct ArenaLayout {
  size_t bytes = 0;
  template <class T>
  size_t add(size_t n) {
    const size_t at = (bytes + 63) & ~size_t(63);
    bytes = at + n * sizeof(T);
    return at;
  }
};

// How evaluate() reaches a face's patch.
enum class FaceKind : std::uint8_t {
  Hole,
  BSpline,  // one B-spline tile tiles[f] (smooth: built on first use; sharp: at construction)
  Stam,     // one Stam patch stam_faces[data] in frame `rot` (built on first use)
  Tree,     // node tree from nodes[data] (local refinement, built at construction)
  Iterate   // IteratedEvaluator
};

// Publication state of a lazily built patch.
enum : std::uint8_t { kUnbuilt = 0, kBuilding = 1, kReady = 2 };

struct FaceSlot {
  std::uint8_t method_ = static_cast<std::uint8_t>(FaceMethod::Iterated);
  FaceKind kind = FaceKind::Iterate;
  std::uint8_t rot = 0;
  std::atomic<std::uint8_t> state{kUnbuilt};
  int data = -1;
  FaceMethod method() const { return static_cast<FaceMethod>(method_); }
  void set(FaceMethod m, FaceKind k) {
    method_ = static_cast<std::uint8_t>(m);
    kind = k;
  }
};
static_assert(sizeof(FaceSlot) == 8, "FaceSlot is packed into the arena");

// The node tree of one locally refined face, built apart from the evaluator (faces are
// built in parallel, then appended in face order: see the constructor).
// The inputs of a Stam leaf of a locally refined face: make_stam_patch + align_cached run
// on the face's first evaluation.
struct PendingStam {
  int valence = 0;
  int rot = 0;
  std::vector<Vec3> C0;
};

// A locally refined face: its root node and its Stam leaves stam[stam_begin, stam_end).
struct TreeFace {
  int root = 0, stam_begin = 0, stam_end = 0;
};

struct TreeBuild {
  std::vector<Node> nodes{Node{}};  // nodes[0]: the face's root
  std::vector<std::array<Vec3, 16>> bspline;
  std::vector<PendingStam> stam;
  LimitEvaluator::Stats stats;  // tiles built (also by a failed attempt, as always counted)
  bool ok = false;

  // Try to make face g of T a leaf; returns false if it needs refinement first.
  bool make_leaf(const PolygonTopology& T, const std::vector<Vec3>& P, const std::vector<char>& valid, int g,
                 Node& node) {
    if (T.face_size(g) != 4) return false;
    std::vector<int> ids;
    for (int c = 0; c < 4; ++c) {
      if (!gather_corner_patch(T, T.face_offsets[g] + c, ids)) continue;
      bool all_valid = true;
      for (int i : ids) all_valid = all_valid && valid[i];
      if (!all_valid) continue;
      const int N = (static_cast<int>(ids.size()) - 8) / 2;
      node.rot = static_cast<std::uint8_t>((node.rot + c) % 4);
      if (N == 4) {
        int grid[16];
        grid_from_corner_patch(ids.data(), grid);
        // Store the grid in the base-aligned frame (aligned point (x, y) is own point
        // (xs, ys)), so that B-spline tiles need no rotation of their derivatives.
        std::array<Vec3, 16> cp;
        std::array<Vec3, 16> own;
        for (int r = 0; r < 16; ++r) own[r] = P[grid[r]];
        align_grid(node.rot, own.data(), cp.data());
        node.rot = 0;
        node.kind = NodeKind::BSpline;
        node.data = static_cast<int>(bspline.size());
        bspline.push_back(cp);
        ++stats.bspline_tiles;
      } else {
        std::vector<Vec3> C0(ids.size());
        for (size_t i = 0; i < ids.size(); ++i) C0[i] = P[ids[i]];
        node.kind = NodeKind::Stam;
        node.data = static_cast<int>(stam.size());
        stam.push_back(PendingStam{N, node.rot, std::move(C0)});  // built on first use
        ++stats.stam_tiles;
        stats.max_valence = std::max(stats.max_valence, N);
      }
      return true;
    }
    return false;
  }

  // Node for face g of T (a local topology) with the given frame; refines locally (at most
  // `budget` steps) until every piece is a B-spline or Stam patch. False on failure.
  bool build_node(const PolygonTopology& T, const std::vector<Vec3>& P, const std::vector<char>& valid, int g, int slot,
                  int budget) {
    {
      Node node = nodes[slot];
      if (make_leaf(T, P, valid, g, node)) {
        nodes[slot] = node;
        return true;
      }
    }
    if (budget == 0) return false;
    WeightRows W;
    PolygonTopology C = refine_local_topology(T, W);
    std::vector<Vec3> Q(C.n_vertices, Vec3(0, 0, 0));
    std::vector<char> cvalid(C.n_vertices, 0);
    for (int i = 0; i < C.n_vertices; ++i) {
      if (W[i].empty()) continue;
      bool all_valid = true;
      for (auto [j, w] : W[i]) {
        all_valid = all_valid && valid[j];
        Q[i] += w * P[j];
      }
      cvalid[i] = all_valid;
    }
    const int n = T.face_size(g);
    const Node parent = nodes[slot];
    const int first = static_cast<int>(nodes.size());
    nodes.resize(nodes.size() + n);
    nodes[slot].kind = n == 4 ? NodeKind::Split4 : NodeKind::SplitSub;
    nodes[slot].data = first;
    for (int k = 0; k < n; ++k) {
      Node child;
      if (n == 4) {
        const int r = (parent.rot + k) % 4;
        child.rot = static_cast<std::uint8_t>(r);
        child.level = static_cast<std::int8_t>(parent.level + 1);
        child.u0 = parent.u0 + std::ldexp(kFrames[r].cx, -(parent.level + 1));
        child.v0 = parent.v0 + std::ldexp(kFrames[r].cy, -(parent.level + 1));
      } else {  // n-gon (base level only): Bfr's sub-face k, aligned with the base axes
        const int udim = subface_udim(n);
        child.rot = 0;
        child.level = 1;
        child.u0 = k % udim;
        child.v0 = k / udim;
      }
      nodes[first + k] = child;
      if (!build_node(C, Q, cvalid, T.face_offsets[g] + k, first + k, budget - 1)) return false;
    }
    return true;
  }
};

}  // namespace

struct LimitEvaluator::Impl {
  EvalOptions opts;
  Arena arena;
  TopologyView topo;  // arrays in the arena
  const Vec3* points = nullptr;
  FaceSlot* faces = nullptr;              // per face
  std::array<Vec3, 16>* tiles = nullptr;  // per face, written when the face's tile is built
  // Lazily built Stam patches (one per FaceKind::Stam face), valence per patch.
  mutable std::vector<StamPatch> stam_faces;
  std::vector<int> stam_valence;
  // Faces refined at construction (FaceKind::Tree): node trees and B-spline leaves built
  // then, Stam leaves on the face's first evaluation.
  std::vector<TreeFace> tree_faces;
  std::vector<Node> nodes;
  std::vector<std::array<Vec3, 16>> bspline;
  mutable std::vector<StamPatch> stam;
  mutable std::vector<PendingStam> stam_pending;  // parallel to stam, emptied when built
  std::unique_ptr<IteratedEvaluator> iterated;
  Stats stats;

  // The B-spline tile of a FaceKind::BSpline face, built on first use (thread-safe).
  const Vec3* bspline_tile(int f) const {
    if (faces[f].state.load(std::memory_order_acquire) != kReady) publish(f);
    return tiles[f].data();
  }
  // The Stam patch of a FaceKind::Stam face, built on first use (thread-safe).
  const StamPatch& stam_patch(int f) const {
    if (faces[f].state.load(std::memory_order_acquire) != kReady) publish(f);
    return stam_faces[faces[f].data];
  }

  // Build face f's patch once: the thread that wins the kUnbuilt -> kBuilding exchange
  // builds it and publishes kReady (release); others wait for that.
  void publish(int f) const {
    std::atomic<std::uint8_t>& st = faces[f].state;
    for (;;) {
      std::uint8_t s = st.load(std::memory_order_acquire);
      if (s == kReady) return;
      if (s == kUnbuilt && st.compare_exchange_strong(s, kBuilding, std::memory_order_acquire)) {
        try {
          build(f);
        } catch (...) {
          st.store(kUnbuilt, std::memory_order_release);
          throw;
        }
        st.store(kReady, std::memory_order_release);
        return;
      }
      std::this_thread::yield();
    }
  }

  // The patch of a face that the constructor classified as BSpline (smooth) or Stam: the
  // same points and frame as the eager build had (make_leaf on the base topology).
  void build(int f) const {
    const FaceSlot& slot = faces[f];
    if (slot.kind == FaceKind::Tree) {
      const TreeFace& tf = tree_faces[slot.data];
      for (int i = tf.stam_begin; i < tf.stam_end; ++i) {
        PendingStam& ps = stam_pending[i];
        StamPatch sp = make_stam_patch(stam_eigen(ps.valence), ps.C0);
        align_cached(sp, ps.rot);
        stam[i] = std::move(sp);
        ps.C0 = {};
      }
      return;
    }
    const int h0 = topo.face_offsets[f] + slot.rot;
    if (slot.kind == FaceKind::BSpline) {
      int grid[16];
      if (!gather_regular_grid(topo, h0, grid)) throw std::logic_error("limit_eval: regular face " + std::to_string(f));
      std::array<Vec3, 16>& cp = tiles[f];
      for (int r = 0; r < 16; ++r) cp[r] = points[grid[r]];  // rot 0: the aligned frame
      return;
    }
    std::vector<int> ids;
    if (!gather_corner_patch(topo, h0, ids)) throw std::logic_error("limit_eval: Stam face " + std::to_string(f));
    std::vector<Vec3> C0(ids.size());
    for (size_t i = 0; i < ids.size(); ++i) C0[i] = points[ids[i]];
    StamPatch sp = make_stam_patch(stam_eigen(stam_valence[slot.data]), C0);
    align_cached(sp, slot.rot);
    stam_faces[slot.data] = std::move(sp);
  }
};

namespace {

struct SharpEdges {
  std::unordered_map<std::uint64_t, double> by_pair;
  static std::uint64_t key(int a, int b) {
    if (a > b) std::swap(a, b);
    return (static_cast<std::uint64_t>(a) << 32) | static_cast<std::uint32_t>(b);
  }
};

}  // namespace

LimitEvaluator::LimitEvaluator(const Mesh& mesh, const EvalOptions& opts) : impl_(std::make_unique<Impl>()) {
  Impl& I = *impl_;
  I.opts = opts;
  const PolyMesh& M = mesh.poly;
  const int F = static_cast<int>(M.n_faces()), V = static_cast<int>(M.n_vertices());
  const int HE = static_cast<int>(M.n_halfedges());
  const int H = HE;  // face corners: at most the half-edges (all of them on a closed mesh)

  // Everything per face, vertex and corner in one arena; the tiles last (touched lazily).
  ArenaLayout lay;
  const size_t at_offsets = lay.add<int>(F + 1), at_verts = lay.add<int>(H), at_face_of = lay.add<int>(H),
               at_twin = lay.add<int>(H), at_points = lay.add<Vec3>(V), at_faces = lay.add<FaceSlot>(F),
               at_vinfo = lay.add<int>(V), at_vout = lay.add<int>(V), at_heh = lay.add<int>(HE),
               at_tiles = lay.add<std::array<Vec3, 16>>(F);
  I.arena.allocate(lay.bytes);
  char* base = I.arena.data();
  int* offsets = reinterpret_cast<int*>(base + at_offsets);
  int* fverts = reinterpret_cast<int*>(base + at_verts);
  int* face_of = reinterpret_cast<int*>(base + at_face_of);
  int* twin = reinterpret_cast<int*>(base + at_twin);
  int* vinfo = reinterpret_cast<int*>(base + at_vinfo);  // scratch: see below
  int* vout = reinterpret_cast<int*>(base + at_vout);    // scratch: a corner at each vertex, -1 none
  int* slot_of = reinterpret_cast<int*>(base + at_heh);  // scratch: corner of each OpenMesh half-edge
  Vec3* points = reinterpret_cast<Vec3*>(base + at_points);
  I.faces = reinterpret_cast<FaceSlot*>(base + at_faces);
  for (int f = 0; f < F; ++f) new (I.faces + f) FaceSlot;
  I.tiles = reinterpret_cast<std::array<Vec3, 16>*>(base + at_tiles);

  // Topology straight from the half-edges, in topology_of()'s order (face f's corner k is
  // the k-th vertex of fv_ccw_range(f), which is to_vertex of the k-th half-edge from
  // halfedge_handle(f); the corner's half-edge leaves it, i.e. is the next one).
  std::memcpy(static_cast<void*>(points), M.points(), sizeof(Vec3) * V);
  std::fill(vout, vout + V, -1);
  {
    int h = 0;
    for (int f = 0; f < F; ++f) {
      offsets[f] = h;
      const auto h0 = M.halfedge_handle(M.face_handle(f));
      auto e = h0;
      do {
        const int v = M.to_vertex_handle(e).idx();
        fverts[h] = v;
        face_of[h] = f;
        if (vout[v] < 0) vout[v] = h;
        e = M.next_halfedge_handle(e);
        slot_of[e.idx()] = h;
        ++h;
      } while (e != h0);
    }
    offsets[F] = h;
    for (int f = 0; f < F; ++f) {
      const auto h0 = M.halfedge_handle(M.face_handle(f));
      auto e = h0;
      do {
        e = M.next_halfedge_handle(e);
        const auto o = M.opposite_halfedge_handle(e);
        twin[slot_of[e.idx()]] = M.is_boundary(o) ? -1 : slot_of[o.idx()];
      } while (e != h0);
    }
  }
  I.points = points;
  I.topo.n_vertices = V;
  I.topo.face_count = F;
  I.topo.face_offsets = offsets;
  I.topo.face_verts = fverts;
  I.topo.face_of = face_of;
  I.topo.twin = twin;
  const TopologyView& T = I.topo;

  SharpEdges sharp;
  for (auto e : M.edges()) {
    const double s = e.idx() < static_cast<int>(mesh.edge_sharpness.size()) ? mesh.edge_sharpness[e.idx()] : 0.0;
    if (s > 0) {
      auto h = M.halfedge_handle(e, 0);
      sharp.by_pair[SharpEdges::key(M.from_vertex_handle(h).idx(), M.to_vertex_handle(h).idx())] = s;
    }
  }
  auto vertex_sharp = [&](int v) {
    return v < static_cast<int>(mesh.vertex_sharpness.size()) && mesh.vertex_sharpness[v] > 0;
  };
  auto is_hole = [&](int f) { return f < static_cast<int>(mesh.face_hole.size()) && mesh.face_hole[f]; };
  const bool smooth_tris = mesh.triangle_subdivision == TriangleSubdivision::Smooth;

  // Faces whose corners are smooth interior vertices get exact patches: every face around
  // each corner present and not a hole, no sharp edge at a corner, no sharp corner vertex,
  // interior valence >= 3. (Tags further out do not change the limit over the face: its
  // patches only use the points of the faces around its corners, refined by the smooth
  // rules at the corners.) Per vertex once: vinfo = -1 if not smooth, else the valence if
  // every face around it is a quad (what gather_corner_patch needs at a patch corner), else 0.
  const bool any_sharp_edge = !sharp.by_pair.empty();
  for (int v = 0; v < V; ++v) {
    const int h = vout[v];
    int info = -1;
    if (h >= 0 && !vertex_sharp(v)) {  // one walk: interior_valence() and the ring's tags
      bool smooth = true, quads = true;
      int n = 0, g = h;
      do {
        const int ff = T.face_of[g];
        const int size = T.face_size(ff);
        quads = quads && size == 4;
        smooth = smooth && !is_hole(ff) && !(smooth_tris && size == 3) &&
                 !(any_sharp_edge && sharp.by_pair.count(SharpEdges::key(T.from(g), T.to(g))));
        g = T.rotate_ccw(g);
        ++n;
      } while (g >= 0 && g != h && n <= 100000);
      if (g == h && n >= 3 && smooth) info = quads && n <= 100000 ? n : 0;
    }
    vinfo[v] = info;
  }

  std::vector<int> iterated_faces, tree_faces;
  // Faces at boundaries and sharp features: regular ones are B-splines with phantom points.
  Level lbase;
  VertexFaces base_vf;
  bool base_built = false;
  for (int f = 0; f < F; ++f) {
    FaceSlot& slot = I.faces[f];
    if (is_hole(f)) {
      slot.set(FaceMethod::Hole, FaceKind::Hole);
      ++I.stats.hole_faces;
      continue;
    }
    const int b = offsets[f], n = offsets[f + 1] - b;
    bool smooth = true;
    for (int k = 0; k < n; ++k) smooth = smooth && vinfo[fverts[b + k]] >= 0;
    if (!smooth) {
      if (n == 4) {
        if (!base_built) {
          lbase = level_from_mesh(mesh);
          base_vf.build(lbase);
          base_built = true;
        }
        if (regular_sharp_grid(lbase, base_vf, f, points, I.tiles[f])) {
          slot.set(FaceMethod::Regular, FaceKind::BSpline);
          slot.state.store(kReady, std::memory_order_relaxed);
          ++I.stats.regular_faces;
          ++I.stats.sharp_regular_faces;
          ++I.stats.bspline_tiles;
          continue;
        }
      }
      slot.set(FaceMethod::Iterated, FaceKind::Iterate);
      iterated_faces.push_back(f);
      continue;
    }
    if (n == 4) {
      // One closed-form patch iff at most one corner is not regular (valence 4, all quads)
      // and that one has only quads around it: make_leaf's first corner whose
      // gather_corner_patch succeeds.
      int irregular = 0, ev = 0;
      for (int k = 0; k < 4; ++k)
        if (vinfo[fverts[b + k]] != 4) {
          ++irregular;
          ev = k;
        }
      if (irregular == 0) {
        slot.set(FaceMethod::Regular, FaceKind::BSpline);
        ++I.stats.regular_faces;
        ++I.stats.bspline_tiles;
        continue;
      }
      const int N = vinfo[fverts[b + ev]];
      if (irregular == 1 && N >= 3) {
        slot.set(FaceMethod::Stam, FaceKind::Stam);
        slot.rot = static_cast<std::uint8_t>(ev);
        slot.data = static_cast<int>(I.stam_valence.size());
        I.stam_valence.push_back(N);
        ++I.stats.stam_faces;
        ++I.stats.stam_tiles;
        I.stats.max_valence = std::max(I.stats.max_valence, N);
        continue;
      }
    }
    // Local refinement (one to three steps) into B-spline and Stam tiles, at construction
    // (after this loop).
    tree_faces.push_back(f);
  }

  // The locally refined faces, each on its own (in parallel when there are many), then
  // appended in face order: the same nodes and tiles as building them one after another.
  std::vector<TreeBuild> trees(tree_faces.size());
  auto build_tree = [&](size_t i) {
    std::vector<int> l2g;
    PolygonTopology local = vertex_ring_faces(T, tree_faces[i], l2g);
    std::vector<Vec3> lp(l2g.size());
    for (size_t j = 0; j < l2g.size(); ++j) lp[j] = points[l2g[j]];
    std::vector<char> lvalid(l2g.size(), 1);
    trees[i].ok = trees[i].build_node(local, lp, lvalid, 0, 0, 3);
  };
  if (tree_faces.size() >= 32) {
    tbb::this_task_arena::isolate(
        [&] { tbb::parallel_for(size_t(0), tree_faces.size(), [&](size_t i) { build_tree(i); }); });
  } else {
    for (size_t i = 0; i < tree_faces.size(); ++i) build_tree(i);
  }
  for (size_t i = 0; i < tree_faces.size(); ++i) {
    TreeBuild& t = trees[i];
    FaceSlot& slot = I.faces[tree_faces[i]];
    I.stats.bspline_tiles += t.stats.bspline_tiles;
    I.stats.stam_tiles += t.stats.stam_tiles;
    I.stats.max_valence = std::max(I.stats.max_valence, t.stats.max_valence);
    if (!t.ok) {  // fall back
      slot.set(FaceMethod::Iterated, FaceKind::Iterate);
      iterated_faces.push_back(tree_faces[i]);
      continue;
    }
    const int node0 = static_cast<int>(I.nodes.size()), bs0 = static_cast<int>(I.bspline.size()),
              st0 = static_cast<int>(I.stam_pending.size());
    for (Node n : t.nodes) {
      n.data += n.kind == NodeKind::BSpline ? bs0 : n.kind == NodeKind::Stam ? st0 : node0;
      I.nodes.push_back(n);
    }
    I.bspline.insert(I.bspline.end(), t.bspline.begin(), t.bspline.end());
    for (PendingStam& ps : t.stam) I.stam_pending.push_back(std::move(ps));
    slot.set(FaceMethod::LocalRefined, FaceKind::Tree);
    slot.data = static_cast<int>(I.tree_faces.size());
    I.tree_faces.push_back(TreeFace{node0, st0, static_cast<int>(I.stam_pending.size())});
    if (t.stam.empty()) slot.state.store(kReady, std::memory_order_relaxed);
    ++I.stats.local_refined_faces;
    t = TreeBuild{};
  }
  I.stam_faces.resize(I.stam_valence.size());
  I.stam.resize(I.stam_pending.size());
  I.stats.iterated_faces = static_cast<int>(iterated_faces.size());
  if (!iterated_faces.empty() && opts.allow_iteration)
    I.iterated = std::make_unique<IteratedEvaluator>(mesh, opts.max_iteration_depth);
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
