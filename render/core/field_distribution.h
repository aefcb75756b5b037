// field_distribution: a curvature field's distribution by area over the exact limit surface,
// the input of the automatic colour range (color_scale.h) of `render`, `sheet` and the viewer.
//
// Why not the displayed tessellation's vertices, each weighted by the area it stands for
// (vertex_areas, surface_mesh.h)? Around a semi-sharp crease of sharpness s the surface bends
// within a band about 2^-s of a face wide (ceil(s) levels of sharp rules, smooth ones after),
// where the curvature is 2^s times the body's. A grid of 8 or 16 samples per face edge puts a
// vertex on the crease line, at the band's peak, and gives it the area of a sample spacing:
// 4-8 times the band's true area on sharpness-6 creases. On models creased along every panel
// line (OpenSubdiv's car, bishop and rook) the 99th percentile then falls inside the bands and
// the bodies come out a uniform centre colour.
//
// Here the surface is integrated instead: every patch (quad face, or quad sub-face of an
// n-gon) is cut into a tensor grid of cells, uniform in the body and graded towards each side
// of the patch that a semi-sharp tag of sharpness s shapes (the side's edge, the tags at its
// two corners), down to cells of 2^-(ceil(s) + 4) there, two cells an octave (the band's
// profile resolved by a dozen cells; 2^-(ceil(s) + 2) still moved the 99th percentile of
// catmark_cube_creases1 by 10%); each cell gets
// 2 x 2 Gauss-Legendre points whose weights are the area they stand for, |S_u x S_v| du dv.
// The weighted quantiles of those samples converge to those of the field over the surface by
// area as the cells shrink; tests/render/core/field_distribution_test.cpp checks them against a
// brute-force fine uniform grid.
#pragma once

#include "mesh/mesh.h"
#include "render/core/color_scale.h"
#include "subdiv/eval/differential.h"
#include "subdiv/tessellate/curvature_field.h"

#include <array>
#include <vector>

namespace subdiv::render {

struct FieldDistributionOptions {
  int cells = 8;      //!< cells per patch side in the body (>= 1)
  int finer = 4;      //!< next to a tag of sharpness s the side cells are 2^-(ceil(s) + finer)
  int max_depth = 14; //!< cap of that exponent (sharpness 12+: the band is below 2^-14)
  bool parallel = true;
};

//! \brief The field `k` at the limit surface's Gauss points with the area each stands for
//! (their sum is the surface area). Points where the field is undefined (an extraordinary
//! vertex) or the evaluation is degenerate are left out; hole faces too.
//! \throw subdiv::EvalError only for a mesh the evaluator cannot take at all
WeightedValues limit_field_distribution(const Mesh& mesh, CurvatureField k,
                                        const FieldDistributionOptions& o = {});

//! \brief The value of field `k` at a point with differential geometry `d` (NaN where the
//! curvature is undefined): H, K, k1, k2, max(|k1|, |k2|), H^2 or (k1 - k2)^2 / 4.
double curvature_field_value(const Differential& d, CurvatureField k);

//! \brief The semi-sharpness (0: none) shaping each side of patch (face, sub) (sub -1: a quad;
//! else the n-gon's quad sub-face, limit_patches): sides u = 0, u = 1, v = 0, v = 1. A side's is
//! the largest of its edge's and of its two corners' (vertex sharpness and the semi-sharp edges
//! leaving the corner away from the face); an n-gon sub-face's low sides take the face's two
//! edges at its corner vertex, its high sides (inside the face) none.
std::array<double, 4> patch_side_sharpness(const Mesh& mesh, int face, int sub = -1);

//! \brief The cell boundaries on [0, 1] along a patch: `cells` uniform cells and, at an end whose
//! depth exceeds log2(cells), cells of 2^-depth next to it, two an octave (2^-depth times 1, 1.5,
//! 2, 3, 4, ...) until they reach 1/cells. Sorted, first 0, last 1.
std::vector<double> graded_breakpoints(int cells, int depth_low, int depth_high);

}  // namespace subdiv::render
