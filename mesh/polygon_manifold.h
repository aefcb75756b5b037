// polygon_manifold: what stops a polygon list from being a manifold, consistently
// oriented half-edge mesh (what OpenMesh's add_face can represent), and a repair that
// duplicates vertices until it is one.
//
// Vertex indices in messages are 0-based (as in OpenSubdiv's tag lines and OFF files;
// OBJ `f` lines use these plus one).
#pragma once

#include "mesh/mesh.h"

#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace subdiv {

struct ManifoldProblem {
  enum class Kind { RepeatedVertex, NonManifoldEdge, InconsistentOrientation, NonManifoldVertex };
  Kind kind;
  int face = -1;       // face (index in the list) where the problem shows: its line is reported
  int a = -1, b = -1;  // vertex (a) or edge (a, b)
  int count = 0;       // faces on the edge, or fans at the vertex
  std::string message() const;
};

// The problem at the earliest face, or nothing when the list is manifold.
std::optional<ManifoldProblem> find_manifold_problem(const Polygons& p);

// Which input element each output element comes from (identity where nothing changed).
struct ManifoldRepair {
  std::vector<int> vertex_origin;  // output vertex -> input vertex
  std::vector<int> face_origin;    // output face -> input face
  int changes = 0;                 // number of repairs reported through `warn`
};

// Make `p` manifold in place:
//  * a face repeating a vertex: consecutive repeats are dropped (`f 4 3 5 5` -> `f 4 3 5`,
//    the surface OpenSubdiv sees, less its zero-length edge); a non-consecutive repeat
//    splits the face into the loops between the repeats; loops with < 3 vertices are
//    dropped (so a face with < 3 distinct vertices disappears);
//  * an edge used by more than two faces, or by two faces in the same direction: the i-th
//    face using it in one direction is glued to the i-th using it in the other (in file
//    order), so crossing sheets stay whole surfaces; faces left over are cut off the edge;
//  * a vertex whose faces then form k > 1 fans gets k-1 copies (same position), one per
//    extra fan, appended after the input vertices.
// Each change is reported through `warn` as "name:LINE: what changed". Tags are not
// touched (build_mesh maps them through the returned origins). Throws MeshError if the
// result is still not representable (not seen on any test input).
ManifoldRepair make_manifold(Polygons& p, const std::string& name, const std::function<void(const std::string&)>& warn);

}  // namespace subdiv
