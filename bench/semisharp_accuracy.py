#!/usr/bin/env python3
"""Integrals on semi-sharp shapes: actual error and error estimate against time, before and after
the semi-sharp work (issue 21), as a CSV and a chart.

Each shape is integrated with `subdiv integrate --json` at tolerances 1e-4 .. 1e-10 by each binary
given; the reference is the new binary at --tol 1e-11 (its own estimates are listed in the CSV).
Error = |value - reference| per integral; the Gauss-Bonnet residual is recorded as well.

Usage: semisharp_accuracy.py --new BIN [--old BIN] [--csv OUT.csv] [--png OUT.png] [--timeout S]
"""
import argparse
import csv
import json
import os
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
SHARED = os.path.join(ROOT, "..", "shared", "models", "opensubdiv")
SHAPES = [
    ("catmark_cube_creases1", os.path.join(SHARED, "catmark_cube_creases1.obj")),
    ("catmark_cubes_semisharp", os.path.join(SHARED, "catmark_cubes_semisharp.obj")),
    ("catmark_pyramid_creases0", os.path.join(SHARED, "catmark_pyramid_creases0.obj")),
    ("catmark_gregory_test7", os.path.join(SHARED, "catmark_gregory_test7.obj")),
    ("catmark_pawn", os.path.join(SHARED, "catmark_pawn.obj")),
    ("panel_body", os.path.join(ROOT, "models", "panel_body.obj")),
]
TOLS = [1e-4, 1e-6, 1e-8, 1e-10]
KEYS = ["area", "volume", "K", "H", "H2", "k1^2+k2^2"]


def run(binary, path, tol, timeout):
    cmd = [binary, "integrate", path, "--json", "--tol", repr(tol), "--allow-unconverged"]
    try:
        p = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout)
    except subprocess.TimeoutExpired:
        return None
    if p.returncode != 0:
        return None
    return json.loads(p.stdout)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--new", required=True)
    ap.add_argument("--old")
    ap.add_argument("--csv", default=os.path.join(HERE, "semisharp_accuracy.csv"))
    ap.add_argument("--png", default=os.path.join(ROOT, "docs", "images", "semisharp_accuracy.png"))
    ap.add_argument("--timeout", type=float, default=120)
    a = ap.parse_args()
    rows = []
    for name, path in SHAPES:
        ref = run(a.new, path, 1e-11, 10 * a.timeout)
        if ref is None:
            print(f"{name}: no reference", file=sys.stderr)
            continue
        for label, binary in (("after", a.new), ("before", a.old)):
            if not binary:
                continue
            for tol in TOLS:
                j = run(binary, path, tol, a.timeout)
                row = {"shape": name, "build": label, "tol": tol}
                if j is None:
                    row["seconds"] = f">{a.timeout:g}"
                    rows.append(row)
                    print(f"{name} {label} {tol:g}: timed out", flush=True)
                    continue
                row["seconds"] = j["seconds"]
                row["gb_residual"] = j.get("gauss_bonnet_residual")
                row["converged"] = j.get("converged")
                for k in KEYS:
                    if k in j["integrals"] and k in ref["integrals"]:
                        v, e = j["integrals"][k]["value"], j["integrals"][k]["error_estimate"]
                        row[f"{k}_error"] = abs(v - ref["integrals"][k]["value"])
                        row[f"{k}_estimate"] = e
                        row[f"{k}_ref_estimate"] = ref["integrals"][k]["error_estimate"]
                rows.append(row)
                print(f"{name} {label} {tol:g}: {row['seconds']:.2f} s, K error {row.get('K_error', 0):.2e} "
                      f"(estimate {row.get('K_estimate', 0):.2e}), GB {row['gb_residual']}", flush=True)
    fields = ["shape", "build", "tol", "seconds", "converged", "gb_residual"]
    for k in KEYS:
        fields += [f"{k}_error", f"{k}_estimate", f"{k}_ref_estimate"]
    with open(a.csv, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=fields)
        w.writeheader()
        for r in rows:
            w.writerow(r)
    plot(rows, a.png)


def plot(rows, png):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(1, 2, figsize=(12, 4.8))
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for ax, key, title in ((axes[0], "K", "int K dA"), (axes[1], "area", "area")):
        for i, (name, _) in enumerate(SHAPES):
            c = colours[i % len(colours)]
            for label, style in (("after", "-o"), ("before", "--x")):
                pts = [r for r in rows if r["shape"] == name and r["build"] == label and f"{key}_error" in r]
                if not pts:
                    continue
                t = [r["seconds"] for r in pts]
                err = [max(r[f"{key}_error"], 1e-16) for r in pts]
                ax.loglog(t, err, style, color=c, label=f"{name} ({label})")
                if label == "after":
                    est = [max(r[f"{key}_estimate"], 1e-16) for r in pts]
                    ax.loglog(t, est, ":", color=c, marker="^", markersize=4, alpha=0.7)
        ax.set_xlabel("seconds (2-core machine)")
        ax.set_ylabel(f"|error| of {title} (against --tol 1e-11)")
        ax.set_title(f"{title}: actual error (solid/dashed) and estimate (dotted, after)")
        ax.grid(True, which="both", alpha=0.3)
    axes[0].legend(fontsize=6, ncol=2)
    fig.tight_layout()
    fig.savefig(png, dpi=110)
    print(f"wrote {png}")


if __name__ == "__main__":
    main()
