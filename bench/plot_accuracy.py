#!/usr/bin/env python3
"""Plot the speed-vs-accuracy chart and the EV stability sweep (see docs/ACCURACY.md).

Inputs (written by build/bench/accuracy_chart_bench):
  bench/accuracy_chart.csv  --benchmark_out=... --benchmark_out_format=csv
  bench/ev_sweep.csv        --sweep_csv=...
Outputs: docs/images/accuracy_chart.png, docs/images/accuracy_sweep.png

Usage: /usr/bin/python3 bench/plot_accuracy.py [chart.csv] [sweep.csv] [out_dir]
"""
import csv
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)


def read_chart(path):
    """Rows of Google Benchmark's CSV (its header line starts with 'name')."""
    with open(path) as f:
        lines = f.read().splitlines()
    start = next(i for i, l in enumerate(lines) if l.startswith("name,"))
    rows = []
    for r in csv.DictReader(lines[start:]):
        model, method, *level = r["name"].strip('"').split("/")
        ips = float(r["items_per_second"]) if r.get("items_per_second") else float("nan")
        rows.append({
            "model": model, "method": method, "level": int(level[0]) if level else None,
            "ns_per_point": 1e9 / ips if ips > 0 else float("nan"),
            "pos": float(r["pos_err"]), "normal": float(r["normal_err"]),
            "H": float(r["H_err"]) if r["H_err"] not in ("", "nan", "-nan") else float("nan"),
        })
    return rows


def plot_chart(rows, out):
    models = sorted({r["model"] for r in rows})
    quantities = [("pos", "position error / bbox diagonal"), ("normal", "normal angle error [rad]"),
                  ("H", "relative error of H")]
    styles = {"uniform": ("s-", "C0", "(a) uniform refinement K=1..8 + limit masks (no H)"),
              "bfr": ("o-", "C1", "(b) OpenSubdiv Bfr, approx. level 2..10"),
              "exact": ("*", "C2", "(c) exact evaluation (ours)")}
    fig, axes = plt.subplots(len(models), 3, figsize=(15, 4.2 * len(models)), squeeze=False)
    floor = 1e-17
    for i, model in enumerate(models):
        for j, (key, label) in enumerate(quantities):
            ax = axes[i][j]
            for method, (style, color, name) in styles.items():
                pts = sorted((r for r in rows if r["model"] == model and r["method"] == method),
                             key=lambda r: r["level"] or 0)
                pts = [r for r in pts if not math.isnan(r[key])]
                if not pts:
                    continue
                xs = [r["ns_per_point"] for r in pts]
                ys = [max(r[key], floor) for r in pts]
                ax.loglog(xs, ys, style, color=color, label=name, ms=11 if method == "exact" else 5)
                for r, x, y in zip(pts, xs, ys):
                    if r["level"] is not None:
                        ax.annotate(str(r["level"]), (x, y), fontsize=7, xytext=(3, 3), textcoords="offset points")
            ax.set_title(f"{model}: {label}")
            ax.set_xlabel("time per point [ns]")
            ax.grid(True, which="both", alpha=0.3)
            if j == 0:
                ax.legend(fontsize=8)
    fig.suptitle("points in Stam rings 1..8 at EVs; reference: Bfr level 10 (exact there); errors <= 1e-17 drawn at 1e-17")
    fig.tight_layout()
    fig.savefig(out, dpi=110)


def plot_sweep(path, out):
    data = {}
    with open(path) as f:
        for r in csv.DictReader(f):
            data.setdefault(int(r["valence"]), []).append(r)
    fig, axes = plt.subplots(1, 2, figsize=(13, 4.8))
    for n, rows in sorted(data.items()):
        t = [float(r["t"]) for r in rows]
        H = [abs(float(r["H"])) for r in rows]
        lam, mu = float(rows[0]["lambda"]), float(rows[0]["mu"])
        slope = math.log(mu / lam ** 2) / math.log(lam)
        pts = [(math.log10(a), math.log10(b)) for a, b in zip(t, H) if b > 0 and math.isfinite(b)]
        axes[0].plot([p[0] for p in pts], [p[1] for p in pts], label=f"N={n} (slope vs dist {slope:+.2f})")
        ne = [(math.log10(a), math.log10(max(float(r["normal_err"]), 1e-18))) for a, r in zip(t, rows)]
        axes[1].plot([p[0] for p in ne], [p[1] for p in ne], label=f"N={n}")
    axes[0].set_xlabel("log10 t  (u = v = t)")
    axes[0].set_ylabel("log10 |H|")
    axes[0].set_title("mean curvature towards the EV")
    axes[1].set_xlabel("log10 t")
    axes[1].set_ylabel("log10 angle(normal, EV normal) [rad]")
    axes[1].set_title("normal convergence")
    for ax in axes:
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=8)
        ax.invert_xaxis()
    fig.tight_layout()
    fig.savefig(out, dpi=110)


def main():
    chart = sys.argv[1] if len(sys.argv) > 1 else os.path.join(HERE, "accuracy_chart.csv")
    sweep = sys.argv[2] if len(sys.argv) > 2 else os.path.join(HERE, "ev_sweep.csv")
    out_dir = sys.argv[3] if len(sys.argv) > 3 else os.path.join(ROOT, "docs", "images")
    os.makedirs(out_dir, exist_ok=True)
    if os.path.exists(chart):
        plot_chart(read_chart(chart), os.path.join(out_dir, "accuracy_chart.png"))
    if os.path.exists(sweep):
        plot_sweep(sweep, os.path.join(out_dir, "accuracy_sweep.png"))


if __name__ == "__main__":
    main()
