"""Reference counting and memory: no leak over 1,000 calls (tracemalloc for Python objects, the
process's RSS for C++ allocations); Ctrl-C stops a long optimize within a second."""
import os
import signal
import subprocess
import sys
import textwrap
import time
import tracemalloc

import numpy as np

import subdiv
from conftest import shared_model


def rss_bytes():
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * os.sysconf("SC_PAGE_SIZE")


def test_no_leak_over_1000_calls():
    path = shared_model("meshes/spot_control_mesh.obj")
    m = subdiv.read_mesh(path)
    V, F = m.V, m.faces
    ev = subdiv.Evaluator(m)
    quads = np.array([i for i, f in enumerate(F) if len(f) == 4])
    face = quads[np.arange(200) % len(quads)]
    u = np.full(200, 0.3)
    v = np.full(200, 0.7)

    def calls():
        r = ev.evaluate(face, u, v)
        assert r.P.shape == (200, 3)
        mm = subdiv.Mesh(V, F)
        assert mm.V.shape == V.shape and mm.info()["faces"] == m.n_faces
        try:
            ev.evaluate(np.array([10**6]), np.array([0.5]), np.array([0.5]))
        except ValueError:
            pass

    for _ in range(100):  # warm up: allocator pools, caches
        calls()
    tracemalloc.start()
    rss0 = rss_bytes()
    snap0 = tracemalloc.take_snapshot()
    for _ in range(1000):
        calls()
    snap1 = tracemalloc.take_snapshot()
    rss1 = rss_bytes()
    tracemalloc.stop()
    grown = sum(s.size_diff for s in snap1.compare_to(snap0, "filename"))
    # One call allocates ~60 kB of arrays and a whole Mesh; 1,000 leaked calls would be > 50 MB.
    assert grown < 100_000, f"Python allocations grew by {grown} bytes over 1,000 calls"
    assert rss1 - rss0 < 8 * 2**20, f"RSS grew by {(rss1 - rss0) / 2**20:.1f} MiB over 1,000 calls"


def test_ctrl_c_interrupts_optimize_within_a_second():
    path = shared_model("meshes/spot_control_mesh.obj")
    script = textwrap.dedent(f"""
        import sys, time, numpy as np, subdiv
        m = subdiv.read_mesh({path!r})
        V0 = m.V.copy()
        started = [False]
        def cb(it, e):
            if not started[0]:
                started[0] = True
                print("started", flush=True)
        try:
            subdiv.optimize(m, energy={{"willmore": 1.0}}, max_iter=100000, callback=cb)
            print("finished")
        except KeyboardInterrupt:
            print("interrupted", time.monotonic(), np.array_equal(m.V, V0), flush=True)
    """)
    p = subprocess.Popen([sys.executable, "-c", script], stdout=subprocess.PIPE, text=True, env=os.environ)
    line = p.stdout.readline()
    assert line.strip() == "started", line
    time.sleep(0.5)
    sent = time.monotonic()
    p.send_signal(signal.SIGINT)
    out, _ = p.communicate(timeout=30)
    words = out.split()
    assert words[0] == "interrupted", out
    assert float(words[1]) - sent < 1.0, f"KeyboardInterrupt {float(words[1]) - sent:.2f} s after SIGINT"
    assert words[2] == "True"  # the caller's mesh untouched
