// limit_eval_impl: the inside of LimitEvaluator (limit_eval.h), shared by its construction
// (limit_eval_build.cpp: topology analysis, face classification, the node trees of locally
// refined faces) and its evaluation (limit_eval.cpp: per-face patches built on first use,
// thread-safe, and the evaluation paths). Not part of the public API.
#pragma once

#include "subdiv/eval/limit_eval.h"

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
namespace internal {

using namespace patch;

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
inline int subface_udim(int n) { return n < 10 ? 2 + (n > 4) : 1 + static_cast<int>(std::sqrt(float(n - 1))); }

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

// Infinitely or semi-sharp edges by vertex pair (the constructor's classification).
struct SharpEdgeSet {
  std::unordered_map<std::uint64_t, double> by_pair;
  static std::uint64_t key(int a, int b) {
    if (a > b) std::swap(a, b);
    return (static_cast<std::uint64_t>(a) << 32) | static_cast<std::uint32_t>(b);
  }
};

// Per-vertex scratch of the construction, in the arena.
struct Scratch {
  int* vinfo = nullptr;  // -1 not smooth, 0 smooth with a non-quad around, else the valence
  int* vout = nullptr;   // a corner at each vertex, -1 none
};

}  // namespace internal

using namespace internal;  // NOLINT: the Impl below is built from these

struct LimitEvaluator::Impl {
  // Construction steps (limit_eval_build.cpp), in the constructor's order.
  Scratch read_topology(const Mesh& mesh);
  void classify_vertices(const Mesh& mesh, const Scratch& scratch, const SharpEdgeSet& sharp) const;
  void classify_faces(const Mesh& mesh, const Scratch& scratch, std::vector<int>& iterated_faces,
                      std::vector<int>& refined_faces);
  void build_trees(const std::vector<int>& refined_faces, std::vector<int>& iterated_faces);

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

}  // namespace subdiv
