// limit_eval_build: LimitEvaluator's constructor, the factory half of the Bfr-like split
// (topology analysis and face classification; limit_eval.cpp builds the patches on first use).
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
#include "subdiv/eval/internal/limit_eval_impl.h"

namespace subdiv {

using namespace internal;

// Topology straight from OpenMesh into the arena; returns the per-vertex scratch arrays.
Scratch LimitEvaluator::Impl::read_topology(const Mesh& mesh) {
  Impl& I = *this;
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
  Vec3* arena_points = reinterpret_cast<Vec3*>(base + at_points);
  I.faces = reinterpret_cast<FaceSlot*>(base + at_faces);
  for (int f = 0; f < F; ++f) new (I.faces + f) FaceSlot;
  I.tiles = reinterpret_cast<std::array<Vec3, 16>*>(base + at_tiles);

  // Topology straight from the half-edges, in topology_of()'s order (face f's corner k is
  // the k-th vertex of fv_ccw_range(f), which is to_vertex of the k-th half-edge from
  // halfedge_handle(f); the corner's half-edge leaves it, i.e. is the next one).
  std::memcpy(static_cast<void*>(arena_points), M.points(), sizeof(Vec3) * V);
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
  I.points = arena_points;
  I.topo.n_vertices = V;
  I.topo.face_count = F;
  I.topo.face_offsets = offsets;
  I.topo.face_verts = fverts;
  I.topo.face_of = face_of;
  I.topo.twin = twin;

  return Scratch{vinfo, vout};
}

// Per vertex once (see the comment inside): -1 not smooth, 0 smooth with a non-quad around, or
// the valence of a smooth all-quad vertex.
void LimitEvaluator::Impl::classify_vertices(const Mesh& mesh, const Scratch& scratch,
                                             const SharpEdgeSet& sharp) const {
  const PolyMesh& M = mesh.poly;
  const int V = static_cast<int>(M.n_vertices());
  const TopologyView& T = topo;
  int* vinfo = scratch.vinfo;
  const int* vout = scratch.vout;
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
                 !(any_sharp_edge && sharp.by_pair.count(SharpEdgeSet::key(T.from(g), T.to(g))));
        g = T.rotate_ccw(g);
        ++n;
      } while (g >= 0 && g != h && n <= 100000);
      if (g == h && n >= 3 && smooth) info = quads && n <= 100000 ? n : 0;
    }
    vinfo[v] = info;
  }
}

// Each face's method: hole, sharp B-spline (built now), regular or Stam (built on first use),
// locally refined (`tree`, built by build_trees) or iterated.
void LimitEvaluator::Impl::classify_faces(const Mesh& mesh, const Scratch& scratch, std::vector<int>& iterated_faces,
                                          std::vector<int>& refined_faces) {
  Impl& I = *this;
  const int F = static_cast<int>(mesh.poly.n_faces());
  const int* offsets = topo.face_offsets;
  const int* fverts = topo.face_verts;
  const int* vinfo = scratch.vinfo;
  auto is_hole = [&](int f) { return f < static_cast<int>(mesh.face_hole.size()) && mesh.face_hole[f]; };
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
    refined_faces.push_back(f);
  }
}

// The locally refined faces, built now (whether refinement succeeds decides their method).
void LimitEvaluator::Impl::build_trees(const std::vector<int>& refined_faces, std::vector<int>& iterated_faces) {
  Impl& I = *this;
  const TopologyView& T = topo;
  // The locally refined faces, each on its own (in parallel when there are many), then
  // appended in face order: the same nodes and tiles as building them one after another.
  std::vector<TreeBuild> trees(refined_faces.size());
  auto build_tree = [&](size_t i) {
    std::vector<int> l2g;
    PolygonTopology local = vertex_ring_faces(T, refined_faces[i], l2g);
    std::vector<Vec3> lp(l2g.size());
    for (size_t j = 0; j < l2g.size(); ++j) lp[j] = points[l2g[j]];
    std::vector<char> lvalid(l2g.size(), 1);
    trees[i].ok = trees[i].build_node(local, lp, lvalid, 0, 0, 3);
  };
  if (refined_faces.size() >= 32) {
    tbb::this_task_arena::isolate(
        [&] { tbb::parallel_for(size_t(0), refined_faces.size(), [&](size_t i) { build_tree(i); }); });
  } else {
    for (size_t i = 0; i < refined_faces.size(); ++i) build_tree(i);
  }
  for (size_t i = 0; i < refined_faces.size(); ++i) {
    TreeBuild& t = trees[i];
    FaceSlot& slot = I.faces[refined_faces[i]];
    I.stats.bspline_tiles += t.stats.bspline_tiles;
    I.stats.stam_tiles += t.stats.stam_tiles;
    I.stats.max_valence = std::max(I.stats.max_valence, t.stats.max_valence);
    if (!t.ok) {  // fall back
      slot.set(FaceMethod::Iterated, FaceKind::Iterate);
      iterated_faces.push_back(refined_faces[i]);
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
}

LimitEvaluator::LimitEvaluator(const Mesh& mesh, const EvalOptions& opts) : impl_(std::make_unique<Impl>()) {
  Impl& I = *impl_;
  I.opts = opts;
  const Scratch scratch = I.read_topology(mesh);
  SharpEdgeSet sharp;
  const PolyMesh& M = mesh.poly;
  for (auto e : M.edges()) {
    const double s = e.idx() < static_cast<int>(mesh.edge_sharpness.size()) ? mesh.edge_sharpness[e.idx()] : 0.0;
    if (s > 0) {
      auto h = M.halfedge_handle(e, 0);
      sharp.by_pair[SharpEdgeSet::key(M.from_vertex_handle(h).idx(), M.to_vertex_handle(h).idx())] = s;
    }
  }
  I.classify_vertices(mesh, scratch, sharp);
  std::vector<int> iterated_faces, refined_faces;
  I.classify_faces(mesh, scratch, iterated_faces, refined_faces);
  I.build_trees(refined_faces, iterated_faces);
  I.stam_faces.resize(I.stam_valence.size());
  I.stam.resize(I.stam_pending.size());
  I.stats.iterated_faces = static_cast<int>(iterated_faces.size());
  if (!iterated_faces.empty() && opts.allow_iteration)
    I.iterated = std::make_unique<IteratedEvaluator>(mesh, opts.max_iteration_depth);
}

}  // namespace subdiv
