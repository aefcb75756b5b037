// Face-varying refinement (subdiv/refine/fvar_refine.h) against OpenSubdiv Far's
// PrimvarRefinerReal<double>::InterpolateFaceVarying: every ../shared shape with texture
// coordinates, every FVarLinearInterpolation mode, levels 1-3, each face corner's value within
// 1e-12; and vertex attributes against Far's Interpolate / InterpolateVarying.
#include "osd_oracle.h"

#include "subdiv/refine/fvar_refine.h"

#include <iostream>
#include <random>

namespace subdiv::test {
namespace {

struct Uv {
  double p[4] = {0, 0, 0, 0};
  void Clear(void* = nullptr) { p[0] = p[1] = p[2] = p[3] = 0; }
  void AddWithWeight(const Uv& s, double w) {
    for (int d = 0; d < 4; ++d) p[d] += w * s.p[d];
  }
};

// A Far refiner of `mesh` with its "uv" channel as fvar channel 0, refined `levels` times.
std::unique_ptr<osd::TopologyRefiner> far_fvar_refiner(const Mesh& mesh, FVarInterpolation mode, int levels) {
  const FaceVarying& uv = *mesh.data.channel("uv");
  sdc::Options o = osd_options(mesh);
  o.SetFVarLinearInterpolation(static_cast<sdc::Options::FVarLinearInterpolation>(static_cast<int>(mode)));
  std::unique_ptr<osd::TopologyRefiner> r = far_base_refiner(mesh, o, uv.n_values(), uv.corners.data());
  osd::TopologyRefiner::UniformOptions uo(levels);
  uo.fullTopologyInLastLevel = true;
  r->RefineUniform(uo);
  return r;
}

// Largest difference, per face corner of level K, between our values and Far's.
double max_fvar_error(const Mesh& mesh, FVarInterpolation mode, int K) {
  const FaceVarying& uv = *mesh.data.channel("uv");
  auto far = far_fvar_refiner(mesh, mode, K);
  osd::PrimvarRefinerReal<double> pr(*far);
  std::vector<std::vector<Uv>> lv(K + 1);
  lv[0].resize(uv.n_values());
  for (int i = 0; i < uv.n_values(); ++i)
    for (int d = 0; d < uv.dim; ++d) lv[0][i].p[d] = uv.values[size_t(i) * uv.dim + d];
  for (int k = 1; k <= K; ++k) {
    lv[k].resize(far->GetLevel(k).GetNumFVarValues(0));
    Uv* dst = lv[k].data();
    pr.InterpolateFaceVarying(k, lv[k - 1].data(), dst, 0);
  }
  SchemeOptions opts;
  const Level base = level_from_mesh(mesh, &opts);
  RefineData data;
  data.channels.push_back(fvar_base_level(base, mesh.boundary, mode, uv.corners, uv.values, uv.dim));
  UniformRefiner R;
  R.refine(base, mesh_points(mesh), opts, K, data);
  const Level& L = R.level();
  const auto& FL = far->GetLevel(K);
  EXPECT_EQ(L.n_faces(), FL.GetNumFaces());
  double err = 0;
  for (int f = 0; f < L.n_faces() && f < FL.GetNumFaces(); ++f) {
    auto fvals = FL.GetFaceFVarValues(f, 0);
    for (int i = 0; i < L.face_size(f); ++i) {
      const int ours = data.channels[0].corner_value(L, L.face_begin(f) + i);
      for (int d = 0; d < uv.dim; ++d)
        err = std::max(err, std::abs(data.channels[0].values[size_t(ours) * uv.dim + d] - lv[K][fvals[i]].p[d]));
    }
  }
  return err;
}

const char* mode_name(int m) {
  static const char* names[] = {"none", "corners-only", "corners-plus1", "corners-plus2", "boundaries", "all"};
  return names[m];
}

std::vector<std::string> shapes_with_uv() {
  std::vector<std::string> hedit;
  std::vector<std::string> all = shared_shapes(&hedit);
  all.insert(all.end(), hedit.begin(), hedit.end());  // Far ignores the edits, so do we
  std::vector<std::string> out;
  for (const auto& p : all) {
    std::ifstream in(p);
    std::string line;
    while (std::getline(in, line))
      if (line.rfind("vt ", 0) == 0) {
        out.push_back(p);
        break;
      }
  }
  std::sort(out.begin(), out.end());
  return out;
}

TEST(FVarRefineOsd, SharedShapesEveryModeLevels1to3) {
  SUBDIV_REQUIRE_SHARED();
  const auto shapes = shapes_with_uv();
  ASSERT_GE(shapes.size(), 60u);
  int compared = 0;
  for (const auto& path : shapes) {
    const std::string name = std::filesystem::path(path).filename().string();
    Mesh mesh;
    try {
      mesh = read_mesh(path, quiet_read(false));
    } catch (const MeshError&) {
      mesh = read_mesh(path, quiet_read(true));  // non-manifold: Far refines the repaired mesh alike
    }
    if (!mesh.data.channel("uv")) {
      std::cout << "  " << name << ": texture coordinates dropped by the non-manifold repair, skipped\n";
      continue;
    }
    double worst = 0;
    for (int mode = 0; mode <= 5; ++mode)
      for (int K = 1; K <= 3; ++K) {
        const double e = max_fvar_error(mesh, static_cast<FVarInterpolation>(mode), K);
        EXPECT_LE(e, 1e-12) << name << " mode " << mode_name(mode) << " level " << K;
        worst = std::max(worst, e);
      }
    ++compared;
    std::cout << "  " << name << ": max |ours - Far| over 6 modes x levels 1-3 = " << worst << "\n";
  }
  EXPECT_GE(compared, 60);
}

// Programmatic seams with semi-sharp creases and corners (the shared shapes have few of them
// next to seams): a grid cut into two UV islands along a semi-sharp crease and a dart.
TEST(FVarRefineOsd, SeamsWithSemiSharpCreases) {
  for (CreaseMethod method : {CreaseMethod::Uniform, CreaseMethod::Chaikin}) {
    Mesh m = grid_mesh(4, 4);
    m.crease_method = method;
    // UV: per-vertex (x, y), but faces with x >= 2 get their own island (offset by 10).
    FaceVarying uv;
    uv.dim = 2;
    std::vector<int> island_of(m.n_vertices() * 2, -1);
    for (auto f : m.poly.faces()) {
      Vec3 c(0, 0, 0);
      int n = 0;
      for (auto v : m.poly.fv_ccw_range(f)) c += m.poly.point(v), ++n;
      const int island = c[0] / n >= 2.0 ? 1 : 0;
      for (auto v : m.poly.fv_ccw_range(f)) {
        int& idx = island_of[2 * v.idx() + island];
        if (idx < 0) {
          idx = uv.n_values();
          uv.values.push_back(m.poly.point(v)[0] + 10 * island + 0.1 * std::sin(3.0 * v.idx()));
          uv.values.push_back(m.poly.point(v)[1] + 0.1 * std::cos(2.0 * v.idx()));
        }
        uv.corners.push_back(idx);
      }
    }
    m.data.fvar.push_back(uv);
    // The seam x = 2 semi-sharp, part of it sharper; a semi-sharp edge crossing it; a corner.
    for (int y = 0; y < 4; ++y) set_crease(m, 5 * y + 2, 5 * (y + 1) + 2, y == 1 ? 2.5 : 1.3);
    set_crease(m, 5 * 2 + 1, 5 * 2 + 2, 1.7);
    set_crease(m, 5 * 1 + 1, 5 * 1 + 2, 0.6);  // a dart-like semi-sharp edge next to the seam
    m.vertex_sharpness[5 * 2 + 2] = 1.2;
    for (int mode = 0; mode <= 5; ++mode)
      for (int K = 1; K <= 3; ++K)
        EXPECT_LE(max_fvar_error(m, static_cast<FVarInterpolation>(mode), K), 1e-12)
            << (method == CreaseMethod::Uniform ? "uniform" : "chaikin") << " mode " << mode_name(mode) << " level " << K;
  }
}

// Vertex attributes refined as vertex data and as varying data, against Far.
TEST(FVarRefineOsd, VertexAndVaryingAttributes) {
  SUBDIV_REQUIRE_SHARED();
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> U(-1, 1);
  int compared = 0;
  for (const auto& path : shared_shapes()) {
    Mesh mesh;
    try {
      mesh = read_mesh(path, quiet_read(false));
    } catch (const MeshError&) {
      continue;
    }
    const size_t nv = mesh.n_vertices();
    std::vector<OsdPoint> src(nv);
    for (size_t v = 0; v < nv; ++v)
      for (int d = 0; d < 3; ++d) src[v].p[d] = U(rng);
    for (int d = 0; d < 3; ++d) {
      VertexAttribute a{std::string("a") + char('0' + d), {}, PlyType::Float64};
      for (size_t v = 0; v < nv; ++v) a.values.push_back(src[v].p[d]);
      mesh.data.vertex_attributes.push_back(a);
    }
    for (bool varying : {false, true}) {
      const int K = 3;
      auto far = osd_refiner(mesh, K);
      osd::PrimvarRefinerReal<double> pr(*far);
      std::vector<OsdPoint> a = src, b;
      for (int k = 1; k <= K; ++k) {
        b.assign(far->GetLevel(k).GetNumVertices(), OsdPoint{});
        OsdPoint* dst = b.data();
        if (varying)
          pr.InterpolateVarying(k, a.data(), dst);
        else
          pr.Interpolate(k, a.data(), dst);
        std::swap(a, b);
      }
      DataOptions ro;
      if (varying) ro.varying = {"a0", "a1", "a2"};
      const Polygons out = refine_uniform(mesh, K, {}, ro);
      ASSERT_EQ(out.data.vertex_attributes.size(), 3u);
      ASSERT_EQ(out.points.size(), a.size());
      double err = 0;
      for (int d = 0; d < 3; ++d)
        for (size_t v = 0; v < a.size(); ++v)
          err = std::max(err, std::abs(out.data.vertex_attributes[d].values[v] - a[v].p[d]));
      EXPECT_LE(err, 1e-12) << path << (varying ? " varying" : " vertex");
    }
    ++compared;
  }
  EXPECT_GE(compared, 50);
}

}  // namespace
}  // namespace subdiv::test
