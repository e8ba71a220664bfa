#!/usr/bin/env bash
# Whole-process timings of one `coba sim` run (100,000 steps by default) as
# the team grows (Table 1's 8/8/4 proportions, n_r = 20 ... 200) and as the
# arrival rate λ grows (Table 1's team), medians over repeated runs
# (hyperfine: median wall, mean user + system CPU). Prints markdown for bench/RESULTS.md.
#   bench/sim.sh [BUILD_DIR] [RUNS] [STEPS]
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${1:-$root/build}"
runs="${2:-3}"
steps="${3:-100000}"
coba="$build/apps/coba"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT

# config robots lambda: Table 1 with n_r robots split 40/40/20 % and rate lambda.
config() {
  python3 - "$root/data/paper/table1.json" "$1" "$2" "$3" <<'EOF'
import json, sys
src, out, robots, lam = sys.argv[1], sys.argv[2], int(sys.argv[3]), float(sys.argv[4])
c = json.load(open(src))
t1 = t2 = round(robots * 0.4)
c["robot_types"]["TYPE1"]["count"], c["robot_types"]["TYPE2"]["count"] = t1, t2
c["robot_types"]["TYPE3"]["count"] = robots - t1 - t2
c["arrivals"]["lambda"] = lam
json.dump(c, open(out, "w"))
EOF
}
row() {  # label robots lambda
  config "$work/c.json" "$2" "$3"
  hyperfine --runs "$runs" --warmup 0 --export-json "$work/h.json" --style none \
    "$coba sim --config $work/c.json --steps $steps --seed 1" >/dev/null 2>&1
  python3 - "$work/h.json" "$1" <<'EOF'
import json, sys
r = json.load(open(sys.argv[1]))["results"][0]
print("| %s | %.2f | %.2f |" % (sys.argv[2], r["median"], r["user"] + r["system"]))
EOF
}

echo "Team size (λ = 8), $steps steps, median of $runs:"
echo
echo "| n_r (TYPE1/TYPE2/TYPE3 = 40/40/20 %) | wall, median (s) | CPU, mean (s) |"
echo "|---|---|---|"
for n in 20 50 100 150 200; do row "$n" "$n" 8; done
echo
echo "Arrival rate (n_r = 20), $steps steps, median of $runs:"
echo
echo "| λ (sites per 10,000 steps) | wall, median (s) | CPU, mean (s) |"
echo "|---|---|---|"
for l in 4 8 16 32; do row "$l" 20 "$l"; done
