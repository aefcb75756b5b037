#!/usr/bin/env bash
# Configure and build (Release, with the benchmarks) into build/. Usage: scripts/build.sh [extra cmake args]
# (scripts/test.sh passes -DSUBDIV_STRICT=ON -DSUBDIV_BUILD_BENCH=OFF).
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
jobs="${JOBS:-$(nproc)}"
cmake -S "$root" -B "$root/build" -DCMAKE_BUILD_TYPE=Release -DSUBDIV_BUILD_BENCH=ON "$@" >/dev/null
cmake --build "$root/build" -j "$jobs"
