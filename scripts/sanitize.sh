#!/usr/bin/env bash
# Build the project with AddressSanitizer + UndefinedBehaviorSanitizer (g++) in build-asan/ and
# run the test suite there (labels unit; `long` left out). The renderer and its GL tests are left out (llvmpipe under ASan is
# too slow for CI, and Mesa's own allocations are not ours to check); everything else runs.
# Any sanitizer report fails the test that triggered it, and so this script. This build is also
# the one CI keeps SUBDIV_BUILD_RENDER=OFF working with: render_core and its tests are in it.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build="$root/build-asan"
jobs="${JOBS:-$(nproc)}"
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_FLAGS_RELEASE=-O1 -DSUBDIV_SANITIZE=ON \
  -DSUBDIV_BUILD_RENDER=OFF -DSUBDIV_BUILD_BENCH=OFF >/dev/null
cmake --build "$build" -j "$jobs"
export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1:strict_string_checks=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
cd "$build"
ctest --output-on-failure -j "$jobs" --timeout 900 -LE long
