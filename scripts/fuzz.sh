#!/usr/bin/env bash
# Builds the libFuzzer targets of fuzz/ with clang (in build-fuzz/), seeds each
# target's corpus from the repository's example and test files, and runs each
# for a bounded time. A crash, hang or out-of-memory input is copied to
# tests/regress/fuzz/<target>/ (replayed by ctest from then on, see
# tests/fuzz/) and the script exits 1 with the command that reruns it.
#   scripts/fuzz.sh [--seconds N] [--target NAME]... [--build-dir DIR]
#     --seconds N  fuzzing time per target (default 20)
#     --target     only this target (repeatable): instance allocation gqr temporal_json proof sim_config certificate
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build_dir="$root/build-fuzz"
seconds=20
targets=()
while [ $# -gt 0 ]; do
  case "$1" in
    --seconds) seconds="$2"; shift 2 ;;
    --target) targets+=("$2"); shift 2 ;;
    --build-dir) build_dir="$2"; shift 2 ;;
    *) echo "fuzz.sh: unknown option $1" >&2; exit 2 ;;
  esac
done
case "$seconds" in ''|*[!0-9]*) echo "fuzz.sh: --seconds needs a whole number" >&2; exit 2 ;; esac
all_targets=(instance allocation gqr temporal_json proof sim_config certificate)
[ ${#targets[@]} -gt 0 ] || targets=("${all_targets[@]}")

# The seeds of each target (files, or folders taken whole): the same as
# tests/fuzz/CMakeLists.txt replays, plus the target's regression inputs.
seeds() {
  case "$1" in
    instance) echo "$root/data/examples $root/tests/data/model/malformed" ;;
    allocation) echo "$root/data/examples $root/tests/data/model/malformed-allocations" ;;
    gqr) echo "$root/data/temporal $root/tests/data/temporal $root/tests/regress/temporal" ;;
    temporal_json) echo "$root/tests/data/temporal" ;;
    proof) echo "$root/fuzz/seeds/proof" ;;
    sim_config) echo "$root/fuzz/seeds/sim_config $root/data/paper/table1.json $root/data/paper/table1-saturated.json" ;;
    certificate) echo "$root/fuzz/seeds/certificate" ;;
    *) echo "fuzz.sh: unknown target $1 (expected one of: ${all_targets[*]})" >&2; exit 2 ;;
  esac
}
for t in "${targets[@]}"; do seeds "$t" >/dev/null; done

for tool in clang clang++; do
  command -v "$tool" >/dev/null || { echo "fuzz.sh: $tool not found (bash scripts/setup.sh installs it)" >&2; exit 2; }
done
jobs="$(nproc 2>/dev/null || echo 2)"
echo "== fuzz: building (clang, libFuzzer + ASan + UBSan) in $build_dir"
mkdir -p "$build_dir"
if ! CC=clang CXX=clang++ cmake -S "$root" -B "$build_dir" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCOBA_FUZZ=ON \
  -DCOBA_SANITIZE=OFF -DCOBA_BUILD_TESTS=OFF -DCOBA_BUILD_BENCH=OFF >"$build_dir/configure.log" 2>&1; then
  tail -n 20 "$build_dir/configure.log" >&2
  echo "fuzz.sh: configuring the fuzz build failed; see $build_dir/configure.log" >&2
  exit 1
fi
if ! cmake --build "$build_dir" -j "$jobs" --target $(printf 'fuzz_%s ' "${targets[@]}") >"$build_dir/build.log" 2>&1; then
  grep -E 'error|Error' "$build_dir/build.log" | head -n 20 >&2
  echo "fuzz.sh: the fuzz build failed (clang); see $build_dir/build.log" >&2
  exit 1
fi

export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
failed=()
for t in "${targets[@]}"; do
  exe="$build_dir/fuzz/fuzz_$t"
  corpus="$build_dir/corpus/$t"         # grows across local runs; CI starts afresh
  artifacts="$build_dir/artifacts/$t"
  regress="$root/tests/regress/fuzz/$t"
  mkdir -p "$corpus" "$artifacts"
  rm -f "$artifacts"/*
  # Only regular files go in: libFuzzer reads every file of a corpus folder.
  for s in $(seeds "$t") "$regress"; do
    [ -e "$s" ] || continue
    find "$s" -type f -size -65k -exec sh -c 'for f; do cp "$f" "$0/seed-$(cksum < "$f" | tr " " -)"; done' "$corpus" {} +
  done
  log="$build_dir/fuzz-$t.log"
  echo "== fuzz: $t for ${seconds}s ($(find "$corpus" -type f | wc -l) corpus inputs)"
  set +e
  "$exe" "$corpus" -max_total_time="$seconds" -timeout=5 -rss_limit_mb=2048 -max_len=65536 \
    -dict="$root/fuzz/dict/$t.dict" -artifact_prefix="$artifacts/" -print_final_stats=1 >"$log" 2>&1
  status=$?
  set -e
  # No stats (a run that failed to start) must not end the script here: it is reported below.
  { grep -E '^stat::(number_of_executed_units|average_exec_per_sec|peak_rss_mb):' "$log" || true; } | tr '\n' ' ' | sed 's/stat:://g'
  echo
  found=$(find "$artifacts" -type f | head -n 1)
  if [ "$status" -ne 0 ] || [ -n "$found" ]; then
    if [ -z "$found" ]; then
      echo "fuzz.sh: fuzz_$t failed (status $status) without an input; see $log" >&2
      tail -n 30 "$log" >&2
      failed+=("$t")
      continue
    fi
    mkdir -p "$regress"
    cp "$found" "$regress/"
    saved="$regress/$(basename "$found")"
    grep -m 1 -E 'ERROR: (AddressSanitizer|UndefinedBehaviorSanitizer|libFuzzer)|runtime error|fuzz oracle failed|==ERROR' "$log" >&2 || true
    echo "fuzz.sh: fuzz_$t found a failing input, saved as ${saved#"$root/"}; rerun: $exe $saved (log: $log)" >&2
    failed+=("$t")
  fi
done
if [ ${#failed[@]} -gt 0 ]; then
  echo "fuzz.sh: failing targets: ${failed[*]}" >&2
  exit 1
fi
echo "== fuzz: no failure in ${#targets[@]} targets, ${seconds}s each"
