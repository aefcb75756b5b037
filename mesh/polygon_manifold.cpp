#include "mesh/polygon_manifold.h"

#include "mesh/line_reader.h"

#include <algorithm>
#include <cstdint>
#include <numeric>
#include <set>

namespace subdiv {
namespace {

// Corner k of the flat face_vertices list is the start of the side (edge) k -> next(k).
struct Corners {
  std::vector<int> face, next;
  explicit Corners(const Polygons& p) : face(p.face_vertices.size()), next(p.face_vertices.size()) {
    for (size_t f = 0; f < p.n_faces(); ++f)
      for (int k = p.face_offsets[f]; k < p.face_offsets[f + 1]; ++k) {
        face[k] = static_cast<int>(f);
        next[k] = k + 1 < p.face_offsets[f + 1] ? k + 1 : p.face_offsets[f];
      }
  }
};

struct UnionFind {
  std::vector<int> parent;
  explicit UnionFind(size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0); }
  int find(int x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  }
  void join(int a, int b) {
    a = find(a), b = find(b);
    if (a != b) parent[std::max(a, b)] = std::min(a, b);  // root = earliest corner
  }
};

int repeated_vertex(const Polygons& p, size_t f) {
  std::vector<int> vs(p.face_vertices.begin() + p.face_offsets[f], p.face_vertices.begin() + p.face_offsets[f + 1]);
  std::sort(vs.begin(), vs.end());
  auto it = std::adjacent_find(vs.begin(), vs.end());
  return it == vs.end() ? -1 : *it;
}

// Glue sides into manifold pairs: per undirected edge the i-th side in one direction (in
// file order) is the partner of the i-th side in the other; sides left over stay unglued.
// `on_edge(sides, pairs)` sees each edge that is not plain manifold: used by more than
// two faces or twice in the same direction.
template <class OnEdge>
std::vector<int> glue_sides(const Polygons& p, const Corners& c, OnEdge on_edge) {
  // Sides in the order of (smaller vertex, larger vertex, corner): a counting sort by the smaller
  // vertex, then a stable sort of each (short) bucket by the larger one; the same order a sort of
  // 64-bit keys gave, in linear time (that sort was a quarter of reading a 190k-face PLY).
  const size_t n = p.face_vertices.size(), nv = p.points.size();
  auto ends = [&](size_t k) {
    const std::uint32_t a = static_cast<std::uint32_t>(p.face_vertices[k]);
    const std::uint32_t b = static_cast<std::uint32_t>(p.face_vertices[c.next[k]]);
    return std::pair<std::uint32_t, std::uint32_t>(std::min(a, b), std::max(a, b));
  };
  std::vector<std::uint32_t> offset(nv + 1, 0);
  for (size_t k = 0; k < n; ++k) ++offset[ends(k).first + 1];
  for (size_t v = 0; v < nv; ++v) offset[v + 1] += offset[v];
  std::vector<std::pair<std::uint32_t, int>> sides(n);  // (larger vertex, corner)
  {
    std::vector<std::uint32_t> fill(offset.begin(), offset.end() - 1);
    for (size_t k = 0; k < n; ++k) {
      const auto [lo, hi] = ends(k);
      sides[fill[lo]++] = {hi, static_cast<int>(k)};
    }
  }
  for (size_t v = 0; v < nv; ++v)
    std::stable_sort(sides.begin() + offset[v], sides.begin() + offset[v + 1],
                     [](const auto& x, const auto& y) { return x.first < y.first; });
  std::vector<int> partner(n, -1);
  std::vector<int> group, fwd, bwd;
  for (size_t i = 0; i < n;) {
    size_t j = i;
    group.clear();
    const std::uint32_t lo = ends(static_cast<size_t>(sides[i].second)).first;
    while (j < n && sides[j].first == sides[i].first && ends(static_cast<size_t>(sides[j].second)).first == lo)
      group.push_back(sides[j++].second);
    fwd.clear(), bwd.clear();
    for (int k : group) (p.face_vertices[k] < p.face_vertices[c.next[k]] ? fwd : bwd).push_back(k);
    const size_t pairs = std::min(fwd.size(), bwd.size());
    for (size_t q = 0; q < pairs; ++q) partner[fwd[q]] = bwd[q], partner[bwd[q]] = fwd[q];
    if (group.size() > 2 || (group.size() == 2 && pairs == 0)) on_edge(group, static_cast<int>(pairs));
    i = j;
  }
  return partner;
}

// Corners around a vertex that face each other across a glued side are in one fan.
void join_fans(const Corners& c, const std::vector<int>& partner, UnionFind& uf) {
  for (size_t k = 0; k < partner.size(); ++k) {
    int m = partner[k];
    if (m < static_cast<int>(k)) continue;
    uf.join(static_cast<int>(k), c.next[m]);
    uf.join(c.next[k], m);
  }
}

// Per vertex, the root corners of its fans in order of first appearance.
std::vector<std::vector<int>> vertex_fans(const Polygons& p, const Corners& c, const std::vector<int>& partner,
                                          UnionFind& uf) {
  join_fans(c, partner, uf);
  std::vector<std::vector<int>> fans(p.points.size());
  for (size_t k = 0; k < p.face_vertices.size(); ++k) {
    auto& list = fans[p.face_vertices[k]];
    int root = uf.find(static_cast<int>(k));
    if (std::find(list.begin(), list.end(), root) == list.end()) list.push_back(root);
  }
  return fans;
}

// Reports repairs, a few in detail per kind, then how many more.
struct RepairLog {
  const std::string& name;
  const std::function<void(const std::string&)>& warn;
  int counts[3] = {0, 0, 0};
  static constexpr int kDetailed = 5;
  void add(int kind, int line, const std::string& msg) {
    if (++counts[kind] <= kDetailed && warn) warn(name + ":" + std::to_string(line) + ": " + msg);
  }
  void summary() {
    static const char* what[3] = {"faces repeating a vertex", "non-manifold edges", "non-manifold vertices"};
    for (int i = 0; i < 3; ++i)
      if (counts[i] > kDetailed && warn)
        warn(name + ": " + std::to_string(counts[i]) + " " + what[i] + " repaired in all (" +
             std::to_string(counts[i] - kDetailed) + " not listed)");
  }
};

std::string edge_text(int a, int b) { return std::to_string(a) + "-" + std::to_string(b); }

}  // namespace

std::string ManifoldProblem::message() const {
  switch (kind) {
    case Kind::RepeatedVertex:
      return "face repeats vertex " + std::to_string(a) + " (0-based)";
    case Kind::NonManifoldEdge:
      return "non-manifold edge " + edge_text(a, b) + " (0-based vertices) is used by " + std::to_string(count) +
             " faces";
    case Kind::InconsistentOrientation:
      return "edge " + edge_text(a, b) +
             " (0-based vertices) is used twice in the same direction: inconsistent face orientation";
    case Kind::NonManifoldVertex:
      return "non-manifold vertex " + std::to_string(a) + " (0-based): its faces form " + std::to_string(count) +
             " separate fans";
  }
  return {};
}

std::optional<ManifoldProblem> find_manifold_problem(const Polygons& p) {
  std::optional<ManifoldProblem> best;
  auto consider = [&](const ManifoldProblem& q) {
    if (!best || q.face < best->face) best = q;
  };
  for (size_t f = 0; f < p.n_faces(); ++f) {
    int v = repeated_vertex(p, f);
    if (v >= 0) {
      consider({ManifoldProblem::Kind::RepeatedVertex, static_cast<int>(f), v, -1, 0});
      break;
    }
  }
  if (best) return best;  // later checks assume simple faces
  Corners c(p);
  auto partner = glue_sides(p, c, [&](const std::vector<int>& group, int) {
    int k = group.size() > 2 ? group[2] : group[1];
    int a = p.face_vertices[k], b = p.face_vertices[c.next[k]];
    if (group.size() > 2)
      consider({ManifoldProblem::Kind::NonManifoldEdge, c.face[k], std::min(a, b), std::max(a, b),
                static_cast<int>(group.size())});
    else
      consider({ManifoldProblem::Kind::InconsistentOrientation, c.face[k], a, b, 2});
  });
  if (best) return best;
  // Fans: corners joined across glued sides. Only a vertex with a second fan needs the
  // full list (count and first face of the second fan), which is rare.
  UnionFind uf(p.face_vertices.size());
  join_fans(c, partner, uf);
  std::vector<int> first_root(p.points.size(), -1);
  for (size_t k = 0; k < p.face_vertices.size(); ++k) {
    const int v = p.face_vertices[k], root = uf.find(static_cast<int>(k));
    if (first_root[v] < 0)
      first_root[v] = root;
    else if (root != first_root[v] && (!best || c.face[k] < best->face)) {
      std::set<int> roots;
      for (size_t j = 0; j < p.face_vertices.size(); ++j)
        if (p.face_vertices[j] == v) roots.insert(uf.find(static_cast<int>(j)));
      consider({ManifoldProblem::Kind::NonManifoldVertex, c.face[k], v, -1, static_cast<int>(roots.size())});
    }
  }
  return best;
}

ManifoldRepair make_manifold(Polygons& p, const std::string& name,
                             const std::function<void(const std::string&)>& warn) {
  RepairLog log{name, warn};
  ManifoldRepair rep;
  // 1. Faces repeating a vertex.
  Polygons q;
  q.points = p.points;
  std::vector<int> lines;
  std::vector<int> loop, stack;
  for (size_t f = 0; f < p.n_faces(); ++f) {
    const int line = p.face_line(f);
    auto emit = [&](const std::vector<int>& vs) {
      q.add_face(vs.data(), static_cast<int>(vs.size()));
      rep.face_origin.push_back(static_cast<int>(f));
      lines.push_back(line);
    };
    std::vector<int> vs(p.face_vertices.begin() + p.face_offsets[f], p.face_vertices.begin() + p.face_offsets[f + 1]);
    int rv = repeated_vertex(p, f);
    if (rv < 0) {
      emit(vs);
      continue;
    }
    std::vector<int> simple;  // drop consecutive repeats (cyclically)
    for (int v : vs)
      if (simple.empty() || simple.back() != v) simple.push_back(v);
    while (simple.size() > 1 && simple.front() == simple.back()) simple.pop_back();
    // Split at non-consecutive repeats into loops.
    std::vector<std::vector<int>> loops;
    stack.clear();
    for (int v : simple) {
      auto it = std::find(stack.begin(), stack.end(), v);
      if (it != stack.end()) {
        loops.emplace_back(it, stack.end());
        stack.erase(it + 1, stack.end());
      } else {
        stack.push_back(v);
      }
    }
    loops.push_back(stack);
    int kept = 0;
    for (auto& l : loops)
      if (l.size() >= 3) {
        emit(l);
        ++kept;
      }
    std::string what = kept == 0           ? "degenerate face dropped"
                       : loops.size() == 1 ? "repeated corner dropped, " + std::to_string(vs.size()) + " -> " +
                                                 std::to_string(simple.size()) + " vertices"
                                           : "face split into " + std::to_string(kept) + " faces at the repeats";
    log.add(0, line, "face repeats vertex " + std::to_string(rv) + " (0-based): " + what);
  }
  q.lines.faces = lines;
  // 2. Glue edges, cutting faces off non-manifold / inconsistently used edges.
  Corners c(q);
  auto partner = glue_sides(q, c, [&](const std::vector<int>& group, int pairs) {
    int k = group.size() > 2 ? group[2] : group[1];
    int a = q.face_vertices[k], b = q.face_vertices[c.next[k]];
    int cut = static_cast<int>(group.size()) - 2 * pairs;
    log.add(1, lines[c.face[k]],
            (group.size() > 2 ? "non-manifold edge " + edge_text(std::min(a, b), std::max(a, b)) + " used by " +
                                    std::to_string(group.size()) + " faces"
                              : "edge " + edge_text(a, b) + " used twice in the same direction") +
                ": " + std::to_string(pairs) + " pair(s) of faces kept glued, " + std::to_string(cut) +
                " face(s) keep it as a boundary edge");
  });
  // 3. One vertex per fan.
  UnionFind uf(q.face_vertices.size());
  auto fans = vertex_fans(q, c, partner, uf);
  const int n_in = static_cast<int>(q.points.size());
  rep.vertex_origin.resize(n_in);
  std::iota(rep.vertex_origin.begin(), rep.vertex_origin.end(), 0);
  std::vector<int> fan_vertex(q.face_vertices.size(), -1);  // by root corner
  for (int v = 0; v < n_in; ++v) {
    const auto& list = fans[v];
    for (size_t i = 0; i < list.size(); ++i) {
      if (i == 0) {
        fan_vertex[list[i]] = v;
        continue;
      }
      fan_vertex[list[i]] = static_cast<int>(q.points.size());
      q.points.push_back(q.points[v]);
      rep.vertex_origin.push_back(v);
    }
    if (list.size() > 1)
      log.add(2, lines[c.face[list[1]]],
              "non-manifold vertex " + std::to_string(v) + " (0-based) with " + std::to_string(list.size()) +
                  " fans of faces: split into " + std::to_string(list.size()) + " vertices (new " +
                  std::to_string(q.points.size() - list.size() + 1) + ".." + std::to_string(q.points.size() - 1) + ")");
  }
  for (size_t k = 0; k < q.face_vertices.size(); ++k) q.face_vertices[k] = fan_vertex[uf.find(static_cast<int>(k))];
  log.summary();
  rep.changes = log.counts[0] + log.counts[1] + log.counts[2];
  if (auto problem = find_manifold_problem(q))
    throw mesh_error(name, q.face_line(problem->face), "could not be made manifold: " + problem->message());
  // Keep the tags and options; build_mesh maps them through the origins.
  q.creases = std::move(p.creases);
  q.corners = std::move(p.corners);
  q.holes = std::move(p.holes);
  q.lines.creases = std::move(p.lines.creases);
  q.lines.corners = std::move(p.lines.corners);
  q.lines.holes = std::move(p.lines.holes);
  q.boundary = p.boundary;
  q.crease_method = p.crease_method;
  q.triangle_subdivision = p.triangle_subdivision;
  q.boundary_tag_given = p.boundary_tag_given;
  p = std::move(q);
  return rep;
}

}  // namespace subdiv
