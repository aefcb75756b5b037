#include "subdiv/refine/refine_level.h"

#include <algorithm>
#include <cstring>

namespace subdiv {

namespace {

// Sdc::Crease::SubdivideEdgeSharpnessAtVertex for Chaikin (Chaikin 1974 applied to
// sharpness): 3/4 of the edge's own sharpness + 1/4 of the average of the other
// semi-sharp edges at the vertex, minus one. Float arithmetic as in OpenSubdiv.
inline Sharpness chaikin_child_sharpness(Sharpness s, int valence, float semi_sum, int semi_count) {
  if (valence < 2) return decrement_sharpness(s);
  if (s <= 0.0f) return 0.0f;
  if (is_infinite(s)) return kSharpnessInfinite;
  if (semi_count > 1) {
    float avg = (semi_sum - s) / static_cast<float>(semi_count - 1);
    s = (0.75f * s) + (0.25f * avg);
  }
  s -= 1.0f;
  return s > 0.0f ? s : 0.0f;
}

}  // namespace

void refine_connectivity(const Level& p, Level& c) {
  const int nF = p.n_faces(), nE = p.n_edges(), nV = p.n_vertices;
  const int nFV = static_cast<int>(p.face_verts.size());
  // Far's default child vertex order: from vertices, from faces, from edges.
  const int VF = nV, VE = nV + nF;
  c.n_vertices = nF + nE + nV;
  c.face_offsets.clear();
  c.face_verts.resize(4 * static_cast<size_t>(nFV));
  c.face_edges.resize(4 * static_cast<size_t>(nFV));
  const int cE = nFV + 2 * nE;
  c.edge_verts.resize(2 * static_cast<size_t>(cE));
  c.edge_n_faces.resize(cE);
  c.vertex_n_edges.resize(c.n_vertices);
  c.vertex_n_faces.resize(c.n_vertices);

  const int* fv = p.face_verts.data();
  const int* fe = p.face_edges.data();
  const int* ev = p.edge_verts.data();
  int* cfv = c.face_verts.data();
  int* cfe = c.face_edges.data();
  int* cev = c.edge_verts.data();

  auto child_edge_at = [&](int e, int v) { return nFV + 2 * e + (ev[2 * e] != v); };
  if (p.all_quads()) {
    for (int f = 0; f < nF; ++f) {
      const int b = 4 * f;
      for (int j = 0; j < 4; ++j) {
        const int v = fv[b + j], en = fe[b + j], ep = fe[b + ((j + 3) & 3)];
        int* q = cfv + 4 * (b + j);
        int* qe = cfe + 4 * (b + j);
        q[j] = v;
        q[(j + 1) & 3] = VE + en;
        q[(j + 2) & 3] = VF + f;
        q[(j + 3) & 3] = VE + ep;
        qe[j] = child_edge_at(en, v);
        qe[(j + 1) & 3] = b + j;
        qe[(j + 2) & 3] = b + ((j + 3) & 3);
        qe[(j + 3) & 3] = child_edge_at(ep, v);
        cev[2 * (b + j)] = VF + f;
        cev[2 * (b + j) + 1] = VE + en;
      }
      c.vertex_n_edges[VF + f] = 4;
      c.vertex_n_faces[VF + f] = 4;
    }
  } else {
    for (int f = 0; f < nF; ++f) {
      const int b = p.face_begin(f), n = p.face_size(f);
      for (int j = 0; j < n; ++j) {
        const int jp = j ? j - 1 : n - 1;
        const int v = fv[b + j], en = fe[b + j], ep = fe[b + jp];
        int* q = cfv + 4 * (b + j);
        int* qe = cfe + 4 * (b + j);
        int r = n == 4 ? j : 0;  // Far rotates quads' children, not other faces'
        q[r] = v;
        q[(r + 1) & 3] = VE + en;
        q[(r + 2) & 3] = VF + f;
        q[(r + 3) & 3] = VE + ep;
        qe[r] = child_edge_at(en, v);
        qe[(r + 1) & 3] = b + j;
        qe[(r + 2) & 3] = b + jp;
        qe[(r + 3) & 3] = child_edge_at(ep, v);
        cev[2 * (b + j)] = VF + f;
        cev[2 * (b + j) + 1] = VE + en;
      }
      c.vertex_n_edges[VF + f] = n;
      c.vertex_n_faces[VF + f] = n;
    }
  }
  std::memset(c.edge_n_faces.data(), 2, nFV);
  for (int e = 0; e < nE; ++e) {
    const int k = nFV + 2 * e;
    cev[2 * k] = VE + e;
    cev[2 * k + 1] = ev[2 * e];
    cev[2 * k + 2] = VE + e;
    cev[2 * k + 3] = ev[2 * e + 1];
    const int nf = p.edge_n_faces[e];
    c.edge_n_faces[k] = c.edge_n_faces[k + 1] = static_cast<std::uint8_t>(nf);
    c.vertex_n_edges[VE + e] = 2 + nf;
    c.vertex_n_faces[VE + e] = 2 * nf;
  }
  std::memcpy(c.vertex_n_edges.data(), p.vertex_n_edges.data(), nV * sizeof(int));
  std::memcpy(c.vertex_n_faces.data(), p.vertex_n_faces.data(), nV * sizeof(int));
}

void refine_tags(const Level& p, const SchemeOptions& options, Level& c, RefineScratch& scratch) {
  const int nF = p.n_faces(), nE = p.n_edges(), nV = p.n_vertices;
  const int nFV = static_cast<int>(p.face_verts.size());
  const int cE = nFV + 2 * nE;
  const int* ev = p.edge_verts.data();
  c.n_vertices = nF + nE + nV;
  if (p.face_hole.empty()) {
    c.face_hole.clear();
  } else {
    c.face_hole.resize(nFV);
    for (int f = 0; f < nF; ++f)
      for (int i = p.face_begin(f), end = i + p.face_size(f); i < end; ++i) c.face_hole[i] = p.face_hole[f];
  }

  if (!p.has_sharpness()) {
    c.edge_sharpness.clear();
    c.vertex_sharpness.clear();
    return;
  }
  c.edge_sharpness.assign(cE, 0.0f);
  c.vertex_sharpness.assign(c.n_vertices, 0.0f);
  if (!p.vertex_sharpness.empty())
    for (int v = 0; v < nV; ++v) c.vertex_sharpness[v] = decrement_sharpness(p.vertex_sharpness[v]);
  if (p.edge_sharpness.empty()) return;
  const Sharpness* es = p.edge_sharpness.data();
  const bool chaikin = options.crease_method == CreaseMethod::Chaikin;
  if (chaikin) {
    scratch.semi_sum.assign(nV, 0.0f);
    scratch.semi_count.assign(nV, 0);
    for (int e = 0; e < nE; ++e)
      if (is_semi_sharp(es[e]))
        for (int k = 0; k < 2; ++k) {
          scratch.semi_sum[ev[2 * e + k]] += es[e];
          ++scratch.semi_count[ev[2 * e + k]];
        }
  }
  for (int e = 0; e < nE; ++e) {
    const Sharpness s = es[e];
    if (s <= 0.0f) continue;
    for (int k = 0; k < 2; ++k) {
      const int v = ev[2 * e + k];
      c.edge_sharpness[nFV + 2 * e + k] =
          chaikin ? chaikin_child_sharpness(s, p.vertex_n_edges[v], scratch.semi_sum[v], scratch.semi_count[v])
                  : decrement_sharpness(s);
    }
  }
}

void refine_topology(const Level& p, const SchemeOptions& options, Level& c, RefineScratch& scratch) {
  refine_connectivity(p, c);
  refine_tags(p, options, c, scratch);
}

void refine_points(const Level& p, const SchemeOptions& options, const Vec3* P, const Level& c, Vec3* Q,
                   RefineScratch& scratch) {
  const int nF = p.n_faces(), nE = p.n_edges(), nV = p.n_vertices;
  const int nFV = static_cast<int>(p.face_verts.size());
  const int* fv = p.face_verts.data();
  const int* fe = p.face_edges.data();
  const int* ev = p.edge_verts.data();
  Vec3* QV = Q;  // child vertices from vertices, faces, edges (Far's order)
  Vec3* QF = Q + nV;
  Vec3* QE = Q + nV + nF;
  std::memset(static_cast<void*>(QV), 0, sizeof(Vec3) * nV);
  std::memset(static_cast<void*>(QE), 0, sizeof(Vec3) * nE);

  // Face points, scattered into the slots of their edges and corners.
  const bool tri_rule = options.triangle_subdivision == TriangleSubdivision::Smooth && !p.all_quads();
  if (tri_rule) scratch.edge_triangles.assign(nE, 0);
  if (p.all_quads()) {
    for (int f = 0; f < nF; ++f) {
      const int* v = fv + 4 * f;
      const int* e = fe + 4 * f;
      const Vec3 fp = 0.25 * (P[v[0]] + P[v[1]] + P[v[2]] + P[v[3]]);
      QF[f] = fp;
      QE[e[0]] += fp;
      QE[e[1]] += fp;
      QE[e[2]] += fp;
      QE[e[3]] += fp;
      QV[v[0]] += fp;
      QV[v[1]] += fp;
      QV[v[2]] += fp;
      QV[v[3]] += fp;
    }
  } else {
    for (int f = 0; f < nF; ++f) {
      const int b = p.face_begin(f), n = p.face_size(f);
      Vec3 fp(0, 0, 0);
      const double w = 1.0 / n;
      for (int i = 0; i < n; ++i) fp += w * P[fv[b + i]];
      QF[f] = fp;
      for (int i = 0; i < n; ++i) {
        QE[fe[b + i]] += fp;
        QV[fv[b + i]] += fp;
        if (tri_rule && n == 3) ++scratch.edge_triangles[fe[b + i]];
      }
    }
  }

  // Edge points; each edge also adds its ends to the other end's vertex slot.
  const Sharpness* es = p.edge_sharpness.empty() ? nullptr : p.edge_sharpness.data();
  const Sharpness* ces = c.edge_sharpness.empty() ? nullptr : c.edge_sharpness.data();
  for (int e = 0; e < nE; ++e) {
    const int a = ev[2 * e], b = ev[2 * e + 1];
    const Vec3& pa = P[a];
    const Vec3& pb = P[b];
    QV[a] += pb;
    QV[b] += pa;
    const Sharpness s = es ? es[e] : 0.0f;
    const int nf = p.edge_n_faces[e];
    if (s <= 0.0f && nf == 2 && !tri_rule) {
      QE[e] = 0.25 * (pa + pb + QE[e]);
      continue;
    }
    if (s > 0.0f && ces[nFV + 2 * e] > 0.0f && ces[nFV + 2 * e + 1] > 0.0f) {
      QE[e] = 0.5 * (pa + pb);  // crease: the child vertex is a crease as well
      continue;
    }
    // Smooth mask (Sdc assignSmoothMaskForEdge), then blended with the crease mask by the
    // parent sharpness when a semi-sharp edge becomes smooth.
    double vw = 0.25, fw = nf == 2 ? 0.25 : 0.5 / nf;
    if (tri_rule && nf == 2 && scratch.edge_triangles[e] > 0) {
      const double kTri = 0.470;  // Sdc CATMARK_SMOOTH_TRI_EDGE_WEIGHT
      const double f0 = kTri, f1 = scratch.edge_triangles[e] == 2 ? kTri : 0.25;
      fw = 0.5 * (f0 + f1);
      vw = 0.5 * (1.0 - 2.0 * fw);
    }
    if (s > 0.0f) {
      const double pw = s, cw = 1.0 - pw;
      vw = pw * 0.5 + cw * vw;
      fw *= cw;
    }
    QE[e] = vw * (pa + pb) + fw * QE[e];
  }

  // Vertex points. Without any sharpness every vertex is smooth.
  if (!p.has_sharpness()) {
    for (int v = 0; v < nV; ++v) {
      const double n = p.vertex_n_edges[v];
      QV[v] = ((n - 2.0) / n) * P[v] + (1.0 / (n * n)) * QV[v];
    }
    return;
  }

  // Crease bookkeeping per vertex: sharp edges at the parent and child levels.
  auto& info = scratch.crease;
  info.assign(nV, RefineScratch::VertexCrease{});
  const bool uniform = options.crease_method == CreaseMethod::Uniform;
  if (es) {
    for (int e = 0; e < nE; ++e) {
      const Sharpness s = es[e];
      if (s <= 0.0f) continue;
      for (int k = 0; k < 2; ++k) {
        const int v = ev[2 * e + k], o = ev[2 * e + 1 - k];
        auto& I = info[v];
        ++I.parent_sharp;
        I.parent_sum += P[o];
        const Sharpness cs = ces[nFV + 2 * e + k];
        if (cs > 0.0f) {
          ++I.child_sharp;
          I.child_sum += P[o];
        }
        // Sdc::Crease::ComputeFractionalWeightAtVertex: which sharp edges decay to smooth.
        if (uniform ? s <= 1.0f : cs <= 0.0f) {
          ++I.transitions;
          I.transition_sum += s;
        }
      }
    }
  }
  const Sharpness* pvs = p.vertex_sharpness.empty() ? nullptr : p.vertex_sharpness.data();
  const Sharpness* cvs = c.vertex_sharpness.data();
  for (int v = 0; v < nV; ++v) {
    const auto& I = info[v];
    const double n = p.vertex_n_edges[v];
    const Sharpness vs = pvs ? pvs[v] : 0.0f;
    const VertexRule pr = vertex_rule(vs, I.parent_sharp);
    auto smooth = [&] { return ((n - 2.0) / n) * P[v] + (1.0 / (n * n)) * QV[v]; };
    if (pr == VertexRule::Smooth || pr == VertexRule::Dart) {
      QV[v] = smooth();
      continue;
    }
    const Vec3 pp = pr == VertexRule::Crease ? 0.75 * P[v] + 0.125 * I.parent_sum : P[v];
    const VertexRule cr = vertex_rule(cvs[v], I.child_sharp);
    if (cr == pr) {
      QV[v] = pp;
      continue;
    }
    const Vec3 cp = (cr == VertexRule::Smooth || cr == VertexRule::Dart) ? smooth()
                    : cr == VertexRule::Crease                           ? 0.75 * P[v] + 0.125 * I.child_sum
                                                                         : P[v];
    const double pw = fractional_weight(I.transitions, I.transition_sum, vs, cvs[v]), cw = 1.0 - pw;
    QV[v] = pw * pp + cw * cp;
  }
}

}  // namespace subdiv
