// far_refiner: OpenSubdiv Far refiners for our meshes (far_refiner.h).
#include "far_refiner.h"

#include <opensubdiv/far/topologyDescriptor.h>
#include <opensubdiv/far/topologyRefinerFactory.h>

#include <stdexcept>
#include <vector>

namespace subdiv::test {

OpenSubdiv::Sdc::Options osd_options(const Mesh& mesh) {
  OpenSubdiv::Sdc::Options o;
  switch (mesh.boundary) {
    case BoundaryInterpolation::None:
      o.SetVtxBoundaryInterpolation(OpenSubdiv::Sdc::Options::VTX_BOUNDARY_NONE);
      break;
    case BoundaryInterpolation::EdgeOnly:
      o.SetVtxBoundaryInterpolation(OpenSubdiv::Sdc::Options::VTX_BOUNDARY_EDGE_ONLY);
      break;
    case BoundaryInterpolation::EdgeAndCorner:
      o.SetVtxBoundaryInterpolation(OpenSubdiv::Sdc::Options::VTX_BOUNDARY_EDGE_AND_CORNER);
      break;
  }
  o.SetCreasingMethod(mesh.crease_method == CreaseMethod::Chaikin ? OpenSubdiv::Sdc::Options::CREASE_CHAIKIN
                                                                  : OpenSubdiv::Sdc::Options::CREASE_UNIFORM);
  o.SetTriangleSubdivision(mesh.triangle_subdivision == TriangleSubdivision::Smooth
                               ? OpenSubdiv::Sdc::Options::TRI_SUB_SMOOTH
                               : OpenSubdiv::Sdc::Options::TRI_SUB_CATMARK);
  return o;
}

// The unrefined Far refiner of `mesh`; throws if OpenSubdiv rejects it.
std::unique_ptr<OpenSubdiv::Far::TopologyRefiner> far_base_refiner(const Mesh& mesh) {
  return far_base_refiner(mesh, osd_options(mesh));
}

std::unique_ptr<OpenSubdiv::Far::TopologyRefiner> far_base_refiner(const Mesh& mesh,
                                                                   const OpenSubdiv::Sdc::Options& options,
                                                                   int fvar_values, const int* fvar_indices) {
  const PolyMesh& m = mesh.poly;
  std::vector<int> counts, verts, crease_pairs, corner_verts, holes;
  std::vector<float> crease_w, corner_w;
  for (auto f : m.faces()) {
    int n = 0;
    for (auto v : m.fv_ccw_range(f)) {
      verts.push_back(v.idx());
      ++n;
    }
    counts.push_back(n);
  }
  for (auto e : m.edges()) {
    const double s = e.idx() < static_cast<int>(mesh.edge_sharpness.size()) ? mesh.edge_sharpness[e.idx()] : 0.0;
    if (s <= 0) continue;
    auto h = m.halfedge_handle(e, 0);
    crease_pairs.push_back(m.from_vertex_handle(h).idx());
    crease_pairs.push_back(m.to_vertex_handle(h).idx());
    crease_w.push_back(static_cast<float>(s));
  }
  for (size_t v = 0; v < mesh.vertex_sharpness.size(); ++v)
    if (mesh.vertex_sharpness[v] > 0) {
      corner_verts.push_back(static_cast<int>(v));
      corner_w.push_back(static_cast<float>(mesh.vertex_sharpness[v]));
    }
  for (size_t f = 0; f < mesh.face_hole.size(); ++f)
    if (mesh.face_hole[f]) holes.push_back(static_cast<int>(f));

  OpenSubdiv::Far::TopologyDescriptor desc;
  desc.numVertices = static_cast<int>(m.n_vertices());
  desc.numFaces = static_cast<int>(counts.size());
  desc.numVertsPerFace = counts.data();
  desc.vertIndicesPerFace = verts.data();
  desc.numCreases = static_cast<int>(crease_w.size());
  desc.creaseVertexIndexPairs = crease_pairs.data();
  desc.creaseWeights = crease_w.data();
  desc.numCorners = static_cast<int>(corner_w.size());
  desc.cornerVertexIndices = corner_verts.data();
  desc.cornerWeights = corner_w.data();
  desc.numHoles = static_cast<int>(holes.size());
  desc.holeIndices = holes.data();
  OpenSubdiv::Far::TopologyDescriptor::FVarChannel channel;
  if (fvar_values > 0) {
    channel.numValues = fvar_values;
    channel.valueIndices = fvar_indices;
    desc.numFVarChannels = 1;
    desc.fvarChannels = &channel;
  }
  using Factory = OpenSubdiv::Far::TopologyRefinerFactory<OpenSubdiv::Far::TopologyDescriptor>;
  std::unique_ptr<OpenSubdiv::Far::TopologyRefiner> r(
      Factory::Create(desc, Factory::Options(OpenSubdiv::Sdc::SCHEME_CATMARK, options)));
  if (!r) throw std::runtime_error("OpenSubdiv rejected the mesh");
  return r;
}

}  // namespace subdiv::test
