"""A command's work over a folder of meshes with Dask (docs/API.md): for every mesh its integrals
(as `subdiv integrate --json`) and a curvature summary (K and H over an N x N grid per face, as
`subdiv eval --grid N` samples them), one task per mesh, on a LocalCluster by default or, unchanged,
on a Dask cluster given by its scheduler address. A failing file is reported in its row (status
"error" and the message) without stopping the batch; a progress bar on stderr; the results as one
CSV (or Parquet with pyarrow) table.
Usage: batch.py FOLDER [-o results.csv] [--scheduler tcp://host:8786] [--workers 2] [--tol 1e-6] [--grid 4]"""
import argparse
import csv
import math
import pathlib
import sys

EXTENSIONS = {".obj", ".off", ".ply"}
COLUMNS = ["file", "status", "error", "vertices", "faces", "area", "volume", "int_K", "willmore", "thinplate",
           "euler_characteristic", "converged", "samples", "K_min", "K_max", "K_mean", "H_min", "H_max", "H_mean",
           "ev_points"]


def grid_samples(mesh, n):
    """(face, u, v) of the CLI's `eval --grid n`: n x n per quad, per quad sub-face of an n-gon."""
    import numpy as np
    c = np.array([0.5]) if n == 1 else np.arange(n) / (n - 1)
    cu, cv = np.meshgrid(c, c)
    cu, cv = cu.ravel(), cv.ravel()
    faces, us, vs = [], [], []
    for f, verts in enumerate(mesh.faces):
        k = len(verts)
        if k == 4:
            faces.append(np.full(cu.size, f)), us.append(cu), vs.append(cv)
            continue
        udim = 2 + (k > 4) if k < 10 else 1 + int(math.sqrt(k - 1))
        for s in range(k):
            faces.append(np.full(cu.size, f)), us.append(s % udim + 0.5 * cu), vs.append(s // udim + 0.5 * cv)
    return np.concatenate(faces), np.concatenate(us), np.concatenate(vs)


def summarize(path, tol, grid):
    """One task: never raises; a failure is a row with status "error"."""
    row = {"file": str(path), "status": "ok", "error": ""}
    try:
        import numpy as np
        import subdiv
        mesh = subdiv.read_mesh(str(path))
        I = subdiv.integrate(mesh, tol=tol)
        ints = I["integrals"]
        face, u, v = grid_samples(mesh, grid)
        r = subdiv.Evaluator(mesh).evaluate(face, u, v)
        ok = (r.flags & 1) == 0
        row.update(vertices=mesh.n_vertices, faces=mesh.n_faces, area=ints["area"]["value"],
                   volume=ints["volume"]["value"] if "volume" in ints else "", int_K=ints["K"]["value"],
                   willmore=ints["H2"]["value"], thinplate=ints["k1^2+k2^2"]["value"],
                   euler_characteristic=I["euler_characteristic"], converged=I["converged"], samples=len(face),
                   K_min=float(r.K[ok].min()), K_max=float(r.K[ok].max()), K_mean=float(r.K[ok].mean()),
                   H_min=float(r.H[ok].min()), H_max=float(r.H[ok].max()), H_mean=float(r.H[ok].mean()),
                   ev_points=int((~ok).sum()))
    except Exception as e:  # noqa: BLE001 -- reported per file, the batch goes on
        row.update(status="error", error=f"{type(e).__name__}: {e}")
    return row


def progress(done, total, width=40):
    filled = int(width * done / max(total, 1))
    sys.stderr.write(f"\rbatch [{'#' * filled}{'.' * (width - filled)}] {done}/{total}")
    sys.stderr.flush()


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("folder")
    ap.add_argument("-o", "--output", default="results.csv")
    ap.add_argument("--scheduler", help="address of a running Dask scheduler (default: a LocalCluster)")
    ap.add_argument("--workers", type=int, default=2, help="LocalCluster worker processes")
    ap.add_argument("--tol", type=float, default=1e-6)
    ap.add_argument("--grid", type=int, default=4)
    args = ap.parse_args(argv)
    files = sorted(p for p in pathlib.Path(args.folder).iterdir() if p.suffix.lower() in EXTENSIONS)
    if not files:
        sys.exit(f"batch: {args.folder}: no .obj, .off or .ply file")
    from dask.distributed import Client, LocalCluster, as_completed
    cluster = None
    if args.scheduler:
        client = Client(args.scheduler)
    else:
        cluster = LocalCluster(n_workers=args.workers, threads_per_worker=1, processes=True, dashboard_address=None)
        client = Client(cluster)
    try:
        futures = [client.submit(summarize, str(f), args.tol, args.grid, key=f"summarize-{i}-{f.name}", pure=False)
                   for i, f in enumerate(files)]
        rows = []
        progress(0, len(futures))
        for fut in as_completed(futures):
            rows.append(fut.result())
            progress(len(rows), len(futures))
        sys.stderr.write("\n")
    finally:
        client.close()
        if cluster is not None:
            cluster.close()
    rows.sort(key=lambda r: r["file"])
    out = pathlib.Path(args.output)
    if out.suffix == ".parquet":
        import pyarrow as pa
        import pyarrow.parquet as pq
        pq.write_table(pa.Table.from_pylist([{c: r.get(c, None) for c in COLUMNS} for r in rows]), out)
    else:
        tmp = out.with_name(out.name + ".tmp")
        with open(tmp, "w", newline="") as f:
            w = csv.DictWriter(f, fieldnames=COLUMNS)
            w.writeheader()
            for r in rows:
                w.writerow({c: r.get(c, "") for c in COLUMNS})
        tmp.replace(out)  # no partial table
    failed = [r for r in rows if r["status"] != "ok"]
    print(f"batch: {len(rows)} meshes, {len(failed)} failed; wrote {out}")
    for r in failed:
        print(f"  {r['file']}: {r['error']}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
