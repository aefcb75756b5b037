// limit_tessellation: the exact limit surface sampled on a uniform grid per base face
// through subdiv::LimitEvaluator, with exact normals and a curvature field
// (subdiv::differential) at every sample, ready to draw with curvature colours.
//
// Each base face (each quad sub-face of an n-gon, Bfr's QUAD_SUBFACES parameterisation)
// gets its own (n+1) x (n+1) vertices; neighbouring grids meet at identical limit points,
// so the surface is closed without welding. Samples exactly at an extraordinary vertex,
// where curvature is undefined, are taken a tiny parameter step inside the face.
#pragma once

#include "mesh/mesh.h"
#include "render/surface_mesh.h"

#include <string>

namespace subdiv::render {

enum class CurvatureField { Mean, Gaussian, K1, K2 };

// "mean" | "gaussian" | "k1" | "k2" (also "H", "K"); throws std::invalid_argument.
CurvatureField parse_curvature_field(const std::string& name);
std::string curvature_field_label(CurvatureField f);  // e.g. "mean curvature H"

struct LimitTessellation {
  SurfaceMesh surface;  // field = the chosen curvature
  Polygons grid;        // the same samples as quads (wireframe overlay)
};

LimitTessellation tessellate_limit(const Mesh& mesh, int samples_per_edge, CurvatureField field);

}  // namespace subdiv::render
