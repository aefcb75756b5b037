#!/usr/bin/env python3
"""Chart of bench/render_shadow_bench's CSV: hard shadow-map agreement with Embree ray
tracing and shadow-map redraw time against the shadow-map size.
Usage: plot_shadow_agreement.py IN.csv OUT.png"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

rows = list(csv.DictReader(open(sys.argv[1])))
size = [int(r["map_size"]) for r in rows]
agree = [100.0 * float(r["agreement"]) for r in rows]
iou = [100.0 * float(r["shadow_iou"]) for r in rows]
ms = [float(r["shadow_map_ms"]) for r in rows]
fig, ax = plt.subplots(figsize=(6, 3.6), dpi=120)
ax.plot(size, agree, "o-", color="tab:blue", label="ground pixels agreeing")
ax.plot(size, iou, "^-", color="tab:green", label="shadow masks IoU")
ax.legend(loc="center right")
ax.set_xscale("log", base=2)
ax.set_xticks(size, [str(s) for s in size])
ax.set_xlabel("shadow map size (texels per side)")
ax.set_ylabel("agreement with ray tracing (%)", color="tab:blue")
ax.axhline(99.0, color="tab:blue", lw=0.8, ls=":")
ax2 = ax.twinx()
ax2.plot(size, ms, "s--", color="tab:red")
ax2.set_ylabel("shadow map redraw (ms, llvmpipe)", color="tab:red")
ax.set_title("Hard shadow map vs Embree rays (sphere, 512x512 image)", fontsize=10)
fig.tight_layout()
fig.savefig(sys.argv[2])
