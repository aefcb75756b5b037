"""examples/python as CI runs them (no windows: matplotlib's Agg backend): the analytic test, the
fairing loop, and the Dask batch on ../shared models with two local workers, its table checked
against the CLI."""
import csv
import os
import subprocess
import sys

import pytest

from conftest import ROOT, shared_model

EX = ROOT / "examples" / "python"


def run(*args):
    r = subprocess.run([sys.executable, *map(str, args)], capture_output=True, text=True, env=os.environ, timeout=300)
    assert r.returncode == 0, r.stdout + r.stderr
    return r.stdout


def test_analytic_test(tmp_path):
    out = run(EX / "analytic_test.py", "-o", tmp_path / "a.png")
    assert (tmp_path / "a.png").stat().st_size > 10000 and "paraboloid" in out


def test_fairing_loop(tmp_path):
    out = run(EX / "fairing_loop.py", "-o", tmp_path / "f.png", "--max-iter", "20")
    assert (tmp_path / "f.png").stat().st_size > 10000 and "callbacks" in out


def test_batch_with_dask_matches_cli(cli, tmp_path):
    pytest.importorskip("dask.distributed")
    folder = tmp_path / "meshes"
    folder.mkdir()
    good = ["opensubdiv/catmark_cube.obj", "meshes/spot_control_mesh.obj", "opensubdiv/catmark_torus_creases0.obj"]
    for rel in good + ["opensubdiv/catmark_nonman_edges.obj"]:
        (folder / os.path.basename(rel)).symlink_to(shared_model(rel))
    table = tmp_path / "t.csv"
    out = run(EX / "batch.py", folder, "-o", table, "--workers", "2", "--tol", "1e-6", "--grid", "3")
    assert "4 meshes, 1 failed" in out
    rows = {os.path.basename(r["file"]): r for r in csv.DictReader(open(table))}
    bad = rows["catmark_nonman_edges.obj"]
    ref = cli("info", folder / "catmark_nonman_edges.obj", check=False)
    assert bad["status"] == "error" and bad["error"].split(": ", 1)[1] in ref.stderr
    for rel in good:
        name = os.path.basename(rel)
        j = cli.json("integrate", folder / name, "--json", "--tol", "1e-6", "-q", "--allow-unconverged")
        r = rows[name]
        assert r["status"] == "ok"
        assert float(r["area"]) == j["integrals"]["area"]["value"]
        assert float(r["willmore"]) == j["integrals"]["H2"]["value"]
        assert int(r["euler_characteristic"]) == j["euler_characteristic"]
        # The curvature summary against `eval --grid 3`.
        cli("eval", folder / name, "--grid", "3", "-o", tmp_path / "g.csv")
        pts = [p for p in csv.DictReader(open(tmp_path / "g.csv")) if not int(p["flags"]) & 1]
        assert int(r["samples"]) - int(r["ev_points"]) == len(pts)
        assert float(r["K_max"]) == max(float(p["K"]) for p in pts)
        assert float(r["H_min"]) == min(float(p["H"]) for p in pts)
