#!/usr/bin/env bash
# Build the project with AddressSanitizer + UndefinedBehaviorSanitizer (clang, scripts/asan_build.sh,
# shared with the fuzzers) in build-asan/ and run the test suite there (label unit; `long` left
# out). The renderer and its GL tests are left out (llvmpipe under ASan is too slow for CI, and
# Mesa's own allocations are not ours to check); everything else runs, some suites on a subset
# of their shapes (tests/support/test_paths.h: sanitized_build()).
# Any sanitizer report fails the test that triggered it, and so this script. This build is also
# the one CI keeps SUBDIV_BUILD_RENDER=OFF working with: render_core and its tests are in it.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build="${ASAN_BUILD:-$root/build-asan}"
jobs="${JOBS:-$(nproc)}"
ASAN_BUILD="$build" bash "$root/scripts/asan_build.sh"
export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1:strict_string_checks=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
cd "$build"
ctest --output-on-failure -j "$jobs" --timeout 900 -LE long
