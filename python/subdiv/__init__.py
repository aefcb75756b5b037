"""subdiv: exact Catmull-Clark limit surfaces on numpy arrays.

The compiled part (subdiv._subdiv) calls the library code the `subdiv` CLI calls, so the numbers
are the CLI's bit for bit. Arrays: V (n, 3) float64, faces (m, k) int64 (or a list of index
arrays for mixed polygons). Bad arguments raise ValueError, everything else RuntimeError, with
the CLI's one-line message. See docs/API.md.
"""
import json as _json

from . import _subdiv
from ._subdiv import EvalResult, Evaluator, read_mesh, refine, tessellate, write_mesh

__all__ = ["Mesh", "read_mesh", "write_mesh", "refine", "Evaluator", "EvalResult", "integrate", "tessellate", "render",
           "optimize", "limit_stencils"]

Mesh = _subdiv.Mesh


def _info(self):
    """The dict of `subdiv info --json` for this mesh."""
    return _json.loads(self._info_json())


Mesh.info = _info


def integrate(mesh, tol=1e-8):
    """Integrals over the exact limit surface: the dict of `subdiv integrate --json --tol TOL`
    (area, volume, int K, int H, Willmore, thin plate, Gauss-Bonnet terms; `seconds` is this
    call's time)."""
    return _json.loads(_subdiv._integrate_json(mesh, float(tol)))


def optimize(mesh, energy=None, fix=None, keep=None, solver="lbfgs", max_iter=500, callback=None):
    """Fair `mesh` on its exact limit surface (`subdiv optimize`). energy: {"willmore": 1.0,
    "area": ..., "thinplate": ..., "fidelity": ...}; fix: vertex indices or the CLI's selection
    string ("boundary", "0,5,7-12"); keep: None, "volume" or "area"; callback(iteration, energies)
    may return False to stop. Ctrl-C raises KeyboardInterrupt (the input mesh is never changed).
    Returns (Mesh, report dict)."""
    if energy is None:
        energy = {"willmore": 1.0}
    if not isinstance(energy, dict):
        raise ValueError("energy must be a dict such as {'willmore': 1.0}")
    return _subdiv._optimize(mesh, energy, fix, "none" if keep is None else str(keep), str(solver), int(max_iter),
                             callback)


PARTS = ("P", "Du", "Dv", "Duu", "Duv", "Dvv")


def limit_stencils(mesh, face, u, v):
    """Weights over the control vertices of P, Du, Dv, Duu, Duv, Dvv at each (face, u, v): a
    (6 n, n_vertices) scipy.sparse.csr_matrix whose row 6 i + j is part PARTS[j] of sample i
    (so S @ V gives them for control points V), or (indptr, indices, data, shape) without scipy."""
    import numpy as np
    indptr, indices, data, ncols = _subdiv._limit_stencils(mesh, np.asarray(face), np.asarray(u, dtype=float),
                                                           np.asarray(v, dtype=float))
    shape = (len(indptr) - 1, ncols)
    try:
        import scipy.sparse
    except ImportError:
        return indptr, indices, data, shape
    return scipy.sparse.csr_matrix((data, indices, indptr), shape=shape)


def _cli():
    """The `subdiv` CLI next to this module (build tree or install prefix), or $SUBDIV_CLI."""
    import os
    import shutil
    from . import _paths
    for exe in (os.environ.get("SUBDIV_CLI"), *_paths.CLI_CANDIDATES, shutil.which("subdiv")):
        if exe and os.path.isfile(exe) and os.access(exe, os.X_OK):
            return exe
    raise RuntimeError("subdiv.render: the `subdiv` CLI was not found (set SUBDIV_CLI to its path)")


def render(mesh, path, **options):
    """Render `mesh` to the PNG `path` with the `subdiv render` command's options as keywords
    (`size="640x480"`, `shading="mean"`, `level=3`, `cage=True`, `camera=(35, 20, 1)`, ...; an
    underscore stands for a dash: `no_ground=True` is --no-ground). Runs the CLI on the mesh written
    to a temporary OBJ (tags kept), so the image and the messages are the command's: a bad option
    raises ValueError, any other failure RuntimeError. Only when the renderer was built."""
    import os
    import subprocess
    import tempfile
    from . import _paths
    if not _paths.HAVE_RENDER:
        raise RuntimeError("subdiv.render: this build has no renderer (configured without SUBDIV_BUILD_RENDER or its GL stack)")
    exe = _cli()
    with tempfile.TemporaryDirectory(prefix="subdiv-render-") as tmp:
        src = os.path.join(tmp, "mesh.obj")
        write_mesh(src, mesh)
        args = [exe, "render", src, "-o", os.fspath(path), "--quiet"]
        for key, value in options.items():
            flag = "--" + key.replace("_", "-")
            if value is True:
                args.append(flag)
            elif value is False or value is None:
                continue
            elif isinstance(value, (list, tuple)):
                args += [flag, ",".join(str(x) for x in value)]
            else:
                args += [flag, str(value)]
        r = subprocess.run(args, capture_output=True, text=True)
    if r.returncode != 0:
        lines = [l for l in r.stderr.strip().splitlines() if l.strip()]
        message = (lines[-1] if lines else f"subdiv render exited with {r.returncode}").replace(src, "<mesh>")
        # CLI11's option errors (exit 105-115 for parse errors, and the command's own option checks
        # exit 1 naming --option) are bad arguments; the rest is RuntimeError.
        bad_option = r.returncode >= 100 or "--" in message
        raise (ValueError if bad_option else RuntimeError)(message)
    return os.fspath(path)
