#!/usr/bin/python3
"""data/examples/allocators/greedy_auction.py keeps the external-allocator protocol
(docs/external-allocators.md): on every data/examples/*/instance.json and on
`coba gen --seed S` for S = 1..50 it either writes an allocation that `coba verify`
accepts (exit 0) or exits 1 with candidate-absent, robot-conflict or temporal on
the last line of stderr. Both ways of passing files are used: paths (instance,
output) for the bundled examples and odd seeds, standard input and output for
even seeds.

usage: check_example_allocators.py COBA_EXE SOURCE_DIR SCRATCH_DIR
"""
import glob
import os
import subprocess
import sys

REASONS = {"candidate-absent", "robot-conflict", "temporal"}
SEEDS = range(1, 51)
AT_LEAST = 24  # allocations on seeds 1..50: 26 (the exact solver finds 29 optima, 3 of them need indirect bids)


def main():
    coba, source, scratch = sys.argv[1], sys.argv[2], sys.argv[3]
    os.makedirs(scratch, exist_ok=True)
    greedy = os.path.join(source, "data", "examples", "allocators", "greedy_auction.py")
    failures = []
    allocated = {"examples": 0, "generated": 0}

    def run(label, instance, group, via_stdin):
        output = os.path.join(scratch, label + ".allocation.json")
        if os.path.exists(output):
            os.remove(output)
        if via_stdin:
            with open(instance, "rb") as f:
                r = subprocess.run([sys.executable, greedy], stdin=f, capture_output=True, timeout=60)
            if r.returncode == 0:
                with open(output, "wb") as f:
                    f.write(r.stdout)
        else:
            r = subprocess.run([sys.executable, greedy, instance, output], stdin=subprocess.DEVNULL,
                               capture_output=True, timeout=60)
            if r.returncode == 0 and r.stdout:
                failures.append(f"{label}: printed on stdout although an output file was given")
        err = r.stderr.decode("utf-8", "replace")
        if r.returncode == 0:
            v = subprocess.run([coba, "verify", instance, output], capture_output=True, text=True)
            if v.returncode != 0:
                failures.append(f"{label}: `coba verify` exited {v.returncode}:\n{v.stdout}{v.stderr}")
            allocated[group] += 1
        elif r.returncode == 1:
            lines = [line.strip() for line in err.splitlines() if line.strip()]
            reason = lines[-1] if lines else ""
            if reason not in REASONS:
                failures.append(f"{label}: refused with the reason {reason!r}, not one of {sorted(REASONS)}:\n{err}")
        else:
            failures.append(f"{label}: exited {r.returncode}:\n{err}")

    for instance in sorted(glob.glob(os.path.join(source, "data", "examples", "*", "instance.json"))):
        run(os.path.basename(os.path.dirname(instance)), instance, "examples", False)
    for seed in SEEDS:
        instance = os.path.join(scratch, f"gen-{seed}.json")
        g = subprocess.run([coba, "gen", "--seed", str(seed), "-o", instance], capture_output=True, text=True)
        if g.returncode != 0:
            failures.append(f"coba gen --seed {seed} exited {g.returncode}: {g.stderr}")
            continue
        run(f"gen-{seed}", instance, "generated", seed % 2 == 0)
    if allocated["generated"] < AT_LEAST:
        failures.append(f"only {allocated['generated']} allocations on seeds 1..50, expected at least {AT_LEAST}")
    for f in failures:
        print("FAIL " + f)
    print(f"greedy_auction.py: {allocated['examples']} bundled and {allocated['generated']} generated instances "
          f"allocated and verified, {len(failures)} failures")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
