#!/usr/bin/env bash
# Whole-process timings of `coba temporal pc|solve` on the inputs of the GQR
# comparison (5 networks per file), medians over repeated runs (hyperfine),
# plus how solve time grows with n (per network: answer, seconds/search
# nodes). Prints markdown for bench/RESULTS.md.
#   bench/temporal.sh [BUILD_DIR] [RUNS]
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${1:-$root/build}"
runs="${2:-5}"
coba="$build/apps/coba"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT

gen() { "$coba" temporal gen "$@"; }
gen --model nebel -n 1000 -d 9.5 -l 6.5 -c 5 -s 1 -o "$work/pc1000.gqr"
gen --model nebel -n 100 -d 9.5 -l 6.5 -c 5 -s 1 -o "$work/a100.gqr"
gen --model nebel -n 500 -d 9.5 -l 6.5 -c 5 -s 1 -o "$work/a500.gqr"
gen --model planted -n 1000 -d 20 -l 6.5 -c 5 -s 1 -o "$work/p1000.gqr"

median() {  # command...: median wall time in seconds over $runs runs
  hyperfine --runs "$runs" --warmup 1 --export-json "$work/h.json" --style none "$*" >/dev/null 2>&1
  python3 -c "import json; print('%.3f' % json.load(open('$work/h.json'))['results'][0]['median'])"
}
verdicts() {  # file limit: the per-network answers, times and search nodes of one run
  "$coba" temporal solve --json --time-limit "$2" "$1" | python3 -c "
import sys, json
rows = [json.loads(l) for l in sys.stdin]
print(', '.join('%s %.2fs/%dn' % ({True: 'sat', False: 'unsat', None: 'unknown'}[r['consistent']], r['seconds'], r['nodes']) for r in rows))"
}

echo "| input | command | median (s) | per network |"
echo "|---|---|---|---|"
echo "| A(1000, 9.5, 6.5) x5 | \`coba temporal pc\` | $(median "$coba" temporal pc "$work/pc1000.gqr") | |"
echo "| A(100, 9.5, 6.5) x5 | \`coba temporal solve\` | $(median "$coba" temporal solve "$work/a100.gqr") | $(verdicts "$work/a100.gqr" 60) |"
echo "| A(500, 9.5, 6.5) x5 | \`coba temporal solve --time-limit 60\` | (one run) | $(verdicts "$work/a500.gqr" 60) |"
echo "| planted n=1000, d=20, l=6.5 x5 | \`coba temporal solve --time-limit 60\` | (one run) | $(verdicts "$work/p1000.gqr" 60) |"
echo
echo "Growth with n (A(n, 9.5, 6.5), 5 networks each, time limit 30 s per network):"
echo
echo "| n | pc median (s, 5 networks) | solve: per network |"
echo "|---|---|---|"
for n in 50 100 200 500 1000; do
  gen --model nebel -n "$n" -d 9.5 -l 6.5 -c 5 -s 1 -o "$work/g$n.gqr"
  echo "| $n | $(median "$coba" temporal pc "$work/g$n.gqr") | $(verdicts "$work/g$n.gqr" 30) |"
done
