// mesh: the control mesh of the workbench.
//
// An OpenMesh PolyMesh with double-precision points plus the subdivision tags that
// OpenSubdiv's OBJ dialect carries (creases, corners, holes, boundary interpolation,
// crease method). Vertex and face handles keep the order of the input file, so index i
// in the file is handle i here. Tag arrays are indexed by OpenMesh handle index.
#pragma once

#include <OpenMesh/Core/Mesh/PolyMesh_ArrayKernelT.hh>

#include <array>
#include <initializer_list>
#include <string>
#include <utility>
#include <vector>

namespace subdiv {

struct MeshTraits : public OpenMesh::DefaultTraits {
  using Point = OpenMesh::Vec3d;
  using Normal = OpenMesh::Vec3d;
};
using PolyMesh = OpenMesh::PolyMesh_ArrayKernelT<MeshTraits>;
using Vec3 = OpenMesh::Vec3d;

// OpenSubdiv's Sdc::Crease::SHARPNESS_INFINITE: sharpness >= 10 is infinitely sharp.
inline constexpr double kInfiniteSharpness = 10.0;

// Values match OpenSubdiv's OBJ tag `t interpolateboundary` and Sdc::Options.
enum class BoundaryInterpolation { None = 0, EdgeAndCorner = 1, EdgeOnly = 2 };
enum class CreaseMethod { Uniform, Chaikin };        // `t creasemethod normal|chaikin`
enum class TriangleSubdivision { Catmark, Smooth };  // `t smoothtriangles catmark|smooth`

//! \brief One face-varying channel (texture coordinates, OBJ normals): a value array and, per
//! face corner, the index of its value, as OpenSubdiv Far's face-varying channels hold them
//! (Far::TopologyDescriptor::FVarChannel). Seams are explicit: two faces sharing a vertex use
//! different value indices there; equal values under different indices are still a seam.
//! Corners are listed face by face, each face's corners in its vertex order (Polygons:
//! parallel to face_vertices; Mesh: faces in handle order, corners in fv_ccw_range order).
struct FaceVarying {
  std::string name = "uv";     //!< "uv" (OBJ vt, PLY texcoord), "normal" (OBJ vn)
  int dim = 2;                 //!< components per value (1..4)
  std::vector<double> values;  //!< dim * n_values()
  std::vector<int> corners;    //!< value index per face corner
  bool single_precision = false;  //!< PLY: stored as float in the file (written back as float)
  int n_values() const { return dim > 0 ? static_cast<int>(values.size()) / dim : 0; }
};

//! PLY scalar types, as the file declares them (kept so that a read-write round trip of a PLY
//! file writes every property back with its own type).
enum class PlyType { Int8, UInt8, Int16, UInt16, Int32, UInt32, Float32, Float64 };

//! \brief A per-vertex attribute kept by name (PLY vertex properties other than x, y, z:
//! colours red/green/blue, normals nx/ny/nz, texture u/v, s/t, texture_u/texture_v, any scalar).
struct VertexAttribute {
  std::string name;
  std::vector<double> values;  //!< one per vertex
  PlyType type = PlyType::Float32;
};

//! The data a mesh carries besides positions and tags (issue 25): face-varying channels and
//! per-vertex attributes. Kept through read, build, refine and write.
struct MeshData {
  std::vector<FaceVarying> fvar;
  std::vector<VertexAttribute> vertex_attributes;
  //! The channel called `name`, or nullptr.
  const FaceVarying* channel(const std::string& name) const {
    for (const auto& c : fvar)
      if (c.name == name) return &c;
    return nullptr;
  }
  const VertexAttribute* attribute(const std::string& name) const {
    for (const auto& a : vertex_attributes)
      if (a.name == name) return &a;
    return nullptr;
  }
  bool empty() const { return fvar.empty() && vertex_attributes.empty(); }
};

//! OpenSubdiv's Sdc::Options::FVarLinearInterpolation (same values; the OBJ tag
//! `t facevaryinginterpolateboundary 1/0/0 N` reads N as these, as Far's regression harness does).
enum class FVarInterpolation { None = 0, CornersOnly = 1, CornersPlus1 = 2, CornersPlus2 = 3, Boundaries = 4, All = 5 };

struct Mesh {
  PolyMesh poly;
  std::vector<double> edge_sharpness;    // by edge index; 0 = smooth
  std::vector<double> vertex_sharpness;  // by vertex index; corners (0 = none)
  std::vector<char> face_hole;           // by face index; 1 = hole (not rendered, not output)
  BoundaryInterpolation boundary = BoundaryInterpolation::EdgeOnly;
  CreaseMethod crease_method = CreaseMethod::Uniform;
  TriangleSubdivision triangle_subdivision = TriangleSubdivision::Catmark;
  std::string source;  // file the mesh came from (for messages)
  MeshData data;       // face-varying channels (corners in face order) and vertex attributes
  FVarInterpolation fvar_interpolation = FVarInterpolation::All;  // OpenSubdiv's default
  bool fvar_interpolation_given = false;  // the file had `t facevaryinginterpolateboundary`

  // Resize the tag arrays to the current element counts (new entries are 0).
  void sync_tags();
  size_t n_vertices() const { return poly.n_vertices(); }
  size_t n_edges() const { return poly.n_edges(); }
  size_t n_faces() const { return poly.n_faces(); }
  bool has_tags() const;
};

// A plain indexed polygon list: what files hold, before (or instead of) building the
// half-edge structure. Refinement writes its large outputs in this form; readers parse
// into it and build_mesh() validates it into a Mesh.
struct Polygons {
  std::vector<std::array<double, 3>> points;
  std::vector<int> face_offsets{0};  // face f uses face_vertices[face_offsets[f] .. face_offsets[f+1])
  std::vector<int> face_vertices;
  std::vector<std::pair<std::array<int, 2>, double>> creases;  // vertex pair, sharpness
  std::vector<std::pair<int, double>> corners;                 // vertex, sharpness
  std::vector<int> holes;                                      // face indices
  BoundaryInterpolation boundary = BoundaryInterpolation::EdgeOnly;
  CreaseMethod crease_method = CreaseMethod::Uniform;
  TriangleSubdivision triangle_subdivision = TriangleSubdivision::Catmark;
  bool boundary_tag_given = false;  // write `t interpolateboundary` only when set or non-default
  MeshData data;  // face-varying channels (corners parallel to face_vertices), vertex attributes
  FVarInterpolation fvar_interpolation = FVarInterpolation::All;
  bool fvar_interpolation_given = false;  // write `t facevaryinginterpolateboundary` only then

  // 1-based lines of the file each element came from, for error messages. Empty (or
  // shorter than the element list) for polygons not read from a file.
  struct SourceLines {
    std::vector<int> faces, creases, corners, holes;
  } lines;
  int face_line(size_t f) const { return f < lines.faces.size() ? lines.faces[f] : 0; }

  size_t n_faces() const { return face_offsets.size() - 1; }
  int face_size(size_t f) const { return face_offsets[f + 1] - face_offsets[f]; }
  void add_face(std::initializer_list<int> vs);
  void add_face(const int* vs, int n);
};

// Flatten a Mesh (with its tags) into Polygons; hole faces are kept and listed in `holes`.
Polygons to_polygons(const Mesh& mesh);

//! \brief Newell's vector of the polygon with n corners at(0) .. at(n - 1) (each indexable by
//! 0..2): twice its vector area, i.e. the normal times twice the area (exact for planar polygons,
//! a robust average of a non-planar one); zero for a degenerate polygon.
template <class At>
Vec3 newell_vector(int n, At at) {
  Vec3 v(0, 0, 0);
  for (int i = 0; i < n; ++i) {
    const auto& a = at(i);
    const auto& b = at((i + 1) % n);
    v += Vec3((a[1] - b[1]) * (a[2] + b[2]), (a[2] - b[2]) * (a[0] + b[0]), (a[0] - b[0]) * (a[1] + b[1]));
  }
  return v;
}

}  // namespace subdiv
