// The Python module `subdiv` (its compiled part, subdiv._subdiv; python/subdiv/__init__.py adds
// the pure-Python layer). Every function calls the library code the CLI calls, with the CLI's
// checks and messages, so that the numbers are the CLI's bit for bit (tests/python). Arrays:
// V (n, 3) float64, faces int64; results are numpy arrays written in place (no copy).
// Errors: ValueError for bad arguments (shape, dtype, NaN, index or (u, v) out of range, an
// unknown energy), RuntimeError for the rest (files, memory budget, evaluation), each with the
// CLI's one-line message.
#include "apps/cli/point_flags.h"
#include "apps/cli/report_json.h"
#include "mesh/mesh_io.h"
#include "mesh/resource.h"
#include "mesh/topology_stats.h"
#include "optimize/fairing.h"
#include "subdiv/eval/differential.h"
#include "subdiv/eval/limit_eval.h"
#include "subdiv/eval/limit_stencil.h"
#include "subdiv/integrals/integrate.h"
#include "subdiv/refine/refine.h"
#include "subdiv/refine/topology.h"
#include "subdiv/tessellate/tessellate.h"

#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <memory>
#include <string>
#include <vector>

namespace py = pybind11;
using namespace subdiv;

namespace {

using DArray = py::array_t<double, py::array::c_style | py::array::forcecast>;
using IArray = py::array_t<std::int64_t, py::array::c_style | py::array::forcecast>;

// A Python-side mesh: the library's Mesh, shared so that evaluators can keep it alive.
struct PyMesh {
  std::shared_ptr<const Mesh> mesh;
};

[[noreturn]] void bad(const std::string& what) { throw py::value_error(what); }

// (n, 3) float64 array -> points, refusing NaN/inf and the readers' coordinate bound.
std::vector<std::array<double, 3>> points_from(const py::array& V) {
  if (V.ndim() != 2 || V.shape(1) != 3) bad("V must be an (n, 3) array, got shape " + std::string(py::str(V.attr("shape"))));
  if (!py::isinstance<py::array_t<double>>(V) && V.dtype().kind() != 'f' && V.dtype().kind() != 'i' &&
      V.dtype().kind() != 'u')
    bad("V must be a float64 array, got dtype " + std::string(py::str(V.dtype())));
  const DArray a = DArray::ensure(V);
  const auto r = a.unchecked<2>();
  std::vector<std::array<double, 3>> out(static_cast<size_t>(r.shape(0)));
  for (py::ssize_t i = 0; i < r.shape(0); ++i)
    for (int c = 0; c < 3; ++c) {
      const double x = r(i, c);
      if (!std::isfinite(x)) bad("V[" + std::to_string(i) + "] is not finite (NaN or inf coordinate)");
      if (std::abs(x) > kMaxCoordinate)
        bad("V[" + std::to_string(i) + "] has a coordinate beyond 1e100 in magnitude");
      out[size_t(i)][size_t(c)] = x;
    }
  return out;
}

int index_from(py::handle h, const char* what) {
  if (!py::isinstance<py::int_>(h) && !(py::hasattr(h, "dtype") && py::str(h.attr("dtype").attr("kind")).cast<std::string>() == "i"))
    bad(std::string(what) + " must be integers, got " + std::string(py::str(py::type::of(h).attr("__name__"))));
  const long long v = h.cast<long long>();
  if (v < 0 || v > std::numeric_limits<int>::max()) bad(std::string(what) + " index " + std::to_string(v) + " out of range");
  return static_cast<int>(v);
}

Polygons polygons_from(const py::array& V, const py::object& F, const py::object& creases, const py::object& corners,
                       const py::object& holes) {
  Polygons p;
  p.points = points_from(V);
  const long n = static_cast<long>(p.points.size());
  auto check_vertex = [&](long long v, const std::string& where) {
    if (v < 0 || v >= n) bad(where + ": vertex index " + std::to_string(v) + " out of range [0, " + std::to_string(n) + ")");
    return static_cast<int>(v);
  };
  if (py::isinstance<py::array>(F)) {
    const py::array Fa = F.cast<py::array>();
    if (Fa.dtype().kind() != 'i' && Fa.dtype().kind() != 'u')
      bad("F must be an integer array, got dtype " + std::string(py::str(Fa.dtype())));
    if (Fa.ndim() != 2 || Fa.shape(1) < 3)
      bad("F must be an (m, k) integer array with k >= 3 or a list of index sequences");
    const IArray fi = IArray::ensure(Fa);
    const auto r = fi.unchecked<2>();
    for (py::ssize_t f = 0; f < r.shape(0); ++f) {
      for (py::ssize_t k = 0; k < r.shape(1); ++k)
        p.face_vertices.push_back(check_vertex(r(f, k), "F[" + std::to_string(f) + "]"));
      p.face_offsets.push_back(static_cast<int>(p.face_vertices.size()));
    }
  } else {
    size_t f = 0;
    for (py::handle face : F) {
      const std::string where = "F[" + std::to_string(f) + "]";
      size_t k = 0;
      for (py::handle v : face) {
        index_from(v, where.c_str());
        p.face_vertices.push_back(check_vertex(v.cast<long long>(), where));
        ++k;
      }
      if (k < 3) bad(where + ": a face needs at least 3 vertices, got " + std::to_string(k));
      p.face_offsets.push_back(static_cast<int>(p.face_vertices.size()));
      ++f;
    }
  }
  if (!creases.is_none()) {  // [(a, b, sharpness), ...] or an (c, 3) array
    size_t i = 0;
    for (py::handle c : creases) {
      const py::sequence s = py::reinterpret_borrow<py::sequence>(c);
      const std::string where = "creases[" + std::to_string(i++) + "]";
      if (py::len(s) != 3) bad(where + ": expected (vertex, vertex, sharpness)");
      const double sh = s[2].cast<double>();
      if (!(sh >= 0) || !std::isfinite(sh)) bad(where + ": sharpness must be finite and >= 0");
      p.creases.push_back({{check_vertex(s[0].cast<long long>(), where), check_vertex(s[1].cast<long long>(), where)}, sh});
    }
  }
  if (!corners.is_none()) {  // [(v, sharpness), ...]
    size_t i = 0;
    for (py::handle c : corners) {
      const py::sequence s = py::reinterpret_borrow<py::sequence>(c);
      const std::string where = "corners[" + std::to_string(i++) + "]";
      if (py::len(s) != 2) bad(where + ": expected (vertex, sharpness)");
      const double sh = s[1].cast<double>();
      if (!(sh >= 0) || !std::isfinite(sh)) bad(where + ": sharpness must be finite and >= 0");
      p.corners.push_back({check_vertex(s[0].cast<long long>(), where), sh});
    }
  }
  if (!holes.is_none()) {
    for (py::handle h : holes) {
      const long long f = h.cast<long long>();
      if (f < 0 || f >= static_cast<long long>(p.n_faces()))
        bad("holes: face index " + std::to_string(f) + " out of range [0, " + std::to_string(p.n_faces()) + ")");
      p.holes.push_back(static_cast<int>(f));
    }
  }
  return p;
}

PyMesh make_mesh(const py::array& V, const py::object& F, const py::object& creases, const py::object& corners,
                 const py::object& holes) {
  const Polygons p = polygons_from(V, F, creases, corners, holes);
  ReadOptions opts;
  opts.warn = [](const std::string&) {};
  try {
    return {std::make_shared<const Mesh>(build_mesh(p, "<arrays>", opts))};
  } catch (const MeshError& e) {  // non-manifold, repeated vertex, crease on no edge: bad arguments
    throw py::value_error(e.what());
  }
}

py::array_t<double> vertices_of(const Mesh& m) {
  py::array_t<double> V({static_cast<py::ssize_t>(m.n_vertices()), py::ssize_t(3)});
  auto w = V.mutable_unchecked<2>();
  for (auto vh : m.poly.vertices()) {
    const Vec3& x = m.poly.point(vh);
    for (int c = 0; c < 3; ++c) w(vh.idx(), c) = x[c];
  }
  return V;
}

// (m, k) int64 when every face has k vertices, else a list of int64 arrays.
py::object faces_of(const Mesh& m) {
  const Polygons p = to_polygons(m);
  const size_t nf = p.n_faces();
  bool same = nf > 0;
  for (size_t f = 1; f < nf && same; ++f) same = p.face_size(f) == p.face_size(0);
  if (same) {
    const int k = p.face_size(0);
    py::array_t<std::int64_t> F({static_cast<py::ssize_t>(nf), static_cast<py::ssize_t>(k)});
    auto w = F.mutable_unchecked<2>();
    for (size_t f = 0; f < nf; ++f)
      for (int i = 0; i < k; ++i) w(f, i) = p.face_vertices[size_t(p.face_offsets[f] + i)];
    return std::move(F);
  }
  py::list out;
  for (size_t f = 0; f < nf; ++f) {
    py::array_t<std::int64_t> a(p.face_size(f));
    for (int i = 0; i < p.face_size(f); ++i) a.mutable_at(i) = p.face_vertices[size_t(p.face_offsets[f] + i)];
    out.append(a);
  }
  return std::move(out);
}

std::string info_json_text(const PyMesh& m) {
  return cli::info_json(m.mesh->source, topology_stats(*m.mesh), {}, false).dump();
}

PyMesh read_mesh_py(const std::string& path) {
  std::vector<std::string> warnings;
  ReadOptions opts;
  opts.warn = [&](const std::string& w) { warnings.push_back(w); };
  Mesh m = read_mesh(path, opts);
  if (!warnings.empty()) {
    py::module_ warnings_mod = py::module_::import("warnings");
    for (const auto& w : warnings) warnings_mod.attr("warn")(w);
  }
  return {std::make_shared<const Mesh>(std::move(m))};
}

PyMesh refine_py(const PyMesh& m, int level, bool limit) {
  if (level < 0) bad("level must be >= 0, got " + std::to_string(level));
  Polygons out;
  {
    py::gil_scoped_release release;
    check_refine_memory(level_from_mesh(*m.mesh), level);
    RefineOptions opts;
    opts.limit = limit;
    out = refine_uniform(*m.mesh, level, opts);
  }
  ReadOptions ro;
  ro.warn = [](const std::string&) {};
  Mesh r = build_mesh(out, m.mesh->source, ro);
  r.source = m.mesh->source;
  return {std::make_shared<const Mesh>(std::move(r))};
}

// The result of Evaluator.evaluate: arrays of n points.
struct EvalResult {
  py::array_t<double> P, Du, Dv, Duu, Duv, Dvv, N;
  py::array_t<double> K, H, k1, k2;
  py::array_t<std::int32_t> flags;
};

// Whether every array of r is held by r alone (no Python object refers to it any more).
bool unshared(const EvalResult& r) {
  const py::handle all[] = {r.P, r.Du, r.Dv, r.Duu, r.Duv, r.Dvv, r.N, r.K, r.H, r.k1, r.k2, r.flags};
  for (const py::handle& a : all)
    if (a.ref_count() != 1) return false;
  return true;
}

struct PyEvaluator {
  std::shared_ptr<const Mesh> mesh;
  std::unique_ptr<LimitEvaluator> eval;
  // The last two results' arrays. A call of the same size reuses one that no Python object holds
  // any more, instead of 200 MB of fresh pages a million points (their first touch, at under
  // 1 GB/s here, was a third of a call: `r = ev.evaluate(...)` in a loop). Arrays the caller still
  // holds are never written; the pool's memory goes with the Evaluator.
  mutable std::vector<EvalResult> pool;

  EvalResult result_arrays(py::ssize_t n) const {
    for (const EvalResult& r : pool)
      if (r.K.shape(0) == n && unshared(r)) return r;
    EvalResult r;
    auto vec3 = [n]() { return py::array_t<double>({n, py::ssize_t(3)}); };
    r.P = vec3(), r.Du = vec3(), r.Dv = vec3(), r.Duu = vec3(), r.Duv = vec3(), r.Dvv = vec3(), r.N = vec3();
    r.K = py::array_t<double>(n), r.H = py::array_t<double>(n), r.k1 = py::array_t<double>(n);
    r.k2 = py::array_t<double>(n);
    r.flags = py::array_t<std::int32_t>(n);
    // newest last; when full, drop a result nobody holds, else the older one
    if (pool.size() == 2) pool.erase(pool.begin() + (unshared(pool[0]) || !unshared(pool[1]) ? 0 : 1));
    pool.push_back(r);
    return r;
  }

  explicit PyEvaluator(const PyMesh& m) : mesh(m.mesh) {
    py::gil_scoped_release release;
    eval = std::make_unique<LimitEvaluator>(*mesh);
  }

  bool sample_ok(std::int64_t f, double u, double v) const {
    return f >= 0 && f < eval->n_faces() && std::isfinite(u) && std::isfinite(v) &&
           eval->face_method(static_cast<int>(f)) != FaceMethod::Hole &&
           eval->face_domain_contains(static_cast<int>(f), u, v);
  }

  // Checks as the CLI's sample reader (apps/cli/sample_csv.cpp), with "sample i: " for "PATH:ROW: ".
  void check_sample(py::ssize_t i, std::int64_t f, double u, double v) const {
    const std::string where = "sample " + std::to_string(i) + ": ";
    if (f < 0 || f >= eval->n_faces())
      bad(where + "face " + std::to_string(f) + " out of range [0, " + std::to_string(eval->n_faces()) + ")");
    if (!std::isfinite(u) || !std::isfinite(v)) bad(where + "(u, v) must be finite");
    const int face = static_cast<int>(f);
    if (eval->face_method(face) == FaceMethod::Hole) bad(where + "face " + std::to_string(face) + " is a hole");
    if (!eval->face_domain_contains(face, u, v)) {
      char buf[96];
      std::snprintf(buf, sizeof buf, "(u, v) = (%.17g, %.17g)", u, v);
      bad(where + buf + " is outside the domain of face " + std::to_string(face) +
          (eval->face_size(face) == 4 ? " ([0,1]^2)" : " (Bfr's quad sub-faces)"));
    }
  }

  EvalResult evaluate(const py::array& face_in, const py::array& u_in, const py::array& v_in) const {
    if (face_in.dtype().kind() != 'i' && face_in.dtype().kind() != 'u')
      bad("face must be an integer array, got dtype " + std::string(py::str(face_in.dtype())));
    const IArray fa = IArray::ensure(face_in);
    const DArray ua = DArray::ensure(u_in), va = DArray::ensure(v_in);
    if (fa.ndim() != 1 || ua.ndim() != 1 || va.ndim() != 1) bad("face, u and v must be 1-D arrays");
    const py::ssize_t n = fa.shape(0);
    if (ua.shape(0) != n || va.shape(0) != n)
      bad("face, u and v must have equal lengths, got " + std::to_string(n) + ", " + std::to_string(ua.shape(0)) +
          ", " + std::to_string(va.shape(0)));
    check_memory(sat_mul(n, 8 * 27 + 4), "evaluate: " + std::to_string(n) + " points");
    const std::int64_t* F = fa.data();
    const double* U = ua.data();
    const double* V = va.data();
    {  // validate in parallel; the first bad sample (lowest index) raises with its message
      std::atomic<py::ssize_t> first_bad{n};
      py::gil_scoped_release release;
      tbb::parallel_for(tbb::blocked_range<py::ssize_t>(0, n, 4096), [&](const tbb::blocked_range<py::ssize_t>& b) {
        for (py::ssize_t i = b.begin(); i < b.end(); ++i)
          if (!sample_ok(F[i], U[i], V[i])) {
            py::ssize_t cur = first_bad.load();
            while (i < cur && !first_bad.compare_exchange_weak(cur, i)) {
            }
            return;
          }
      });
      if (first_bad.load() < n) {
        py::gil_scoped_acquire gil;
        const py::ssize_t i = first_bad.load();
        check_sample(i, F[i], U[i], V[i]);
      }
    }
    EvalResult r = result_arrays(n);
    double* out3[7] = {r.P.mutable_data(),   r.Du.mutable_data(),  r.Dv.mutable_data(), r.Duu.mutable_data(),
                       r.Duv.mutable_data(), r.Dvv.mutable_data(), r.N.mutable_data()};
    double* out1[4] = {r.K.mutable_data(), r.H.mutable_data(), r.k1.mutable_data(), r.k2.mutable_data()};
    std::int32_t* flags = r.flags.mutable_data();
    {
      py::gil_scoped_release release;
      // The CLI's per-point computation (apps/cli/cmd_eval.cpp), in parallel over the points.
      tbb::parallel_for(tbb::blocked_range<py::ssize_t>(0, n, 256), [&](const tbb::blocked_range<py::ssize_t>& b) {
        for (py::ssize_t i = b.begin(); i < b.end(); ++i) {
          const int f = static_cast<int>(F[i]);
          const LimitPoint p = eval->evaluate(f, U[i], V[i]);
          const Differential d = differential(p);
          flags[i] = (p.at_ev || d.undefined_at_ev ? cli::kFlagEv : 0) |
                     (d.degenerate ? cli::kFlagDegenerateNormal : 0) | (d.overflow ? cli::kFlagOverflow : 0) |
                     (p.exact ? 0 : cli::kFlagApproximate);
          const Vec3 normal = std::abs(d.normal.norm() - 1) < 1e-6 ? d.normal : cli::face_fallback_normal(*mesh, f);
          const Vec3* w[7] = {&p.P, &p.Du, &p.Dv, &p.Duu, &p.Duv, &p.Dvv, &normal};
          for (int k = 0; k < 7; ++k)
            for (int c = 0; c < 3; ++c) out3[k][3 * i + c] = (*w[k])[c];
          out1[0][i] = d.K, out1[1][i] = d.H, out1[2][i] = d.k1, out1[3][i] = d.k2;
        }
      });
    }
    return r;
  }
};

std::string integrate_py(const PyMesh& m, double tol) {
  if (!(tol > 0) || !std::isfinite(tol)) bad("tol must be a positive number, got " + std::to_string(tol));
  LimitIntegrals r;
  double seconds = 0;
  std::string why;
  {
    py::gil_scoped_release release;
    IntegrateOptions opts;
    opts.tol = tol;
    const auto start = std::chrono::steady_clock::now();
    r = integrate_limit_surface(*m.mesh, opts);
    seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    why = cli::unconverged_reason(r, tol, has_infinitely_sharp_features(*m.mesh));
  }
  return cli::integrate_json(m.mesh->source, tol, r, why, seconds).dump();
}

py::tuple tessellate_py(const PyMesh& m, const py::object& level, const py::object& tolerance,
                        const std::vector<std::string>& fields) {
  TessellateOptions opts;
  if (!level.is_none() && !tolerance.is_none()) bad("give at most one of level and tolerance");
  if (!level.is_none()) {
    opts.mode = TessMode::Uniform;
    opts.grid = level.cast<int>();
    if (opts.grid < 1) bad("level must be >= 1, got " + std::to_string(opts.grid));
  } else if (!tolerance.is_none()) {
    opts.tolerance = tolerance.cast<double>();
    if (!(opts.tolerance > 0) || !std::isfinite(opts.tolerance)) bad("tolerance must be a positive number");
  }
  static const char* known[] = {"N", "K", "H", "k1", "k2", "dir1", "dir2", "face", "u", "v", "flags"};
  for (const auto& f : fields) {
    bool ok = false;
    for (const char* k : known) ok = ok || f == k;
    if (!ok) bad("unknown field '" + f + "' (known: N, K, H, k1, k2, dir1, dir2, face, u, v, flags)");
  }
  opts.fields = !fields.empty();
  if (opts.mode == TessMode::Uniform) {  // the memory guard of `tessellate --grid N` (apps/cli/guards.cpp)
    std::int64_t patches = 0;
    for (size_t f = 0; f < m.mesh->n_faces(); ++f) {
      if (f < m.mesh->face_hole.size() && m.mesh->face_hole[f]) continue;
      const int n = static_cast<int>(m.mesh->poly.valence(m.mesh->poly.face_handle(static_cast<int>(f))));
      patches += n == 4 ? 1 : n;
    }
    const std::int64_t side = std::int64_t(opts.grid) + 1;
    // Per vertex: its point, evaluation data and fields (~200 bytes); 2 triangles per cell.
    check_memory(sat_add(sat_mul(sat_mul(patches, sat_mul(side, side)), 200),
                         sat_mul(sat_mul(patches, sat_mul(opts.grid, opts.grid)), 2 * 3 * 8)),
                 "tessellate level " + std::to_string(opts.grid));
  }
  Tessellation t;
  {
    py::gil_scoped_release release;
    const LimitEvaluator eval(*m.mesh);
    t = tessellate(*m.mesh, eval, opts);
  }
  const py::ssize_t nv = static_cast<py::ssize_t>(t.n_vertices());
  py::array_t<double> V({nv, py::ssize_t(3)});
  for (py::ssize_t i = 0; i < nv; ++i)
    for (int c = 0; c < 3; ++c) V.mutable_at(i, c) = t.polygons.points[size_t(i)][size_t(c)];
  const py::ssize_t nf = static_cast<py::ssize_t>(t.n_polygons());
  const int k = nf ? t.polygons.face_size(0) : 3;
  bool same = true;
  for (py::ssize_t f = 0; f < nf; ++f) same = same && t.polygons.face_size(size_t(f)) == k;
  if (!same) throw std::runtime_error("tessellate: mixed polygon sizes (internal)");
  py::array_t<std::int64_t> F({nf, py::ssize_t(k)});
  for (py::ssize_t f = 0; f < nf; ++f)
    for (int i = 0; i < k; ++i) F.mutable_at(f, i) = t.polygons.face_vertices[size_t(t.polygons.face_offsets[size_t(f)] + i)];
  py::dict out;
  auto vecs = [&](const std::vector<Vec3>& x) {
    py::array_t<double> a({nv, py::ssize_t(3)});
    for (py::ssize_t i = 0; i < nv; ++i)
      for (int c = 0; c < 3; ++c) a.mutable_at(i, c) = x[size_t(i)][c];
    return a;
  };
  auto scal = [&](const std::vector<double>& x) { return py::array_t<double>(nv, x.data()); };
  for (const auto& f : fields) {
    if (f == "N") out["N"] = vecs(t.normal);
    if (f == "dir1") out["dir1"] = vecs(t.dir1);
    if (f == "dir2") out["dir2"] = vecs(t.dir2);
    if (f == "K") out["K"] = scal(t.K);
    if (f == "H") out["H"] = scal(t.H);
    if (f == "k1") out["k1"] = scal(t.k1);
    if (f == "k2") out["k2"] = scal(t.k2);
    if (f == "u") out["u"] = scal(t.u);
    if (f == "v") out["v"] = scal(t.v);
    if (f == "face") out["face"] = py::array_t<std::int32_t>(nv, t.face.data());
    if (f == "flags") {
      py::array_t<std::int32_t> a(nv);
      for (py::ssize_t i = 0; i < nv; ++i)
        a.mutable_at(i) = (t.at_ev[size_t(i)] ? cli::kFlagEv : 0) | (t.overflow[size_t(i)] ? cli::kFlagOverflow : 0) |
                          (t.approximate[size_t(i)] ? cli::kFlagApproximate : 0);
      out["flags"] = a;
    }
  }
  return py::make_tuple(V, F, out);
}

// --- optimize ---
std::atomic<bool> g_stop{false};
std::atomic<bool> g_interrupted{false};
extern "C" void on_sigint(int) {
  g_interrupted.store(true);
  g_stop.store(true);
}

py::dict integrals_dict(const LimitIntegrals& I) {
  const SurfaceIntegrals& s = I.integrals;
  py::dict d;
  d["area"] = s[Integrand::Area];
  if (I.closed) d["volume"] = s[Integrand::Volume];
  d["willmore"] = s[Integrand::H2];
  d["thinplate"] = s[Integrand::ThinPlate];
  d["K"] = s[Integrand::K];
  d["converged"] = s.converged;
  return d;
}

py::dict terms_dict(const optimize::EnergyTerms& t) {
  py::dict d;
  d["total"] = t.total, d["area"] = t.area, d["volume"] = t.volume, d["willmore"] = t.willmore;
  d["thinplate"] = t.thinplate, d["fidelity"] = t.fidelity;
  return d;
}

py::tuple optimize_py(const PyMesh& m, const py::dict& energy, const py::object& fix, const std::string& keep,
                      const std::string& solver, int max_iter, const py::object& callback) {
  using namespace subdiv::optimize;
  FairingOptions o;
  std::string spec;
  for (auto kv : energy) {
    const std::string name = py::str(kv.first);
    const double w = kv.second.cast<double>();
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.17g", w);
    spec += (spec.empty() ? "" : ",") + name + "=" + buf;
  }
  try {
    o.weights = parse_energy_spec(spec);
  } catch (const std::invalid_argument& e) {
    bad("energy " + spec + ": " + e.what());
  }
  if (solver == "lm") o.solver = Solver::LevenbergMarquardt;
  else if (solver == "dogleg") o.solver = Solver::Dogleg;
  else if (solver == "lbfgs") o.solver = Solver::LBFGS;
  else if (solver == "ncg") o.solver = Solver::NonlinearCG;
  else bad("solver must be one of lm, dogleg, lbfgs, ncg, got '" + solver + "'");
  if (keep == "none") o.keep = Keep::None;
  else if (keep == "volume") o.keep = Keep::Volume;
  else if (keep == "area") o.keep = Keep::Area;
  else bad("keep must be one of None, 'volume', 'area', got '" + keep + "'");
  if (max_iter < 1) bad("max_iter must be >= 1, got " + std::to_string(max_iter));
  o.max_iterations = max_iter;
  o.tol = 1e-9;  // the CLI's --tol default
  const Mesh& mesh = *m.mesh;
  std::vector<char> fixed(mesh.n_vertices(), 0);
  if (!fix.is_none()) {
    try {
      if (py::isinstance<py::str>(fix)) {
        fixed = parse_vertex_selection(mesh, fix.cast<std::string>());
      } else {
        for (py::handle h : fix) {
          const long long v = h.cast<long long>();
          if (v < 0 || v >= static_cast<long long>(mesh.n_vertices()))
            bad("fix: vertex index " + std::to_string(v) + " out of range [0, " + std::to_string(mesh.n_vertices()) + ")");
          fixed[size_t(v)] = 1;
        }
      }
    } catch (const std::invalid_argument& e) {
      bad(std::string("fix: ") + e.what());
    }
  }
  g_stop.store(false);
  g_interrupted.store(false);
  o.stop = &g_stop;
  std::unique_ptr<py::error_already_set> cb_error;
  if (!callback.is_none()) {
    o.on_iteration = [&](const IterationInfo& it) {
      py::gil_scoped_acquire gil;
      if (g_stop.load()) return;
      try {
        const py::object r = callback(it.iteration, terms_dict(it.terms));
        if (!r.is_none() && !r.cast<bool>()) g_stop.store(true);
      } catch (py::error_already_set& e) {
        cb_error = std::make_unique<py::error_already_set>(std::move(e));
        g_stop.store(true);
      }
    };
  }
  // Ctrl-C: our handler sets the stop flag the solver polls (as the CLI's does), the previous
  // handler is restored after the solve, and KeyboardInterrupt is raised.
  struct sigaction sa {}, old {};
  sa.sa_handler = on_sigint;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, &old);
  FairingResult R;
  try {
    py::gil_scoped_release release;
    R = fair(mesh, fixed, o);
  } catch (const std::invalid_argument& e) {
    sigaction(SIGINT, &old, nullptr);
    bad(e.what());
  } catch (...) {
    sigaction(SIGINT, &old, nullptr);
    throw;
  }
  sigaction(SIGINT, &old, nullptr);
  if (g_interrupted.load()) {
    PyErr_SetNone(PyExc_KeyboardInterrupt);
    throw py::error_already_set();
  }
  if (cb_error) throw py::error_already_set(*cb_error);
  py::dict rep;
  rep["status"] = status_name(R.status);
  rep["message"] = R.message;
  rep["iterations"] = R.iterations;
  rep["solver"] = solver_name(o.solver);
  rep["keep"] = keep_name(o.keep);
  rep["energies_before"] = integrals_dict(R.before);
  if (R.after_measured) rep["energies_after"] = integrals_dict(R.after);
  rep["objective_before"] = R.quadrature_before.total;
  rep["objective_after"] = R.quadrature_after.total;
  py::list hist;
  for (const IterationInfo& it : R.history) {
    py::dict h = terms_dict(it.terms);
    h["iteration"] = it.iteration;
    h["gradient_norm"] = it.gradient_norm;
    hist.append(h);
  }
  rep["history"] = hist;
  auto out = std::make_shared<Mesh>(std::move(R.mesh));
  out->source = mesh.source;
  return py::make_tuple(PyMesh{out}, rep);
}

// Limit stencils as CSR triplets: rows are samples x parts (P, Du, Dv, Duu, Duv, Dvv), row
// 6 i + part; columns the control vertices. Derivatives in the face's own chart (chart 0).
py::tuple limit_stencils_py(const PyMesh& m, const py::array& face_in, const py::array& u_in, const py::array& v_in) {
  PyEvaluator check(m);
  const IArray fa = IArray::ensure(face_in);
  const DArray ua = DArray::ensure(u_in), va = DArray::ensure(v_in);
  if (face_in.dtype().kind() != 'i' && face_in.dtype().kind() != 'u') bad("face must be an integer array");
  if (fa.ndim() != 1 || ua.ndim() != 1 || va.ndim() != 1) bad("face, u and v must be 1-D arrays");
  const py::ssize_t n = fa.shape(0);
  if (ua.shape(0) != n || va.shape(0) != n) bad("face, u and v must have equal lengths");
  std::vector<LimitSample> samples(static_cast<size_t>(n));
  for (py::ssize_t i = 0; i < n; ++i) {
    check.check_sample(i, fa.data()[i], ua.data()[i], va.data()[i]);
    samples[size_t(i)] = {static_cast<int>(fa.data()[i]), ua.data()[i], va.data()[i], 0};
  }
  LimitStencilTable t;
  {
    py::gil_scoped_release release;
    t = build_limit_stencils(*m.mesh, samples);
  }
  std::vector<std::int64_t> indptr{0}, indices;
  std::vector<double> data;
  for (int s = 0; s < t.n_samples(); ++s)
    for (int part = 0; part < kStencilParts; ++part) {
      for (long k = t.begin(s); k < t.end(s); ++k) {
        indices.push_back(t.index(s, k));
        data.push_back(t.weight(k)[size_t(part)]);
      }
      indptr.push_back(static_cast<std::int64_t>(indices.size()));
    }
  return py::make_tuple(py::array_t<std::int64_t>(py::ssize_t(indptr.size()), indptr.data()),
                        py::array_t<std::int64_t>(py::ssize_t(indices.size()), indices.data()),
                        py::array_t<double>(py::ssize_t(data.size()), data.data()), t.n_control_vertices());
}

}  // namespace

PYBIND11_MODULE(_subdiv, mod) {
  mod.doc() = "subdiv: exact Catmull-Clark limit surfaces (compiled part; see the package subdiv)";

  py::class_<PyMesh>(mod, "Mesh")
      .def(py::init(&make_mesh), py::arg("V"), py::arg("F"), py::arg("creases") = py::none(),
           py::arg("corners") = py::none(), py::arg("holes") = py::none())
      .def_property_readonly("V", [](const PyMesh& m) { return vertices_of(*m.mesh); })
      .def_property_readonly("faces", [](const PyMesh& m) { return faces_of(*m.mesh); })
      .def_property_readonly("n_vertices", [](const PyMesh& m) { return m.mesh->n_vertices(); })
      .def_property_readonly("n_faces", [](const PyMesh& m) { return m.mesh->n_faces(); })
      .def_property_readonly("source", [](const PyMesh& m) { return m.mesh->source; })
      .def("_info_json", &info_json_text)
      .def("__repr__", [](const PyMesh& m) {
        return "<subdiv.Mesh " + std::to_string(m.mesh->n_vertices()) + " vertices, " +
               std::to_string(m.mesh->n_faces()) + " faces>";
      });

  mod.def("read_mesh", &read_mesh_py, py::arg("path"));
  mod.def("write_mesh", [](const std::string& path, const PyMesh& m) { write_mesh(*m.mesh, path); }, py::arg("path"),
          py::arg("mesh"));
  mod.def("refine", &refine_py, py::arg("mesh"), py::arg("level"), py::arg("limit") = false);

  py::class_<EvalResult>(mod, "EvalResult")
      .def_readonly("P", &EvalResult::P)
      .def_readonly("Du", &EvalResult::Du)
      .def_readonly("Dv", &EvalResult::Dv)
      .def_readonly("Duu", &EvalResult::Duu)
      .def_readonly("Duv", &EvalResult::Duv)
      .def_readonly("Dvv", &EvalResult::Dvv)
      .def_readonly("N", &EvalResult::N)
      .def_readonly("K", &EvalResult::K)
      .def_readonly("H", &EvalResult::H)
      .def_readonly("k1", &EvalResult::k1)
      .def_readonly("k2", &EvalResult::k2)
      .def_readonly("flags", &EvalResult::flags);

  py::class_<PyEvaluator>(mod, "Evaluator")
      .def(py::init<const PyMesh&>(), py::arg("mesh"))
      .def("evaluate", &PyEvaluator::evaluate, py::arg("face"), py::arg("u"), py::arg("v"))
      .def_property_readonly("n_faces", [](const PyEvaluator& e) { return e.eval->n_faces(); });

  mod.def("_integrate_json", &integrate_py, py::arg("mesh"), py::arg("tol"));
  mod.def("tessellate", &tessellate_py, py::arg("mesh"), py::arg("level") = py::none(),
          py::arg("tolerance") = py::none(), py::arg("fields") = std::vector<std::string>{});
  mod.def("_optimize", &optimize_py);
  mod.def("_limit_stencils", &limit_stencils_py);
}
