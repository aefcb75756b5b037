#!/usr/bin/env bash
# README command 1: install what is missing, build, and run the main job on a bundled model:
# statistics, uniform refinement, limit positions (and the contact sheet once rendering is built).
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
bash "$root/scripts/install_deps.sh"
bash "$root/scripts/build.sh"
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
if "$bin" sheet --help >/dev/null 2>&1; then
  "$bin" sheet "$model" -o "$out/$name-sheet.png"
fi
