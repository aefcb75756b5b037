"""evaluate() of 10^6 points from Python (subdiv.Evaluator) on spot's control mesh, the samples
of bench/limit_eval_bench.cpp (uniform over faces, sorted by face, uniform in each face's
domain). Prints the median of 5 runs; compare with limit_eval_bench's BM_OursEvalTBB/2 (the
same evaluations in C++ with TBB; docs/BENCHMARKS.md).
    PYTHONPATH=build/python /usr/bin/python3 bench/python_eval_bench.py [../shared]"""
import pathlib
import statistics
import sys
import time

import numpy as np

import subdiv

shared = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else pathlib.Path(__file__).resolve().parents[1].parent / "shared")
m = subdiv.read_mesh(str(shared / "models/meshes/spot_control_mesh.obj"))
ev = subdiv.Evaluator(m)
rng = np.random.default_rng(42)
n = 1_000_000
face = np.sort(rng.integers(0, m.n_faces, n))
u, v = rng.random(n), rng.random(n)
sizes = np.array([len(f) for f in m.faces])[face]
ngon = sizes != 4  # (u, v) in a random quad sub-face of Bfr's layout, as the C++ benchmark does
udim = np.where(sizes < 10, 2 + (sizes > 4), 1 + np.sqrt(sizes - 1).astype(int))
k = (rng.random(n) * sizes).astype(int)
u = np.where(ngon, k % udim + 0.5 * u, u)
v = np.where(ngon, k // udim + 0.5 * v, v)
ev.evaluate(face, u, v)  # warm up: the evaluator builds some patches on first use
times = []
for _ in range(5):
    t = time.perf_counter()
    r = ev.evaluate(face, u, v)
    times.append(time.perf_counter() - t)
print(f"python evaluate 1e6 points (P, derivatives, N, K, H, k1, k2, flags): median {statistics.median(times) * 1e3:.1f} ms "
      f"(runs: {', '.join(f'{x * 1e3:.1f}' for x in times)})")
