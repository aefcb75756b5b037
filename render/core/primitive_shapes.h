// primitive_shapes: analytic test objects as polygon meshes (for tests, benchmarks and
// the shadow reference), so the renderer can be checked without reading files.
#pragma once

#include "mesh/mesh.h"

namespace subdiv::render {

// Latitude-longitude sphere: `rings` >= 2 latitude bands, `segments` >= 3 longitudes; quads
// with triangle fans at the poles; vertices lie exactly on the sphere; poles on +-y.
Polygons uv_sphere(const Vec3& center, double radius, int rings, int segments);
// Axis-aligned box with outward counter-clockwise quads.
Polygons box(const Vec3& min, const Vec3& max);

}  // namespace subdiv::render
