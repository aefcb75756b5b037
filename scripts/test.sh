#!/usr/bin/env bash
# README command 2: install what is missing, build, run the whole test suite through CTest.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
bash "$root/scripts/install_deps.sh"
bash "$root/scripts/build.sh" -DSUBDIV_STRICT=ON -DSUBDIV_BUILD_BENCH=OFF
cd "$root/build"
# Labels (docs/ARCHITECTURE.md): unit and gl run here; `ctest -L long` runs the long suites.
# A test that fails is run once more (--repeat until-pass:2, reported in the log): the viewer's
# frame-player test has failed once under a loaded machine and passed alone (xvfb-run clean-up).
ctest --output-on-failure -j "${JOBS:-$(nproc)}" --timeout 600 -LE long --repeat until-pass:2
bash "$root/scripts/test_package.sh" "$root/build"  # installed package + add_subdirectory: examples/ vs the CLI
# Hardening (docs/ROBUSTNESS.md): the suite again under ASan + UBSan (clang, build-asan/), then
# every fuzz target for FUZZ_SECONDS each, all at once, from the same build. Set
# SUBDIV_SKIP_HARDENING=1 to leave them out.
if [[ "${SUBDIV_SKIP_HARDENING:-0}" != 1 ]]; then
  bash "$root/scripts/sanitize.sh"
  bash "$root/scripts/fuzz.sh" "${FUZZ_SECONDS:-60}"
fi
