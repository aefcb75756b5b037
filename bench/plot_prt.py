#!/usr/bin/env python3
"""Chart of `prt_bench accuracy OUT.csv` (bench/prt_bench.cpp).

  /usr/bin/python3 bench/plot_prt.py bench/prt_accuracy.csv

writes docs/images/prt_accuracy.png: relative L2 error of per-vertex irradiance against the
brute-force reference (shadowed, Spot) against the number of lighting terms, spherical
harmonics and non-linear Haar wavelets, one panel per environment map, and the relighting
time a frame against the same terms.
"""
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
OUT = os.path.join(ROOT, "docs", "images", "prt_accuracy.png")


def main(path):
    with open(path) as f:
        rows = list(csv.DictReader(f))
    maps = sorted({r["map"] for r in rows})
    fig, axes = plt.subplots(2, len(maps), figsize=(5.2 * len(maps), 7.2), squeeze=False)
    for col, m in enumerate(maps):
        err, tim = axes[0][col], axes[1][col]
        for basis, style in (("sh", "o-"), ("haar", "s-")):
            pts = sorted((int(r["terms"]), float(r["rel_l2"]), float(r["relight_ms"])) for r in rows
                         if r["map"] == m and r["basis"] == basis)
            if not pts:
                continue
            label = "spherical harmonics" if basis == "sh" else "Haar wavelets (non-linear, 32x32 cube)"
            err.loglog([p[0] for p in pts], [p[1] for p in pts], style, label=label)
            tim.loglog([p[0] for p in pts], [p[2] for p in pts], style, label=label)
        err.set_title(m.replace("_1k.hdr", "") + ": shadowed, Spot")
        err.set_xlabel("lighting terms")
        err.set_ylabel("relative L2 error of vertex irradiance")
        err.grid(True, which="both", alpha=0.3)
        err.legend(fontsize=8)
        tim.set_xlabel("lighting terms")
        tim.set_ylabel("relighting time a frame (ms, CPU)")
        tim.grid(True, which="both", alpha=0.3)
    fig.tight_layout()
    fig.savefig(OUT, dpi=110)
    print("wrote", OUT)


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else os.path.join(ROOT, "bench", "prt_accuracy.csv"))
