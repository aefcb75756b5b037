//! \file integrate: integrals over the limit surface (area, enclosed volume, total Gaussian and
// mean curvature, Willmore energy int H^2, thin-plate energy int k1^2 + k2^2).
//
// Quadrature: tensor Gauss-Legendre on each patch, p-adaptive (successive orders are
// compared) and h-adaptive (a patch whose orders do not agree is split in four). Around an
// extraordinary vertex the integrands are singular (but integrable); there the patch is cut
// into Stam's rings (J. Stam, "Exact Evaluation of Catmull-Clark Subdivision Surfaces at
// Arbitrary Parameter Values", SIGGRAPH 1998): the three tiles of [0,2^-n+1]^2 minus
// [0,2^-n]^2, n = 1, 2, ..., each a polynomial patch integrated as above. Ring contributions
// decay geometrically with a ratio given by the eigenvalues of the subdivision matrix: with
// lambda the subdominant eigenvalue and mu the next one, curvature grows like
// (mu/lambda^2)^n and area shrinks like lambda^2n, so an integrand with curvature^p decays
// like r_p = lambda^2 (mu/lambda^2)^p (we take the largest of the rates lambda^2, mu,
// mu^2/lambda^2 that the product terms give). The tail after ring n is summed as the
// geometric series c_n r/(1-r) and added; rings are added until its error (the tail itself,
// or, once the measured ratios c_n/c_(n-1) agree with r, the difference between the tails
// from the measured and the eigenvalue ratio) is below the tolerance. A ring tile next to
// an EV away from the parameter origin has nodes 1 - delta, placed only to an ulp of 1: order
// differences below that relative resolution count as converged (and go into the error).
#pragma once

#include "mesh/mesh.h"
#include "mesh/progress.h"
#include "subdiv/eval/limit_point.h"
#include "subdiv/integrals/gauss_bonnet.h"

#include <array>
#include <functional>
#include <string>
#include <vector>

namespace subdiv {

//! \brief Gauss-Legendre rule with n points on [0, 1] (Golub-Welsch: eigenvalues of the Jacobi
//! matrix). Exact for polynomials of degree 2n - 1.
struct QuadratureRule {
  std::vector<double> nodes, weights;
};
QuadratureRule gauss_legendre(int n);

//! \brief The integrated quantities, in a fixed order.
enum class Integrand { Area, Volume, K, H, H2, ThinPlate };
inline constexpr int kIntegrandCount = 6;
using IntegralValues = std::array<double, kIntegrandCount>;
const char* integrand_name(Integrand i);  // "area", "volume", "K", "H", "H2", "k1^2+k2^2"

//! \brief An extraordinary corner of a patch: its eigenvalues set the rings' decay ratios.
struct EvCorner {
  bool is_ev = false;
  double lambda = 0.5;  // subdominant eigenvalue
  double mu = 0.25;     // largest eigenvalue after lambda (its own, not lambda^2)
  //! Rings (from the patch corner) while semi-sharp tags at the vertex still change its rules:
  //! the ring integrals follow lambda and mu only after them, so the series is not judged
  //! converged before ring decay_rings + 3.
  int decay_rings = 0;
};

//! \brief A surface given as patches over [0,1]^2. Corner c of a patch sits at (0,0), (1,0),
//! (1,1), (0,1) for c = 0..3. `evaluate` must be thread-safe.
struct PatchSurface {
  int n_patches = 0;
  std::function<LimitPoint(int patch, double u, double v)> evaluate;
  std::function<std::array<EvCorner, 4>(int patch)> corners;  // empty: no EV anywhere
  //! The point at offsets (x, y) >= 0 from patch corner `corner` along u and v, with x and y
  //! kept exact however small (rings around an EV at corners 1-3 reach 2^-400). Empty:
  //! evaluate(patch, corner's u -/+ x, v -/+ y).
  std::function<LimitPoint(int patch, int corner, double x, double y)> evaluate_near;
  //! Whether evaluate_near keeps the offsets from the patch's corners exact (empty: no); the
  //! ring tiles there get no allowance for parameter rounding and split at most once.
  std::function<bool(int patch)> near_exact;
  //! Levels of semi-sharp refinement inside the patch (empty: 0): squares of side 2^-depth and
  //! smaller away from the corners' rings are single polynomial sub-patches, and the h-adaptive
  //! splitting may go that deep (plus IntegrateOptions::max_split beyond the sharp levels).
  std::function<int(int patch)> structure_depth;
  //! Whether the square [u0, u0+s] x [v0, v0+s] of the patch is not yet one polynomial
  //! sub-patch (empty: always one): it lies within s of a side or corner whose semi-sharp tags
  //! still change the rules at the square's level. Such squares are split without trying a
  //! Gauss rule: a band of width 2^-9 (sharpness 8) is thinner than the nodes of any order
  //! tried, which would agree with each other and miss it.
  std::function<bool(int patch, double u0, double v0, double s)> must_split;
  //! evaluate_near, or evaluate() at the rounded (u, v) where it is empty.
  LimitPoint near_corner(int patch, int corner, double x, double y) const {
    if (evaluate_near) return evaluate_near(patch, corner, x, y);
    double u, v;
    quad_corner_uv(corner, x, y, u, v);
    return evaluate(patch, u, v);
  }
};

struct IntegrateOptions {
  // Target error of each integral, relative to max(1, int |f| dA) (|f| the integrand,
  // estimated by a coarse pass): absolute for small integrals, relative for large ones.
  double tol = 1e-8;
  int max_order = 24;        // largest Gauss order tried before splitting a patch
  int max_split = 5;         // h-refinement depth limit of a (sub)patch
  int max_ring_depth = 400;  // ring limit around an EV
  bool parallel = true;      // patches in parallel (TBB)
  //! Limit-surface evaluations at most (all patches together; about 4 minutes on 2 cores at the
  //! default). Past it no square is refined further: the rest is integrated by the lowest
  //! order, its error estimate set to int |f| there, and the result is not converged
  //! (kIssueBudget), so that work which does not converge stops at a stated size.
  long max_evaluations = 1'000'000'000;
  ProgressFn progress{};     // per mille (total 1000): the coarse pass to 100, the patches to 1000
};

//! \brief Why a patch did not converge (bits of SurfaceIntegrals::patch_issue).
enum PatchIssue : unsigned char {
  kIssueNotFinite = 1,   // an integrand is not finite there (non-integrable or broken input)
  kIssueOrderLimit = 2,  // Gauss orders still disagree at max_order after max_split splits
  kIssueRingLimit = 4,   // EV rings still above the tolerance at max_ring_depth
  kIssueDiverging = 8,   // EV rings that stop shrinking: the integral diverges at the vertex
  kIssueBudget = 16,     // IntegrateOptions::max_evaluations reached
};
//! One line naming the causes in `issue` ("order and split limits reached, ...").
std::string patch_issue_text(unsigned char issue);

struct SurfaceIntegrals {
  IntegralValues value{};  // by Integrand
  IntegralValues error{};  // estimated absolute error (order differences + tails)
  long evaluations = 0;    // limit-surface evaluations used
  int deepest_ring = 0;    // largest ring depth n used around an EV
  bool converged = true;   // every patch met its tolerance share
  bool budget_reached = false;  // IntegrateOptions::max_evaluations stopped the refinement
  // Per patch (PatchSurface index): why it did not converge (PatchIssue bits, 0: it did)
  // and its estimated absolute error, so that a report can say where and why.
  std::vector<unsigned char> patch_issue;
  std::vector<IntegralValues> patch_error;
  double operator[](Integrand i) const { return value[static_cast<int>(i)]; }
};

//! \brief Integrate over a patch surface. Volume is (1/3) int P.n dA (meaningful when closed).
SurfaceIntegrals integrate_surface(const PatchSurface& surface, const IntegrateOptions& opts = {});

//! \brief Topology of the control mesh (hole faces removed): V - E + F, and whether it is closed
//! (no boundary edges, no holes), so that volume and Gauss-Bonnet apply.
int euler_characteristic(const Mesh& mesh);
bool is_closed(const Mesh& mesh);

class LimitEvaluator;

//! \brief One patch of the limit surface over [0,1]^2: a quad face (sub = -1) or quad sub-face `sub`
//! of an n-gon, whose patch parameter (u, v) is face parameter (u0 + u/2, v0 + v/2).
struct LimitPatch {
  int face = 0, sub = -1;
  double u0 = 0, v0 = 0;
  std::array<EvCorner, 4> corners{};
  int structure_depth = 0;  //!< see PatchSurface::structure_depth
  //! Levels up to which semi-sharp tags shape the patch next to each side (side i from corner i
  //! to i + 1: v = 0, u = 1, v = 1, u = 0) and each corner (0: none); see PatchSurface::must_split.
  std::array<int, 4> side_depth{}, corner_depth{};
};
//! \brief Whether the square [u0, u0+s] x [v0, v0+s] of patch `p` is not yet one polynomial
//! sub-patch because semi-sharp tags at its sides or corners still shape it at the square's
//! level (PatchSurface::must_split; the fairing quadrature uses the same test). \pre s = 2^-k.
bool semi_sharp_must_split(const LimitPatch& p, double u0, double v0, double s);

//! \brief The patches of limit_patch_surface() below, with their EV corners.
std::vector<LimitPatch> limit_patches(const Mesh& mesh, const LimitEvaluator& eval);

//! \brief The limit surface of a mesh as patches: one per quad face, n per n-gon (its quad
//! sub-faces in Bfr's layout, see limit_eval.h); hole faces are left out. EV corners come
//! from the topology (interior smooth vertices of valence != 4, n-gon centres) with the
//! eigenvalues of subdiv/eval/internal/stam_eigen.h. `eval` must outlive the returned surface.
PatchSurface limit_patch_surface(const Mesh& mesh, const LimitEvaluator& eval);

struct LimitIntegrals {
  SurfaceIntegrals integrals;
  int euler_characteristic = 0;   // chi of the integrated (non-hole) faces
  bool closed = false;            // volume applies
  bool exact = true;              // every face evaluated exactly (else see limit_eval.h)
  bool piecewise_smooth = false;  // infinitely sharp creases or corners, or a boundary
  // Crease, boundary and corner terms (gauss_bonnet.h); for a smooth closed surface all zero.
  GaussBonnetTerms gauss_bonnet;
  std::vector<int> patch_face;  // control face of each patch of integrals.patch_*
  // int K dA + gauss_bonnet.boundary_sum(), the left side of the (generalised) identity.
  double gauss_bonnet_total = 0;
  // |gauss_bonnet_total - 2 pi chi(pieces)| (chi(pieces) = chi(S) for a smooth closed
  // surface); NaN when not applicable (non-manifold edges).
  double gauss_bonnet_residual = 0;
};
//! Integrals over the limit surface of `mesh` plus the Gauss-Bonnet terms.
//! \param mesh control mesh
//! \param opts quadrature options (opts.tol / 1000, absolute, is the target of the edge terms)
LimitIntegrals integrate_limit_surface(const Mesh& mesh, const IntegrateOptions& opts = {});

}  // namespace subdiv
