"""Bad input raises ValueError (bad arguments) or RuntimeError (the rest) with the CLI's message."""
import numpy as np
import pytest

import subdiv
from conftest import shared_model

QUAD_V = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]], float)


def test_mesh_bad_arrays():
    with pytest.raises(ValueError, match=r"\(n, 3\)"):
        subdiv.Mesh(np.zeros((4, 2)), [[0, 1, 2, 3]])
    with pytest.raises(ValueError, match="float64"):
        subdiv.Mesh(np.array([["a", "b", "c"]] * 4), [[0, 1, 2, 3]])
    V = QUAD_V.copy()
    V[2, 1] = np.nan
    with pytest.raises(ValueError, match=r"V\[2\] is not finite"):
        subdiv.Mesh(V, [[0, 1, 2, 3]])
    with pytest.raises(ValueError, match=r"vertex index 7 out of range \[0, 4\)"):
        subdiv.Mesh(QUAD_V, [[0, 1, 2, 7]])
    with pytest.raises(ValueError, match="integer array"):
        subdiv.Mesh(QUAD_V, np.array([[0, 1, 2, 3]], float))
    with pytest.raises(ValueError, match="at least 3"):
        subdiv.Mesh(QUAD_V, [[0, 1]])


def test_mesh_non_manifold_message_is_the_readers(cli, tmp_path):
    path = shared_model("opensubdiv/catmark_nonman_edges.obj")
    r = cli("info", path, check=False)
    assert r.returncode != 0
    with pytest.raises(RuntimeError) as e:  # from a file: RuntimeError, the CLI's message
        subdiv.read_mesh(path)
    assert str(e.value) in r.stderr
    # Non-manifold arrays: a bad argument (ValueError), the reader's message.
    V = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0], [1, 0, 1], [0, 0, 1], [1, 0, -1], [0, 0, -1]], float)
    with pytest.raises(ValueError, match=r"<arrays>: non-manifold edge 0-1 \(0-based vertices\) is used by 3 faces"):
        subdiv.Mesh(V, [[0, 1, 2, 3], [1, 0, 5, 4], [0, 1, 6, 7]])


def test_read_mesh_missing_file(cli, tmp_path):
    missing = tmp_path / "nope.obj"
    r = cli("info", missing, check=False)
    with pytest.raises(RuntimeError) as e:
        subdiv.read_mesh(str(missing))
    assert str(e.value) in r.stderr


def test_evaluate_bad_samples():
    m = subdiv.read_mesh(shared_model("opensubdiv/catmark_cube.obj"))
    ev = subdiv.Evaluator(m)
    with pytest.raises(ValueError, match=r"face 6 out of range \[0, 6\)"):
        ev.evaluate(np.array([6]), np.array([0.5]), np.array([0.5]))
    with pytest.raises(ValueError, match=r"outside the domain of face 1 \(\[0,1\]\^2\)"):
        ev.evaluate(np.array([1]), np.array([1.5]), np.array([0.5]))
    with pytest.raises(ValueError, match="equal lengths"):
        ev.evaluate(np.array([1, 2]), np.array([0.5]), np.array([0.5]))
    with pytest.raises(ValueError, match="finite"):
        ev.evaluate(np.array([1]), np.array([np.nan]), np.array([0.5]))
    with pytest.raises(ValueError, match="integer"):
        ev.evaluate(np.array([1.0]), np.array([0.5]), np.array([0.5]))


def test_unknown_energy_and_options(cli):
    path = shared_model("opensubdiv/catmark_cube.obj")
    m = subdiv.read_mesh(path)
    r = cli("optimize", path, "--energy", "wilmore=1", "-o", "/tmp/never.obj", check=False)
    with pytest.raises(ValueError) as e:
        subdiv.optimize(m, energy={"wilmore": 1.0})
    # The CLI's message names the term the same way.
    assert str(e.value).split(": ", 1)[1] in r.stderr
    with pytest.raises(ValueError, match="solver"):
        subdiv.optimize(m, solver="newton")
    with pytest.raises(ValueError, match="level"):
        subdiv.refine(m, -1)
    with pytest.raises(ValueError, match="unknown field"):
        subdiv.tessellate(m, level=2, fields=("curl",))
    with pytest.raises(ValueError, match="tol"):
        subdiv.integrate(m, tol=-1)


def test_refine_memory_guard():
    m = subdiv.read_mesh(shared_model("meshes/spot_control_mesh.obj"))
    with pytest.raises(RuntimeError, match="memory|fit|32-bit"):
        subdiv.refine(m, 14)


def test_tessellate_memory_guard():
    m = subdiv.read_mesh(shared_model("meshes/spot_control_mesh.obj"))
    with pytest.raises(RuntimeError, match="memory|MemAvailable|budget"):
        subdiv.tessellate(m, level=100000)
