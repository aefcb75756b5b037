#!/usr/bin/env bash
# The hardening build (docs/ROBUSTNESS.md), shared by scripts/sanitize.sh and scripts/fuzz.sh:
# clang with AddressSanitizer + UndefinedBehaviorSanitizer and libFuzzer's coverage hooks
# (SUBDIV_BUILD_FUZZ implies the sanitizers), tests and fuzz targets in one build folder, so
# the libraries are compiled once for both. No renderer (SUBDIV_BUILD_RENDER=OFF: Mesa's own
# allocations are not ours to check and llvmpipe under ASan is too slow for CI), no benchmarks,
# no Python module (the interpreter is not built with ASan), so no position-independent code.
# Usage: scripts/asan_build.sh [TARGET...]   (no target: everything)
# ASAN_BUILD=DIR overrides the folder (default build-asan/).
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build="${ASAN_BUILD:-$root/build-asan}"
jobs="${JOBS:-$(nproc)}"
cmake -S "$root" -B "$build" -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_CXX_FLAGS_RELEASE=-O1 -DSUBDIV_TEST_OPT_FLAGS=-O1 -DSUBDIV_BUILD_FUZZ=ON -DSUBDIV_BUILD_RENDER=OFF -DSUBDIV_BUILD_PYTHON=OFF \
  -DCMAKE_POSITION_INDEPENDENT_CODE=OFF \
  -DSUBDIV_BUILD_BENCH=OFF >/dev/null
# (Test drivers at -O0 here: the build 3 minutes shorter, the suite much longer; measured, not kept.)
if (($#)); then
  cmake --build "$build" -j "$jobs" --target "$@"
else
  cmake --build "$build" -j "$jobs"
fi
