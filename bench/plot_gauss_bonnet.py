#!/usr/bin/python3
"""Generalised Gauss-Bonnet residuals on the creased shapes, before and after the corner-sector work.

Usage: bench/plot_gauss_bonnet.py BUILD_DIR OUT.png [CSV]
Runs `subdiv integrate --tol 1e-10 --json` on each shape (../shared/models/opensubdiv and
models/creased_cube.obj), writes the residuals with the recorded ones of 2026-12-17's fifth session
(docs/ROBUSTNESS.md) to CSV, and plots relative residual |sum - 2 pi chi| / (2 pi max(1, |chi|)) per
shape, log scale, with the 1e-9 requirement and the run time of each shape.
"""
import csv, json, math, os, subprocess, sys, time
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SHARED = os.path.join(os.path.dirname(ROOT), "shared", "models", "opensubdiv")
# shape, residual before (absolute; None: not finite)
SHAPES = [("catmark_fvar_project0", 1.9e-14), ("catmark_edgeonly", 1.1e-14), ("catmark_edgenone", 7.1e-15),
          ("catmark_inf_crease1", 3.6e-6), ("catmark_inf_crease0", 0.10), ("catmark_cube_corner4", 2.9e16),
          ("catmark_cubes_infsharp", 1.2e3), ("creased_cube", 0.31), ("catmark_val2_interior", None)]

def main():
    build, out = sys.argv[1], sys.argv[2]
    rows = []
    for name, before in SHAPES:
        path = os.path.join(ROOT, "models", name + ".obj") if name == "creased_cube" else os.path.join(SHARED, name + ".obj")
        t0 = time.time()
        r = subprocess.run([os.path.join(build, "bin", "subdiv"), "integrate", path, "--tol", "1e-10", "--json"],
                           capture_output=True, text=True)
        seconds = time.time() - t0
        gb = json.loads(r.stdout)["gauss_bonnet"]
        scale = 2 * math.pi * max(1, abs(gb["chi_pieces"]))
        applies = not any("does not apply" in w for w in gb["unconverged"])
        rows.append(dict(shape=name, applies=applies, chi_pieces=gb["chi_pieces"], residual_before=before if before is not None else math.inf,
                         residual_after=gb["residual"], relative_before=(before / scale) if before is not None else math.inf,
                         relative_after=gb["relative_residual"], seconds=round(seconds, 2)))
    if len(sys.argv) > 3:
        with open(sys.argv[3], "w", newline="") as f:
            w = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
            w.writeheader()
            w.writerows(rows)
    fig, ax = plt.subplots(figsize=(9, 4.2), dpi=120)
    x = range(len(rows))
    top = 1e18
    before = [min(r["relative_before"], top) for r in rows]
    after = [max(r["relative_after"], 1e-17) for r in rows]
    ax.bar([i - 0.2 for i in x], before, 0.4, label="before (2026-12-17, fifth session)", color="#bbbbbb")
    ax.bar([i + 0.2 for i in x], after, 0.4, label="now: sector eigen-analysis, power-law tails", color="#3b6ea8")
    for i, r in enumerate(rows):
        if math.isinf(r["relative_before"]):
            ax.text(i - 0.2, top * 2, "inf", ha="center", fontsize=7)
        ax.text(i + 0.2, after[i] * 3, "%.1fs" % r["seconds"], ha="center", fontsize=6, color="#3b6ea8")
    ax.axhline(1e-9, color="#c0392b", lw=1, ls="--")
    ax.text(-0.45, 2.5e-9, "1e-9 (issue 13)", color="#c0392b", fontsize=7, ha="left")
    ax.set_yscale("log")
    ax.set_ylim(1e-17, 1e20)
    ax.set_xticks(list(x))
    ax.set_xticklabels([r["shape"].replace("catmark_", "") + ("" if r["applies"] else "\n(identity n/a)") for r in rows],
                       rotation=25, ha="right", fontsize=8)
    ax.set_ylabel("|sum - 2 pi chi| / (2 pi max(1, |chi|))")
    ax.set_title("Gauss-Bonnet on piecewise-smooth limits (subdiv integrate --tol 1e-10)", fontsize=9)
    ax.legend(fontsize=7, loc="upper left")
    fig.tight_layout()
    fig.savefig(out)

if __name__ == "__main__":
    main()
