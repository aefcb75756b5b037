#!/usr/bin/env bash
# Configure and build (Release, with the benchmarks) into build/. Usage: scripts/build.sh [extra cmake args]
# (scripts/test.sh passes -DSUBDIV_STRICT=ON -DSUBDIV_BUILD_BENCH=OFF).
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
jobs="${JOBS:-$(nproc)}"
# Debian's interpreter for the Python module (another python3 earlier on PATH may lack numpy).
py=()
[[ -x /usr/bin/python3 ]] && py=(-DPython3_EXECUTABLE=/usr/bin/python3)
cmake -S "$root" -B "$root/build" -DCMAKE_BUILD_TYPE=Release -DSUBDIV_BUILD_BENCH=ON "${py[@]}" "$@" >/dev/null
cmake --build "$root/build" -j "$jobs"
