#!/usr/bin/env bash
# The library as a user sees it (docs/API.md, issue 23): install the build to a temporary prefix,
# build examples/ out of tree against it with find_package(subdiv CONFIG REQUIRED), and once more
# through add_subdirectory and through FetchContent from throwaway parent projects; run the example programs on
# ../shared models and check their output against the CLI's (`subdiv refine`, `eval`,
# `optimize`): files byte-identical, numbers equal as printed (%.17g / %.12g).
# Usage: scripts/test_package.sh [BUILD_DIR]   (default build/, already built: scripts/build.sh)
# SUBDIV_PACKAGE_SUBPROJECT=0 leaves out the add_subdirectory and FetchContent builds (each
# compiles the libraries once more: mesh, subdiv, optimize; ccache is used when present).
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build="$(cd "${1:-$root/build}" && pwd)"
shared="${SUBDIV_SHARED_DIR:-$root/../shared}"
jobs="${JOBS:-$(nproc)}"
cli="$build/bin/subdiv"
tmp="$(mktemp -d "${TMPDIR:-/tmp}/subdiv-package.XXXXXX")"
trap 'rm -rf "$tmp"' EXIT
fail() { echo "test_package: FAIL: $*" >&2; exit 1; }
# A step's output goes to a log, shown only when the step fails.
quiet() {
  local log="$1"; shift
  "$@" > "$log" 2>&1 || { tail -n 40 "$log" >&2; fail "$* (log above)"; }
}
[[ -x "$cli" ]] || fail "$cli not built (run scripts/build.sh first)"
[[ -d "$shared/models" ]] || { echo "test_package: skipped: no shared models at $shared"; exit 0; }
launcher=()
command -v ccache >/dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)

echo "test_package: install to $tmp/prefix"
quiet "$tmp/install.log" cmake --install "$build" --prefix "$tmp/prefix"
[[ -f "$tmp/prefix/lib/cmake/subdiv/subdivConfig.cmake" && -f "$tmp/prefix/lib/cmake/subdiv/subdivConfigVersion.cmake" ]] ||
  fail "no subdivConfig.cmake / subdivConfigVersion.cmake under $tmp/prefix/lib/cmake/subdiv"
[[ -f "$tmp/prefix/include/subdiv/subdiv/subdiv.h" ]] || fail "umbrella header subdiv/subdiv.h not installed"
if find "$tmp/prefix/include" -path '*/internal/*' | grep -q .; then fail "internal headers installed"; fi

# The Python module, where it was built: installed into site-packages under the prefix.
if grep -q "SUBDIV_BUILD_PYTHON:BOOL=ON" "$build/CMakeCache.txt" 2>/dev/null; then
  py="$(sed -n 's/^_\?Python3_EXECUTABLE:[A-Z]*=//p' "$build/CMakeCache.txt" | head -n 1)"
  site="$(find "$tmp/prefix" -name __init__.py -path '*/subdiv/__init__.py' -printf '%h\n' | head -n 1)"
  [[ -n "$site" ]] || fail "Python package subdiv not installed under $tmp/prefix"
  (cd "$tmp" && PYTHONPATH="$(dirname "$site")" "${py:-/usr/bin/python3}" -c \
    "import subdiv, sys; m = subdiv.read_mesh(sys.argv[1]); assert subdiv.__file__.startswith(sys.argv[2]); print('test_package: installed module ok:', m)" \
    "$root/models/cube.obj" "$tmp/prefix") || fail "the installed Python module does not import"
fi

echo "test_package: examples against the installed package"
quiet "$tmp/ex-installed.log" cmake -S "$root/examples" -B "$tmp/ex-installed" -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_PREFIX_PATH="$tmp/prefix" "${launcher[@]}"
quiet "$tmp/ex-installed.log" cmake --build "$tmp/ex-installed" -j "$jobs"
dirs=("$tmp/ex-installed")

if [[ "${SUBDIV_PACKAGE_SUBPROJECT:-1}" != 0 ]]; then
  echo "test_package: examples through add_subdirectory from a parent project"
  mkdir -p "$tmp/parent"
  cat > "$tmp/parent/CMakeLists.txt" <<CMAKE
cmake_minimum_required(VERSION 3.20)
project(parent LANGUAGES CXX C)
add_subdirectory("$root" subdiv)
add_subdirectory("$root/examples" examples)
foreach(t subdiv_test_support subdiv_cli gtest)
  if(TARGET \${t})
    message(FATAL_ERROR "sub-project built \${t}: tests and apps must be off unless top level")
  endif()
endforeach()
CMAKE
  quiet "$tmp/parent.log" cmake -S "$tmp/parent" -B "$tmp/parent-build" -DCMAKE_BUILD_TYPE=Release \
    -DSUBDIV_BUILD_RENDER=OFF "${launcher[@]}"
  quiet "$tmp/parent.log" cmake --build "$tmp/parent-build" -j "$jobs" --target refine_file evaluate_points fair_cage
  dirs+=("$tmp/parent-build/examples")

  echo "test_package: examples through FetchContent from a parent project"
  mkdir -p "$tmp/fetch"
  cat > "$tmp/fetch/CMakeLists.txt" <<CMAKE
cmake_minimum_required(VERSION 3.20)
project(fetch_parent LANGUAGES CXX C)
include(FetchContent)
FetchContent_Declare(subdiv SOURCE_DIR "$root")
FetchContent_MakeAvailable(subdiv)
add_subdirectory("$root/examples" examples)
CMAKE
  quiet "$tmp/fetch.log" cmake -S "$tmp/fetch" -B "$tmp/fetch-build" -DCMAKE_BUILD_TYPE=Release \
    -DSUBDIV_BUILD_RENDER=OFF "${launcher[@]}"
  quiet "$tmp/fetch.log" cmake --build "$tmp/fetch-build" -j "$jobs" --target refine_file evaluate_points fair_cage
  dirs+=("$tmp/fetch-build/examples")
fi

cube="$shared/models/opensubdiv/catmark_cube_creases1.obj"
spot="$shared/models/meshes/spot_control_mesh.obj"
[[ -f "$cube" && -f "$spot" ]] || fail "missing $cube or $spot"
# CLI references, once.
"$cli" refine "$spot" -l 2 -o "$tmp/cli_refine.obj" -q >/dev/null
"$cli" refine "$cube" -l 3 --limit -o "$tmp/cli_limit.obj" -q >/dev/null
printf 'face,u,v\n0,0.25,0.75\n3,0.5,0.5\n17,0.125,0.9\n100,1,0\n' > "$tmp/at.csv"
"$cli" eval "$spot" --at "$tmp/at.csv" -o "$tmp/cli_eval.csv" >/dev/null
# x,y,z (4-6), nx,ny,nz (22-24), K,H (25-26) of the eval CSV, as the example prints them.
cut -d, -f1-3,4-6,22-26 "$tmp/cli_eval.csv" | sed '1s/.*/face,u,v,x,y,z,nx,ny,nz,K,H/' > "$tmp/cli_eval_cols.csv"
fair_in="$shared/models/opensubdiv/catmark_cube.obj"
"$cli" optimize "$fair_in" --energy willmore=1 --force --max-iter 20 -o "$tmp/cli_fair.obj" -q > "$tmp/cli_fair.txt"
grep -E '^(before|after):' "$tmp/cli_fair.txt" > "$tmp/cli_fair_energies.txt"

for d in "${dirs[@]}"; do
  "$d/refine_file" "$spot" 2 "$tmp/ex_refine.obj" >/dev/null
  cmp -s "$tmp/cli_refine.obj" "$tmp/ex_refine.obj" || fail "$d/refine_file: output differs from subdiv refine"
  "$d/refine_file" "$cube" 3 "$tmp/ex_limit.obj" --limit >/dev/null
  cmp -s "$tmp/cli_limit.obj" "$tmp/ex_limit.obj" || fail "$d/refine_file --limit: output differs from subdiv refine --limit"
  "$d/evaluate_points" "$spot" 0 0.25 0.75 3 0.5 0.5 17 0.125 0.9 100 1 0 > "$tmp/ex_eval.csv"
  diff "$tmp/cli_eval_cols.csv" "$tmp/ex_eval.csv" >&2 || fail "$d/evaluate_points: differs from subdiv eval"
  "$d/fair_cage" "$fair_in" "$tmp/ex_fair.obj" 20 > "$tmp/ex_fair.txt"
  grep -E '^(before|after):' "$tmp/ex_fair.txt" | diff "$tmp/cli_fair_energies.txt" - >&2 ||
    fail "$d/fair_cage: energies differ from subdiv optimize"
  cmp -s "$tmp/cli_fair.obj" "$tmp/ex_fair.obj" || fail "$d/fair_cage: faired cage differs from subdiv optimize's"
  echo "test_package: ok: ${d#$tmp/}"
done
echo "test_package: all passed"
