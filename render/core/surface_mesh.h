// surface_mesh: what the GPU draws, built on the CPU from a polygon mesh.
//
// Triangles (polygons fanned from their first vertex; hole faces skipped) with smooth
// area-weighted vertex normals and an optional per-vertex scalar field (curvature), and
// line sets for the cage / wireframe overlays (each polygon edge once).
#pragma once

#include "mesh/mesh.h"
#include "render/core/camera.h"
#include "render/core/color_scale.h"

#include <glm/glm.hpp>

#include <cstdint>
#include <vector>

namespace subdiv::render {

struct SurfaceMesh {
  std::vector<glm::vec3> positions;
  std::vector<glm::vec3> normals;
  std::vector<float> field;              // empty, or one value per vertex
  std::vector<glm::vec3> vertex_rgb;     // empty, or linear RGB per vertex (PRT irradiance)
  bool field_signed = true;              // field has both signs (diverging map, symmetric range)
  // Empty, or the field's distribution over the limit surface by area (limit_field_distribution,
  // field_distribution.h): what the automatic colour range is taken from instead of the vertices.
  WeightedValues field_by_area;
  std::vector<std::uint32_t> triangles;  // 3 indices each

  size_t n_triangles() const { return triangles.size() / 3; }
  Bounds bounds() const;
};

struct LineSet {
  std::vector<glm::vec3> positions;
  std::vector<std::uint32_t> segments;  // 2 indices each
};

// How triangulate() splits a quad: the (0, 2) fan like any polygon, or along its shorter
// diagonal (the (0, 2) one on a tie; subdiv::tessellate's rule for triangle output).
enum class QuadSplit { Fan, ShorterDiagonal };
// Triangulate `polys` (holes listed in polys.holes are skipped; polygons other than quads
// fanned from their first corner) and compute area-weighted vertex normals.
SurfaceMesh triangulate(const Polygons& polys, QuadSplit quads = QuadSplit::Fan);
// Recompute smooth area-weighted vertex normals of `m` from its triangles.
void compute_vertex_normals(SurfaceMesh& m);
// +1 when the triangles form closed surfaces, every edge shared by exactly two triangles
// with opposite orientation and the enclosed volume positive (counter-clockwise seen from
// outside); -1 the same turned inside out; 0 otherwise (open, non-manifold, inconsistent).
// Back faces of such a mesh are hidden from any eye outside its bounding box.
int closed_orientation(const SurfaceMesh& m);
//! \brief The surface area each vertex stands for: a third of its triangles' areas (the
//! weights of the robust colour range, color_scale.h).
std::vector<double> vertex_areas(const SurfaceMesh& m);
//! \brief The same for polygons (each split evenly among its corners; holes left out).
std::vector<double> vertex_areas(const Polygons& p);
// Every edge of every (non-hole) polygon once.
LineSet polygon_edges(const Polygons& polys);

}  // namespace subdiv::render
