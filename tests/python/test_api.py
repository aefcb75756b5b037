"""Each function of the module on ../shared models, against the CLI on the same input
(equality, not closeness) or an independent check (evaluate vs tessellate, stencils vs evaluate)."""
import csv

import numpy as np
import pytest

import subdiv
from conftest import shared_model

SPOT = "meshes/spot_control_mesh.obj"
CUBE_CREASES = "opensubdiv/catmark_cube_creases1.obj"
NGONS = "opensubdiv/catmark_pyramid_creases1.obj"


def test_read_mesh_shapes():
    m = subdiv.read_mesh(shared_model(CUBE_CREASES))  # all quads: one (m, 4) array
    assert m.V.shape == (m.n_vertices, 3) and m.V.dtype == np.float64
    F = m.faces
    assert isinstance(F, np.ndarray) and F.dtype == np.int64 and F.shape == (m.n_faces, 4)
    s = subdiv.read_mesh(shared_model(SPOT))  # triangles, quads and pentagons: a list of arrays
    assert isinstance(s.faces, list) and sorted({len(f) for f in s.faces}) == [3, 4, 5]


def test_mesh_from_arrays_round_trip(tmp_path):
    m = subdiv.read_mesh(shared_model(SPOT))
    m2 = subdiv.Mesh(m.V, m.faces)
    same_faces = lambda a, b: len(a) == len(b) and all(np.array_equal(x, y) for x, y in zip(a, b))
    assert np.array_equal(m2.V, m.V) and same_faces(m2.faces, m.faces)
    subdiv.write_mesh(str(tmp_path / "out.obj"), m2)
    m3 = subdiv.read_mesh(str(tmp_path / "out.obj"))
    assert np.array_equal(m3.V, m.V) and same_faces(m3.faces, m.faces)


def test_mixed_polygons_and_tags():
    V = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0], [2, 0.5, 0]], float)
    m = subdiv.Mesh(V, [[0, 1, 2, 3], [1, 4, 2]], creases=[(1, 2, 2.0)], corners=[(0, 3.0)], holes=None)
    F = m.faces
    assert isinstance(F, list) and [list(f) for f in F] == [[0, 1, 2, 3], [1, 4, 2]]
    info = m.info()
    assert info["creases"]["edges"] == 1 and info["corners"] == 1 and info["faces"] == 2


@pytest.mark.parametrize("rel", [SPOT, CUBE_CREASES, NGONS])
def test_info_equals_cli(cli, rel):
    path = shared_model(rel)
    assert subdiv.read_mesh(path).info() == cli.json("info", path, "--json")


@pytest.mark.parametrize("rel,level,limit", [(SPOT, 2, False), (CUBE_CREASES, 3, True), (NGONS, 2, True)])
def test_refine_equals_cli(cli, tmp_path, rel, level, limit):
    path = shared_model(rel)
    out = tmp_path / "r.obj"
    cli("refine", path, "-l", level, "-o", out, "-q", *(["--limit"] if limit else []))
    ref = subdiv.read_mesh(str(out))  # the OBJ writer's numbers read back to the same doubles
    r = subdiv.refine(subdiv.read_mesh(path), level, limit=limit)
    assert np.array_equal(r.V, ref.V)
    assert np.array_equal(r.faces, ref.faces)
    assert r.info()["creases"] == ref.info()["creases"]


def random_samples(ev, mesh, n, seed=1):
    rng = np.random.default_rng(seed)
    faces = rng.integers(0, mesh.n_faces, n)
    u, v = rng.random(n), rng.random(n)
    sizes = np.array([len(f) for f in mesh.faces]) if isinstance(mesh.faces, list) else None
    if sizes is not None:  # n-gons: (u, v) in a random quad sub-face (Bfr's layout)
        for i, f in enumerate(faces):
            k = sizes[f]
            if k != 4:
                udim = 2 + (k > 4) if k < 10 else 1 + int(np.sqrt(k - 1))
                s = rng.integers(0, k)
                u[i], v[i] = s % udim + 0.5 * u[i], s // udim + 0.5 * v[i]
    return faces, u, v


@pytest.mark.parametrize("rel", [SPOT, CUBE_CREASES, NGONS])
def test_evaluate_equals_cli(cli, tmp_path, rel):
    path = shared_model(rel)
    m = subdiv.read_mesh(path)
    ev = subdiv.Evaluator(m)
    face, u, v = random_samples(ev, m, 300)
    # EV corners too (flags 1: NaN curvature), as the CLI writes them.
    face, u, v = np.r_[face, [0]], np.r_[u, [0.0]], np.r_[v, [0.0]]
    at = tmp_path / "at.csv"
    at.write_text("face,u,v\n" + "".join(f"{f},{a!r},{b!r}\n" for f, a, b in zip(face, u, v)))
    cli("eval", path, "--at", at, "-o", tmp_path / "e.csv")
    rows = list(csv.DictReader(open(tmp_path / "e.csv")))
    r = ev.evaluate(face, u, v)
    col = lambda *names: np.array([[float(row[n]) for n in names] for row in rows])
    eq = lambda a, b: np.array_equal(a, b, equal_nan=True)
    assert eq(r.P, col("x", "y", "z"))
    for name, attr in [("du", r.Du), ("dv", r.Dv), ("duu", r.Duu), ("duv", r.Duv), ("dvv", r.Dvv)]:
        assert eq(attr, col(f"{name}_x", f"{name}_y", f"{name}_z")), name
    assert eq(r.N, col("nx", "ny", "nz"))
    for name in ["K", "H", "k1", "k2"]:
        assert eq(getattr(r, name), col(name)[:, 0]), name
    assert np.array_equal(r.flags, col("flags")[:, 0].astype(np.int32))
    assert r.P.shape == (len(face), 3) and r.K.shape == (len(face),)


@pytest.mark.parametrize("rel", [SPOT, CUBE_CREASES])
def test_integrate_equals_cli(cli, rel):
    path = shared_model(rel)
    ref = cli.json("integrate", path, "--json", "--tol", "1e-7", "-q", "--allow-unconverged")
    got = subdiv.integrate(subdiv.read_mesh(path), tol=1e-7)
    ref.pop("seconds"), got.pop("seconds")
    assert got == ref


def test_tessellate_points_lie_on_the_limit_surface():
    m = subdiv.read_mesh(shared_model(SPOT))
    V, F, fields = subdiv.tessellate(m, level=4, fields=("face", "u", "v", "K", "N"))
    assert V.shape[1] == 3 and F.shape[1] == 3 and F.max() < len(V)
    r = subdiv.Evaluator(m).evaluate(fields["face"].astype(np.int64), fields["u"], fields["v"])
    assert np.array_equal(r.P, V)
    assert np.array_equal(r.K, fields["K"], equal_nan=True)
    V2, F2, f2 = subdiv.tessellate(m, tolerance=1e-3)
    assert f2 == {} and len(V2) > 0


def test_optimize_equals_cli_and_callback(cli, tmp_path):
    path = shared_model("opensubdiv/catmark_cube.obj")
    rep = tmp_path / "rep.json"
    cli("optimize", path, "--energy", "willmore=1", "--force", "--max-iter", 15, "-o", tmp_path / "o.obj", "--report", rep, "-q",
        "--allow-unconverged")
    import json
    ref = json.loads(rep.read_text())
    m = subdiv.read_mesh(path)
    V0 = m.V.copy()
    seen = []
    out, report = subdiv.optimize(m, energy={"willmore": 1.0}, max_iter=15,
                                  callback=lambda it, e: seen.append((it, e["willmore"])))
    assert np.array_equal(m.V, V0)  # the input is untouched
    assert np.array_equal(out.V, subdiv.read_mesh(str(tmp_path / "o.obj")).V)
    for key in ["area", "willmore", "thinplate"]:
        assert report["energies_before"][key] == ref["energies_before"][key]
        assert report["energies_after"][key] == ref["energies_after"][key]
    assert report["iterations"] == ref["iterations"] and len(seen) >= 1
    # A callback returning False stops the solve.
    out2, rep2 = subdiv.optimize(m, energy={"willmore": 1.0}, max_iter=200, callback=lambda it, e: it < 2)
    assert rep2["iterations"] <= 3


def test_limit_stencils_reproduce_evaluate():
    scipy = pytest.importorskip("scipy.sparse")
    m = subdiv.read_mesh(shared_model(CUBE_CREASES))
    face, u, v = np.array([0, 2, 5]), np.array([0.3, 0.5, 0.9]), np.array([0.6, 0.1, 0.5])
    S = subdiv.limit_stencils(m, face, u, v)
    assert isinstance(S, scipy.csr_matrix) and S.shape == (6 * 3, m.n_vertices)
    X = S @ m.V
    r = subdiv.Evaluator(m).evaluate(face, u, v)
    scale = np.abs(m.V).max()
    for j, name in enumerate(subdiv.PARTS):
        assert np.allclose(X[j::6], getattr(r, name), rtol=0, atol=1e-12 * scale), name


def test_render_is_the_render_command(cli, tmp_path):
    from subdiv import _paths
    if not _paths.HAVE_RENDER:
        pytest.skip("built without the renderer")
    path = shared_model(CUBE_CREASES)
    cli("render", path, "-o", tmp_path / "cli.png", "--size", "96x64", "--shading", "curvature:mean", "--cage", "-q")
    out = subdiv.render(subdiv.read_mesh(path), tmp_path / "py.png", size="96x64", shading="curvature:mean", cage=True)
    assert out == str(tmp_path / "py.png")
    assert (tmp_path / "py.png").read_bytes() == (tmp_path / "cli.png").read_bytes()
    with pytest.raises(ValueError, match="unknown shading 'bogus'"):
        subdiv.render(subdiv.read_mesh(path), tmp_path / "x.png", shading="bogus")
    assert not (tmp_path / "x.png").exists()


def test_evaluate_reuses_only_arrays_nobody_holds():
    # evaluate() keeps its last two results' arrays and reuses one that no Python object holds;
    # arrays a caller still holds (a whole result or one of its arrays) are never written.
    m = subdiv.read_mesh(shared_model("opensubdiv/catmark_cube.obj"))
    ev = subdiv.Evaluator(m)
    rng = np.random.default_rng(7)
    n = 1000
    face = rng.integers(0, 6, n)
    a, b = (rng.random(n), rng.random(n)), (rng.random(n), rng.random(n))
    ref_a = ev.evaluate(face, *a).P.copy()
    ref_b = ev.evaluate(face, *b).P.copy()
    r1 = ev.evaluate(face, *a)
    kept_K = ev.evaluate(face, *b).K  # one array of a result kept, the result itself dropped
    K_b = kept_K.copy()
    for _ in range(4):
        r = ev.evaluate(face, *b)
        assert np.array_equal(r.P, ref_b)
        del r
    assert np.array_equal(r1.P, ref_a)  # the held result was not overwritten
    assert np.array_equal(kept_K, K_b, equal_nan=True)  # nor the held array
    assert np.array_equal(ev.evaluate(face, *a).P, ref_a)
