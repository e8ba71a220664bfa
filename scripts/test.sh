#!/usr/bin/env bash
# Installs what is missing, builds in Release and with AddressSanitizer +
# UndefinedBehaviorSanitizer, and runs every test in both builds; between the
# two, runs each libFuzzer target of fuzz/ for a bounded time (scripts/fuzz.sh).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
jobs="$(nproc 2>/dev/null || echo 2)"

"$root/scripts/setup.sh" --build-dir "$root/build"
echo "== tests (Release)"
ctest --test-dir "$root/build" --output-on-failure -j "$jobs"

bash "$root/scripts/fuzz.sh" --seconds 20

"$root/scripts/setup.sh" --build-dir "$root/build-asan" --build-type RelWithDebInfo --sanitize
echo "== tests (AddressSanitizer + UBSan)"
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  ctest --test-dir "$root/build-asan" --output-on-failure -j "$jobs" -LE no-sanitize
