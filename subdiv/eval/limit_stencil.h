//! \file
//! limit_stencil: limit stencils, the weights over control-vertex indices that give the limit
//! position and its first and second derivatives at chosen points (face, u, v) as linear
//! combinations of the control points (like OpenSubdiv's Far::LimitStencilTable). What a user
//! gets: evaluate once per topology, then re-evaluate P, Du, Dv, Duu, Duv, Dvv for any control
//! point positions by a sparse dot product (apply()), as the fairing optimizer does at every
//! step (docs/OPTIMIZE.md).
//!
//! The limit surface is linear in the control points, and the limit over a face depends only
//! on the vertices of the faces that share a vertex with it (its support). So the weights of
//! every face method of limit_eval.h (B-spline, sharp B-spline, Stam, locally refined,
//! iterated) are obtained exactly from the evaluator itself, by evaluating it on probe
//! geometries: the vertices are coloured so that no two in one support share a colour, and
//! probe k places the vertices of colours 3k, 3k+1, 3k+2 at the unit vectors e_x, e_y, e_z
//! (all others at the origin); component j of each evaluated quantity is then the weight of
//! the one support vertex of colour 3k+j. A mesh with C colours costs ceil(C/3) evaluator
//! builds, whatever its size. Weights are exact to rounding.
//!
//! Conventions: (u, v) is the face's Bfr parameterization (limit_eval.h); control-vertex
//! indices are the Mesh's vertex indices. Charts: near an extraordinary vertex the derivatives
//! with respect to the face's (u, v) overflow (see limit_point.h). Each sample names a chart
//! exponent e; its derivative weights are for D1 * 2^-e and D2 * 4^-e, the derivatives in a
//! chart of a square of side 2^-e (exact powers of two, so a quadrature tile of that side gets
//! representable weights).
#pragma once

#include "mesh/mesh.h"
#include "subdiv/eval/limit_eval.h"

#include <array>
#include <vector>

namespace subdiv {

//! One stencil point: (u, v) in face `face`'s Bfr domain (see limit_eval.h), derivatives
//! wanted in the chart with exponent `chart` (0: the face's own parameterization).
struct LimitSample {
  int face = 0;         //!< base face index
  double u = 0, v = 0;  //!< in the face's Bfr domain
  int chart = 0;        //!< chart exponent e, in [0, 1000): derivatives for D1 2^-e, D2 4^-e
};

//! The quantities a stencil gives, in this order.
enum class StencilPart { P = 0, Du, Dv, Duu, Duv, Dvv };
inline constexpr int kStencilParts = 6;
using StencilWeights = std::array<double, kStencilParts>;
using StencilValues = std::array<Vec3, kStencilParts>;

//! \brief Stencils of many samples, in CSR form (built by build_limit_stencils()).
//!
//! The entries of a sample are the support of its face (face_support()), in the same order for
//! every sample of that face. Accessors taking a sample s require 0 <= s < n_samples(); those
//! taking a face require 0 <= face < the mesh's face count.
class LimitStencilTable {
 public:
  //! \brief Number of samples, in the order they were given.
  int n_samples() const { return static_cast<int>(samples_.size()); }
  //! \brief Vertex count of the mesh the table was built for (the size apply() expects).
  int n_control_vertices() const { return n_control_; }
  //! \brief Sample s as it was given.
  const LimitSample& sample(int s) const { return samples_[s]; }
  //! Entries of sample s: indices()[k], weights()[k] for k in [begin(s), end(s)).
  long begin(int s) const { return weight_offsets_[s]; }
  long end(int s) const { return weight_offsets_[s] + support_size(samples_[s].face); }
  //! Control-vertex index of entry k (k in [begin(s), end(s))).
  int index(int s, long k) const { return support_[support_offsets_[samples_[s].face] + (k - begin(s))]; }
  //! \brief Weights of entry k for P, Du, Dv, Duu, Duv, Dvv (StencilPart order).
  const StencilWeights& weight(long k) const { return weights_[k]; }
  //! Sample s was at an extraordinary vertex: its derivative weights are undefined (zero).
  bool at_ev(int s) const { return at_ev_[s] != 0; }
  //! Support of a face: its index list and size.
  const int* support(int face) const { return support_.data() + support_offsets_[face]; }
  int support_size(int face) const { return support_offsets_[face + 1] - support_offsets_[face]; }
  //! Total entries (sum of the support sizes over the samples).
  long n_entries() const { return static_cast<long>(weights_.size()); }

  //! \brief P, Du, Dv, Duu, Duv, Dvv at sample s for control points `points`, derivatives in
  //! the sample's chart (StencilPart order; what chart_values() gives from an evaluation).
  //! \param points  n_control_vertices() points, indexed like the mesh's vertices.
  StencilValues apply(int s, const Vec3* points) const;

  //! How the table was built (for reports and benchmarks).
  struct BuildStats {
    int colours = 0;  // vertex colours (distinct within every support)
    int probes = 0;   // evaluator builds
    double seconds = 0;
  };
  const BuildStats& build_stats() const { return stats_; }

 private:
  friend LimitStencilTable build_limit_stencils(const Mesh&, const std::vector<LimitSample>&, const EvalOptions&);
  int n_control_ = 0;
  std::vector<LimitSample> samples_;
  std::vector<int> support_offsets_, support_;  // by face
  std::vector<long> weight_offsets_;            // by sample
  std::vector<StencilWeights> weights_;
  std::vector<char> at_ev_;
  BuildStats stats_;
};

//! \brief P and the derivatives of an evaluated point in the chart with exponent `chart`
//! (D1 * 2^-chart, D2 * 4^-chart, from the always-representable sub-tile derivatives), StencilPart
//! order. What stencil weights of that chart reproduce.
StencilValues chart_values(const LimitPoint& p, int chart);

//! \brief The control vertices the limit over `face` depends on: the vertices of every face
//! (holes included) that shares a vertex with it, sorted by index, no duplicates.
//! \pre 0 <= face < mesh.n_faces().
std::vector<int> face_support(const Mesh& mesh, int face);

//! \brief Build the stencils of `samples` on `mesh` (the positions of `mesh` are not used: the
//! weights depend on topology and tags only).
//!
//! Builds ceil(C/3) LimitEvaluators on probe copies of `mesh` (C: build_stats().colours) and
//! evaluates the samples of each face as one batch, in parallel over faces (TBB).
//! \param mesh     the control mesh (topology and tags).
//! \param samples  the points wanted; the table keeps their order.
//! \param opts     options of the probe evaluators (limit_eval.h).
//! \pre every sample lies in a non-hole face's domain and 0 <= chart < 1000.
//! \throw EvalError for a sample whose face is out of range or whose chart is outside
//!        [0, 1000) (before any evaluator is built), and, from LimitEvaluator::evaluate, for a
//!        sample outside its face's domain, on a hole, or on a face that needs local iteration
//!        while opts.allow_iteration is false.
LimitStencilTable build_limit_stencils(const Mesh& mesh, const std::vector<LimitSample>& samples,
                                       const EvalOptions& opts = {});

}  // namespace subdiv
