// Vertex data other than positions (fvar_refine.h, refine_vertex_data): refined as positions or
// linearly, as Far's PrimvarRefiner::Interpolate / InterpolateVarying.
#include "subdiv/refine/fvar_refine.h"

#include <algorithm>

namespace subdiv {

void refine_vertex_data(const Level& p, const SchemeOptions& options, const double* P, int dim, bool smooth,
                        const Level& c, double* Q, RefineScratch& scratch) {
  const int nV = p.n_vertices, nF = p.n_faces(), nE = p.n_edges();
  const size_t D = size_t(dim);
  if (smooth) {
    // Three components at a time through the position kernel (the same masks, bit for bit).
    std::vector<Vec3> a(nV), b(c.n_vertices);
    for (size_t g = 0; g < D; g += 3) {
      const size_t w = std::min<size_t>(3, D - g);
      for (int v = 0; v < nV; ++v) {
        Vec3 x(0, 0, 0);
        for (size_t i = 0; i < w; ++i) x[int(i)] = P[size_t(v) * D + g + i];
        a[v] = x;
      }
      refine_points(p, options, a.data(), c, b.data(), scratch);
      for (int v = 0; v < c.n_vertices; ++v)
        for (size_t i = 0; i < w; ++i) Q[size_t(v) * D + g + i] = b[v][int(i)];
    }
    return;
  }
  // Varying (Far::PrimvarRefiner::InterpolateVarying): linear on faces and edges.
  std::copy_n(P, size_t(nV) * D, Q);
  for (int f = 0; f < nF; ++f) {
    const int bgn = p.face_begin(f), n = p.face_size(f);
    double* q = Q + size_t(nV + f) * D;
    std::fill_n(q, D, 0.0);
    const double w = 1.0 / n;
    for (int i = 0; i < n; ++i)
      for (size_t d = 0; d < D; ++d) q[d] += w * P[size_t(p.face_verts[bgn + i]) * D + d];
  }
  for (int e = 0; e < nE; ++e) {
    double* q = Q + size_t(nV + nF + e) * D;
    const double *x = P + size_t(p.edge_verts[2 * e]) * D, *y = P + size_t(p.edge_verts[2 * e + 1]) * D;
    for (size_t d = 0; d < D; ++d) q[d] = 0.5 * (x[d] + y[d]);
  }
}

}  // namespace subdiv
