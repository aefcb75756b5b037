#!/usr/bin/env python3
"""Charts of bench/optimize_bench --charts DIR (and fairing_cgal_bench OUT.csv).

  python3 bench/plot_optimize.py DIR [CGAL.csv]

writes docs/images/optimize_convergence.png (energy error against wall time and iterations per
solver on the sphere, torus and catenoid problems), docs/images/optimize_quadrature.png
(quadrature error against samples and evaluation time) and, with CGAL.csv,
docs/images/optimize_cgal.png (limit-surface thin plate reached against time, ours and CGAL's).
"""
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
IMAGES = os.path.join(ROOT, "docs", "images")


def rows(path):
    with open(path) as f:
        return list(csv.DictReader(f))


def convergence(d):
    hist = rows(os.path.join(d, "optimize_history.csv"))
    problems = ["sphere", "torus", "catenoid"]
    titles = {"sphere": "Willmore sphere (96-face cage, volume kept)", "torus": "Willmore torus (R/r = 3 cage)",
              "catenoid": "catenoid (area, rings fixed)"}
    fig, axes = plt.subplots(2, 3, figsize=(15, 8))
    for col, p in enumerate(problems):
        for solver in ["lm", "dogleg", "lbfgs", "ncg"]:
            r = [x for x in hist if x["problem"] == p and x["solver"] == solver]
            if not r:
                continue
            err = [max(abs(float(x["energy"]) - float(x["analytic"])) / float(x["analytic"]), 1e-12) for x in r]
            axes[0][col].loglog([max(float(x["seconds"]), 1e-3) for x in r], err, label=solver)
            axes[1][col].semilogy([int(x["iteration"]) for x in r], err, label=solver)
        axes[0][col].set_title(titles[p])
        axes[0][col].set_xlabel("wall time (s)")
        axes[1][col].set_xlabel("iteration")
        for a in (axes[0][col], axes[1][col]):
            a.set_ylabel("|E - E_analytic| / E_analytic")
            a.grid(True, which="both", alpha=0.3)
            a.legend()
    fig.suptitle("Fairing convergence on the exact limit surface (fixed quadrature energies; "
                 "the floor is the cage's own optimum)")
    fig.tight_layout()
    out = os.path.join(IMAGES, "optimize_convergence.png")
    fig.savefig(out, dpi=90)
    print("wrote", out)


def quadrature(d):
    q = rows(os.path.join(d, "optimize_quadrature.csv"))
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.2))
    for mesh in sorted(set(x["mesh"] for x in q)):
        r = [x for x in q if x["mesh"] == mesh]
        err = [max(float(x["relative_error"]), 1e-16) for x in r]
        axes[0].loglog([int(x["samples"]) for x in r], err, "o-", label=mesh)
        axes[1].loglog([float(x["eval_seconds"]) for x in r], err, "o-", label=mesh)
        for x, e in zip(r, err):
            axes[0].annotate(x["order"], (int(x["samples"]), e), fontsize=7)
    axes[0].set_xlabel("quadrature samples")
    axes[1].set_xlabel("energy + gradient evaluation (s)")
    for a in axes:
        a.set_ylabel("|W_quadrature - W_integrate| / W")
        a.grid(True, which="both", alpha=0.3)
        a.legend()
    fig.suptitle("Willmore energy of the fixed quadrature against subdiv::integrate (tol 1e-12), orders 2..8")
    fig.tight_layout()
    out = os.path.join(IMAGES, "optimize_quadrature.png")
    fig.savefig(out, dpi=90)
    print("wrote", out)


def cgal(path):
    r = rows(path)
    cases = sorted(set(x["case"] for x in r))
    fig, axes = plt.subplots(1, len(cases), figsize=(6 * len(cases), 4.2))
    if len(cases) == 1:
        axes = [axes]
    for a, c in zip(axes, cases):
        inp = [x for x in r if x["case"] == c and x["method"] == "input"][0]
        for method, marker in [("ours thin plate", "o-"), ("CGAL smooth_shape", "s-"), ("CGAL fair", "^")]:
            m = [x for x in r if x["case"] == c and x["method"] == method]
            if not m:
                continue
            a.loglog([max(float(x["seconds"]), 1e-4) for x in m], [max(float(x["thinplate"]), 1e-12) for x in m],
                     marker, label=method)
        a.axhline(float(inp["thinplate"]), color="gray", ls="--", label="input")
        a.set_title(c)
        a.set_xlabel("seconds")
        a.set_ylabel("limit-surface int k1^2 + k2^2 dA (integrate)")
        a.grid(True, which="both", alpha=0.3)
        a.legend()
    fig.suptitle("Thin-plate energy of the limit surface reached against time: ours and CGAL's discrete fairing")
    fig.tight_layout()
    out = os.path.join(IMAGES, "optimize_cgal.png")
    fig.savefig(out, dpi=90)
    print("wrote", out)


if __name__ == "__main__":
    convergence(sys.argv[1])
    quadrature(sys.argv[1])
    if len(sys.argv) > 2:
        cgal(sys.argv[2])
