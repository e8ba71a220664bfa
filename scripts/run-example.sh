#!/usr/bin/env bash
# The main job on a bundled example: installs what is missing, builds, then
# takes one disaster-response site (data/examples/disaster) through coba:
# check the instance, clear the auction exactly with a certificate, verify
# the allocation and the certificate independently, clear it with CoBA's
# polynomial heuristic and verify that too, draw it, repair a broken
# schedule, run a small gap study of the heuristics against the optimum,
# and four short runs of the disaster-response simulation (Table 1).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$root/scripts/setup.sh"
coba="$root/build/apps/coba"
site="$root/data/examples/disaster"
out="${COBA_EXAMPLE_OUT:-$root/build/example}"
mkdir -p "$out"
run() { echo; echo "== coba $*"; "$coba" "$@"; }
run check "$site/instance.json"
run solve "$site/instance.json" --proof "$out/disaster.cert" -o "$out/disaster.allocation.json"
run verify "$site/instance.json" "$out/disaster.allocation.json"
run proof check "$out/disaster.cert" --instance "$site/instance.json"
run allocate "$site/instance.json" --method coba -o "$out/disaster.coba.json" --stats
run verify "$site/instance.json" "$out/disaster.coba.json"
run gantt "$site/instance.json" "$out/disaster.allocation.json" -o "$out/disaster.svg"
echo; echo "== coba verify on an allocation broken on purpose (exit 1 expected)"
"$coba" verify "$site/instance.json" "$site/bad-times.json" || true
run repair "$site/instance.json" "$site/bad-times.json" -o "$out/disaster.repaired.json"
run verify "$site/instance.json" "$out/disaster.repaired.json"
run gap --count 200 --seed 1 --csv "$out/gap.csv" --plot "$out/gap.svg"
run sim --config "$root/data/paper/table1.json" --steps 20000 --runs 4
echo; echo "outputs in $out (the Gantt chart: $out/disaster.svg; the gap plot: $out/gap.svg)"
