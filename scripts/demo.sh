#!/usr/bin/env bash
# README command 1: install what is missing, build, and run the main job on a bundled model:
# statistics, uniform refinement, limit positions, a short smoothing run on the exact limit
# surface (genus-2 cage: the default model's infinitely sharp corner is a cone point, where
# thin-plate energy diverges), and the contact sheets with the before/after pair.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
bash "$root/scripts/install_deps.sh"
# Exactly the flags of scripts/test.sh (SUBDIV_STRICT, no benchmarks), so that the README's two
# commands share build/: test.sh then recompiles nothing (`scripts/build.sh` alone builds the
# benchmarks too).
bash "$root/scripts/build.sh" -DSUBDIV_STRICT=ON -DSUBDIV_BUILD_BENCH=OFF
# Paths relative to where the demo runs, so that what it prints ("wrote out/...") is short.
rel() { realpath --relative-to="$PWD" "$1"; }
root="$(rel "$root")"
model="${1:-$root/models/creased_cube.obj}"
name="$(basename "${model%.*}")"
out="$root/out"
mkdir -p "$out"
bin="$root/build/bin/subdiv"
"$bin" info "$model"
"$bin" info "$model" --json > "$out/$name-info.json" && echo "wrote $out/$name-info.json"
"$bin" refine "$model" -l 3 -o "$out/$name-l3.obj"
"$bin" refine "$model" -l 3 --limit -o "$out/$name-l3-limit.ply"
"$bin" refine "$model" -l 0 --limit -o "$out/$name-control-limit.obj"
smooth_in="${SMOOTH_MODEL:-$root/models/genus2.obj}"
smooth_name="$(basename "${smooth_in%.*}")"
"$bin" smooth "$smooth_in" --strength 10 --max-iter 60 --allow-unconverged -o "$out/$smooth_name-smooth.obj" \
  --report "$out/$smooth_name-smooth.json"
if "$bin" sheet --help >/dev/null 2>&1; then
  "$bin" sheet "$model" -o "$out/$name-sheet.png"
  "$bin" sheet "$smooth_in" --after "$out/$smooth_name-smooth.obj" -o "$out/$smooth_name-smooth-sheet.png"
fi
