// refine: uniform Catmull-Clark refinement, our own implementation, matching OpenSubdiv
// Far (TopologyRefiner::RefineUniform + PrimvarRefiner::Interpolate) for the options the
// mesh's tags ask for: n-gons, boundary interpolation, infinitely sharp and semi-sharp
// creases (uniform and Chaikin), corners, holes.
//
// Vertex order follows Far's: each level lists the child vertices of the parent's vertices
// (same index), then of its faces, then of its edges; faces by parent face and corner. So vertex i
// of our level K is vertex i of Far's level K.
#pragma once

#include "mesh/mesh.h"
#include "mesh/resource.h"
#include "subdiv/refine/refine_level.h"
#include "subdiv/refine/topology.h"

#include <cstdint>
#include <vector>

namespace subdiv {

struct RefineOptions {
  bool limit = false;  // move the last level's vertices to their exact limit positions
};

// Refine `levels` times (0 allowed: with limit=true that gives the control vertices' limit
// positions). Returns the last level as Polygons: hole faces omitted (all vertices kept,
// so indices match Far's), the remaining sharpness of creases/corners carried as tags.
// Throws std::runtime_error (one line) when the output would not fit in available memory.
Polygons refine_uniform(const Mesh& mesh, int levels, const RefineOptions& opts = {});

// Element counts of a uniform refinement, computed without refining.
struct LevelCounts {
  std::int64_t vertices = 0, edges = 0, faces = 0, face_vertices = 0;
};
LevelCounts level_counts(const Level& base, int levels);
// Bytes refine_uniform needs at its peak for `levels`: the last two levels with their
// points, the output Polygons and the limit pass (an estimate made before allocating).
std::int64_t refine_bytes_estimate(const Level& base, int levels);
// Throws std::runtime_error (one line) when refining `base` `levels` times needs more than
// `available_bytes` (memory_budget() when omitted: --max-memory or MemAvailable, see
// mesh/resource.h) or exceeds the 32-bit index range. The counts saturate, so any level is
// refused before anything is allocated.
void check_refine_memory(const Level& base, int levels);
void check_refine_memory(const Level& base, int levels, std::int64_t available_bytes);
void check_refine_memory(const Level& base, int levels, std::int64_t available_bytes, const std::string& source);

// The refinement engine with reusable buffers (what the benchmark times): refine a base
// level `levels` times; level()/points() are the last level (the base itself for 0).
// Repeated calls reuse memory. With `two_tasks`, each level's connectivity and points are
// computed concurrently (TBB), which is all the parallelism two cores can use.
class UniformRefiner {
 public:
  void refine(const Level& base, const std::vector<Vec3>& points, const SchemeOptions& options, int levels,
              bool two_tasks = false);
  const Level& level() const { return *last_; }
  const std::vector<Vec3>& points() const { return *last_points_; }

 private:
  Level levels_[2];
  std::vector<Vec3> points_[2];
  const Level* last_ = nullptr;
  const std::vector<Vec3>* last_points_ = nullptr;
  RefineScratch scratch_;
};

// The last level as Polygons (hole faces omitted; remaining sharpness as tags).
Polygons level_polygons(const Level& level, const std::vector<Vec3>& points, const Mesh& mesh);

}  // namespace subdiv
