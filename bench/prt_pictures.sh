#!/usr/bin/env bash
# Side-by-side PRT pictures for docs/PRT.md: Spot, shadowed, under studio_small_03 (the
# high-frequency map) and venice_sunset, spherical harmonics against non-linear Haar wavelets at
# equal term counts, and a Haar picture with all 6144 terms as the reference. Needs ../shared.
#   bash bench/prt_pictures.sh [BUILD_DIR]   ->  docs/images/prt_side_by_side.png
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
bin="${1:-$root/build}/bin/subdiv"
shared="$root/../shared"
out="$(mktemp -d)"
trap 'rm -rf "$out"' EXIT
spot="$shared/models/meshes/spot_control_mesh.obj"
common=(--size 320x320 --level 2 --camera 35,15,0.9 --shading prt --transport shadowed -q)
for map in studio_small_03 venice_sunset; do
  env="$shared/envmaps/${map}_1k.hdr"
  for terms in 25 64; do
    order=$(/usr/bin/python3 -c "import math; print(int(round(math.sqrt($terms))))")
    "$bin" render "$spot" "${common[@]}" --env "$env" --basis "sh:$order" --prt-samples 4096 \
      --cache "$out/sh$order.prt" -o "$out/${map}_sh_$terms.png"
    "$bin" render "$spot" "${common[@]}" --env "$env" --basis "haar:$terms" --haar-size 32 --prt-samples 24576 \
      --cache "$out/haar.prt" -o "$out/${map}_haar_$terms.png"
  done
  "$bin" render "$spot" "${common[@]}" --env "$env" --basis haar:6144 --haar-size 32 --prt-samples 24576 \
    --haar-bits 32 --haar-threshold 0 -o "$out/${map}_reference.png"
done
/usr/bin/python3 - "$out" "$root/docs/images/prt_side_by_side.png" <<'PY'
import sys
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
import matplotlib.image as mpimg
d, dst = sys.argv[1], sys.argv[2]
cols = [("sh_25", "SH order 5 (25 terms)"), ("haar_25", "Haar, 25 terms"), ("sh_64", "SH order 8 (64 terms)"),
        ("haar_64", "Haar, 64 terms"), ("reference", "Haar, all 6144 terms")]
maps = ["studio_small_03", "venice_sunset"]
fig, ax = plt.subplots(len(maps), len(cols), figsize=(3.0 * len(cols), 3.2 * len(maps)))
for r, m in enumerate(maps):
    for c, (key, title) in enumerate(cols):
        ax[r][c].imshow(mpimg.imread(f"{d}/{m}_{key}.png"))
        ax[r][c].set_xticks([]), ax[r][c].set_yticks([])
        if r == 0:
            ax[r][c].set_title(title, fontsize=10)
        if c == 0:
            ax[r][c].set_ylabel(m, fontsize=10)
fig.tight_layout()
fig.savefig(dst, dpi=90)
print("wrote", dst)
PY
