#!/usr/bin/env bash
# Build the libFuzzer targets (clang, ASan + UBSan; scripts/asan_build.sh) and run each of them.
# Usage: scripts/fuzz.sh [SECONDS_PER_TARGET (default 30)] [TARGET...]
#   FUZZ_RUNS=N      stop each target after N executions (local long runs); with SECONDS > 0
#                    too, whichever comes first
#   FUZZ_JOBS=N      parallel fuzzing processes per target (libFuzzer -fork; default 1)
#   FUZZ_PARALLEL=N  targets fuzzed at the same time (default: all)
#   FUZZ_BUILD=DIR   build folder (default build-asan/, shared with scripts/sanitize.sh)
#   FUZZ_CORPUS=DIR  corpus folder (default FUZZ_BUILD/corpus)
# Each target first replays its regression inputs (fuzz/regressions/<target>/), then fuzzes
# from a corpus seeded with models/, tests/data/ and fuzz/seeds/<target>/. Any crash, leak,
# timeout (> 10 s for one input), allocation over 1 GiB or RSS over 2.5 GiB fails the script;
# the offending input is left in FUZZ_BUILD/artifacts/. Figures: docs/ROBUSTNESS.md.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
seconds="${1:-30}"
shift || true
targets=("$@")
((${#targets[@]})) || targets=(fuzz_obj fuzz_off fuzz_ply fuzz_ply_read fuzz_hdr fuzz_samples fuzz_cli)
# The hardening build (scripts/asan_build.sh: clang, ASan + UBSan, the tests too); FUZZ_BUILD=DIR
# fuzzes in another folder (e.g. a long local run's own), FUZZ_CORPUS=DIR keeps the corpus there.
build="${FUZZ_BUILD:-$root/build-asan}"
ASAN_BUILD="$build" bash "$root/scripts/asan_build.sh" "${targets[@]}"
corpus_root="${FUZZ_CORPUS:-$build/corpus}"

seed_dirs() {  # the seed folders of target $1
  case "$1" in
    fuzz_obj) echo "$root/models" "$root/tests/data/bad" ;;
    fuzz_off) echo "$root/models" "$root/tests/data/bad" ;;
    fuzz_ply_read) echo "$root/tests/data/bad" ;;
    *) ;;
  esac
}
seed_filter() {  # file name pattern of target $1's seeds from the shared folders
  case "$1" in
    fuzz_obj) echo "*.obj" ;;
    fuzz_off) echo "*.off" ;;
    fuzz_ply_read) echo "*.ply" ;;
    *) echo "*" ;;
  esac
}

export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
mkdir -p "$build/artifacts"
# One target: seed its corpus, replay its regression inputs, fuzz. Its output goes to
# artifacts/<target>.out; a failure is the function's exit status.
fuzz_one() {
  local t="$1" bin="$build/fuzz/$1" corpus="$corpus_root/$1"
  mkdir -p "$corpus"
  for d in $(seed_dirs "$t") "$root/fuzz/seeds/${t#fuzz_}"; do
    [[ -d "$d" ]] && find "$d" -maxdepth 1 -type f -name "$(seed_filter "$t")" -exec cp {} "$corpus/" \;
  done
  local regress="$root/fuzz/regressions/${t#fuzz_}"
  if [[ -d "$regress" ]] && [[ -n "$(ls -A "$regress")" ]]; then
    echo "fuzz: $t: replaying $(ls "$regress" | wc -l) regression inputs"
    "$bin" -rss_limit_mb=2560 -malloc_limit_mb=1024 -timeout=10 "$regress"/* >"$build/artifacts/$t-regress.log" 2>&1 ||
      { tail -n 40 "$build/artifacts/$t-regress.log"; echo "fuzz: $t: a regression input fails"; return 1; }
  fi
  local bound=(-max_total_time="$seconds")
  [[ -n "${FUZZ_RUNS:-}" ]] && bound=(-runs="$FUZZ_RUNS")
  [[ -n "${FUZZ_RUNS:-}" && "$seconds" -gt 0 ]] && bound=(-runs="$FUZZ_RUNS" -max_total_time="$seconds")
  local fork=()
  [[ "${FUZZ_JOBS:-1}" -gt 1 ]] && fork=(-fork="$FUZZ_JOBS")
  local log="$build/artifacts/$t.log"
  echo "fuzz: $t: ${FUZZ_RUNS:-$seconds s} from $(ls "$corpus" | wc -l) corpus inputs"
  if ! "$bin" "${bound[@]}" "${fork[@]}" -rss_limit_mb=2560 -malloc_limit_mb=1024 -timeout=10 -print_final_stats=1 \
      -artifact_prefix="$build/artifacts/$t-" "$corpus" >"$log" 2>&1; then
    tail -n 60 "$log"
    echo "fuzz: $t FAILED (input in $build/artifacts/)"
    return 1
  fi
  grep -E "^stat::number_of_executed_units|^stat::peak_rss_mb|^#[0-9]+ +DONE" "$log" | tr '\n' ' ' | sed "s/^/fuzz: $t: /"
  echo "corpus $(ls "$corpus" | wc -l)"
}

# FUZZ_PARALLEL targets at a time (default: all of them, so that CI's wall time is one target's
# SECONDS whatever the number of cores; each fuzzer is one process and shares the cores).
parallel="${FUZZ_PARALLEL:-${#targets[@]}}"
pids=() names=() failed=0
for t in "${targets[@]}"; do
  while (( $(jobs -rp | wc -l) >= parallel )); do wait -n || failed=1; done
  fuzz_one "$t" >"$build/artifacts/$t.out" 2>&1 &
  pids+=($!) names+=("$t")
done
for i in "${!pids[@]}"; do
  wait "${pids[$i]}" || failed=1
  cat "$build/artifacts/${names[$i]}.out"
done
(( failed == 0 )) || { echo "fuzz: a target FAILED"; exit 1; }
echo "fuzz: all targets passed"
