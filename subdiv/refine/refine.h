//! \file
//! refine: uniform Catmull-Clark refinement of a Mesh, K levels at once, with optional exact
//! limit positions; what `subdiv refine` and the display meshes use. Our own implementation
//! (refine_level.h on the CSR Level of topology.h), matching OpenSubdiv Far
//! (TopologyRefiner::RefineUniform + PrimvarRefiner::Interpolate, and Far::PrimvarRefiner::Limit
//! for limit=true) for the options the mesh's tags ask for: n-gons, boundary interpolation,
//! infinitely sharp and semi-sharp creases (uniform and Chaikin), corners, holes.
//! Algorithm: Catmull & Clark 1978 with the crease rules of DeRose, Kass & Truong 1998
//! (Sdc::Scheme<CATMARK>); limit positions by limit_mask.h.
//!
//! Conventions:
//! - Vertex order follows Far's: each level lists the child vertices of the parent's vertices
//!   (same index), then of its faces, then of its edges; faces by parent face and corner. So
//!   vertex i of our level K is vertex i of Far's level K, and base vertex i keeps index i.
//! - Refined faces are quads, corners counter-clockwise like the base faces.
//! - Memory is checked before anything is allocated (check_refine_memory against
//!   mesh/resource.h's memory_budget()); sizes are bytes.
#pragma once

#include "mesh/mesh.h"
#include "mesh/progress.h"
#include "mesh/resource.h"
#include "subdiv/refine/fvar_refine.h"
#include "subdiv/refine/refine_level.h"
#include "subdiv/refine/topology.h"

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace subdiv {

//! Options of refine_uniform.
struct RefineOptions {
  bool limit = false;  //!< move the last level's vertices to their exact limit positions (limit_mask.h)
  //! Reports the faces produced, summed over the levels (level k counts its faces when done).
  ProgressFn progress{};
};

//! How refine_uniform refines the mesh's own data (Mesh::data: texture coordinates, vertex
//! attributes); apart from RefineOptions so that its aggregate initialisations stay valid.
struct DataOptions {
  //! Face-varying interpolation of the mesh's channels (texture coordinates); unset: the mesh's
  //! `t facevaryinginterpolateboundary` tag where it has one, else OpenSubdiv's default (ALL).
  std::optional<FVarInterpolation> fvar_interpolation;
  //! Vertex attributes (by name) refined linearly (Far's InterpolateVarying); the others are
  //! refined as vertex data, like the positions (Far's Interpolate).
  std::vector<std::string> varying;
};

//! \brief Refine `mesh` uniformly `levels` times and return the last level.
//! \param mesh    the control mesh with its tags (creases, corners, holes, boundary and crease
//!                method, triangle rule).
//! \param levels  number of refinement steps; 0 returns the control mesh itself (with
//!                limit=true: the control vertices moved to their limit positions).
//! \param opts    see RefineOptions.
//! The mesh's face-varying channels and vertex attributes (Mesh::data) are refined too, exactly as
//! Far refines them (fvar_refine.h); with limit=true they stay the refined values of the last level.
//! \return the last level as Polygons: hole faces omitted (all vertices kept, so indices match
//!         Far's), the remaining explicit sharpness of creases/corners carried as tags, the
//!         mesh's boundary, crease-method and triangle tags copied.
//! \param data    how the mesh's texture coordinates and vertex attributes are refined.
//! \throw std::runtime_error (one line) when levels < 0, when the result would not fit in the
//!        memory budget or exceed 32-bit indices (check_refine_memory), or from level_from_mesh.
Polygons refine_uniform(const Mesh& mesh, int levels, const RefineOptions& opts = {}, const DataOptions& data = {});

//! Element counts of a uniform refinement, computed without refining. Saturate at kSizeCap
//! (mesh/resource.h) instead of overflowing.
struct LevelCounts {
  std::int64_t vertices = 0, edges = 0, faces = 0, face_vertices = 0;
};
//! \brief Counts of level `levels` of the uniform refinement of `base` (base's own for 0).
//! \pre levels >= 0 (a negative value gives the base counts).
LevelCounts level_counts(const Level& base, int levels);
//! \brief Bytes refine_uniform needs at its peak for `levels`: the last two levels with their
//! points, the output Polygons and the limit pass (an estimate made before allocating;
//! saturates at kSizeCap).
std::int64_t refine_bytes_estimate(const Level& base, int levels);
//! \brief Bytes the refinement of `data` (face-varying channels, vertex attributes) adds to
//! refine_bytes_estimate (saturates at kSizeCap).
std::int64_t refine_data_bytes_estimate(const Level& base, int levels, const MeshData& data);
//! \brief Refuse a refinement that cannot be done, before anything is allocated.
//!
//! The counts saturate, so any level, however large, is refused cleanly.
//! \param base             the level to refine (usually level_from_mesh()).
//! \param levels           refinement steps asked for.
//! \param available_bytes  the budget; memory_budget() when omitted (--max-memory or
//!                         MemAvailable, see mesh/resource.h); < 0 means unknown: only the
//!                         index range is checked.
//! \param source           where the budget came from, for the message (default "MemAvailable"
//!                         when available_bytes is given, memory_budget_source() otherwise).
//! \throw std::runtime_error (one line, naming the level, the faces and the bytes) when the
//!        level's vertices, face-vertices or twice its edges exceed INT_MAX (32-bit indices), or
//!        when refine_bytes_estimate() exceeds `available_bytes`.
void check_refine_memory(const Level& base, int levels);
void check_refine_memory(const Level& base, int levels, std::int64_t available_bytes);
void check_refine_memory(const Level& base, int levels, std::int64_t available_bytes, const std::string& source);

//! \brief The refinement engine with reusable buffers (what refine_bench times).
//!
//! refine() refines a base level `levels` times, keeping only two levels alive (ping-pong);
//! level()/points() are the last level (the base and points themselves for 0). Repeated calls
//! reuse memory. Does no memory check (use check_refine_memory first).
class UniformRefiner {
 public:
  //! \brief Refine `base` with `points` `levels` times.
  //! \param base       the level to refine; with `points`, must outlive level()/points() when
  //!                   levels == 0 (they then refer to these arguments).
  //! \param points     base.n_vertices points.
  //! \param options    scheme options (scheme_options() of the mesh).
  //! \param levels     refinement steps, >= 0.
  //! \param two_tasks  compute each level's connectivity and points as two concurrent TBB tasks
  //!                   (same result).
  //! \param progress   when given, each level adds its face count when done.
  //! \pre `base` is complete (build_edges() done); `base` and `points` are not this refiner's
  //! own level()/points().
  void refine(const Level& base, const std::vector<Vec3>& points, const SchemeOptions& options, int levels,
              bool two_tasks = false, ProgressCounter* progress = nullptr);
  //! \brief refine() with face-varying channels and vertex data refined along (`data`: level 0 on
  //! input, the last level on output).
  void refine(const Level& base, const std::vector<Vec3>& points, const SchemeOptions& options, int levels,
              RefineData& data, ProgressCounter* progress = nullptr);
  //! \brief The last level. \pre refine() was called.
  const Level& level() const { return *last_; }
  //! \brief The points of the last level. \pre refine() was called.
  const std::vector<Vec3>& points() const { return *last_points_; }

 private:
  Level levels_[2];
  std::vector<Vec3> points_[2];
  const Level* last_ = nullptr;
  const std::vector<Vec3>* last_points_ = nullptr;
  RefineScratch scratch_;
  FVarScratch fvar_scratch_;
  std::vector<FVarLevel> fvar_next_;
};

//! \brief The level-0 RefineData of `mesh`: its face-varying channels (mode: opts.fvar_interpolation,
//! else the mesh's tag, else ALL) and its vertex attributes (varying where opts.varying names them).
//! \throw std::runtime_error when opts.varying names an attribute the mesh does not have.
RefineData refine_data(const Mesh& mesh, const Level& base, const DataOptions& opts);
//! \brief Put refined data on `out` (level_polygons of `level`): channels with the corners of the
//! non-hole faces, vertex attributes by name, as the mesh holds them.
void attach_refined_data(const Level& level, const RefineData& data, const Mesh& mesh, Polygons& out);

//! \brief A level as Polygons: all vertices (at `points`), the non-hole faces, the remaining
//! explicit sharpness as crease and corner tags (boundary edges and the corners the boundary
//! mode implies are not repeated) and `mesh`'s boundary, crease-method and triangle tags.
//! \pre points.size() == level.n_vertices; `level` was refined from `mesh`.
Polygons level_polygons(const Level& level, const std::vector<Vec3>& points, const Mesh& mesh);

}  // namespace subdiv
