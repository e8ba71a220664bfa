#!/usr/bin/env bash
# The main job on the bundled example: installs what is missing, builds, then
# decides the bundled temporal networks and checks the proofs it wrote.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$root/scripts/setup.sh"
coba="$root/build/apps/coba"
out="$(mktemp -d)"
trap 'rm -rf "$out"' EXIT
echo "== coba temporal solve data/temporal/example.gqr --proof"
"$coba" temporal solve "$root/data/temporal/example.gqr" --proof "$out/example.proof"
echo "== coba proof check (independent checker)"
"$coba" proof check "$out/example.proof"
