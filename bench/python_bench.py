#!/usr/bin/env python3
"""The Python package's speed figures of bench/RESULTS.md ("Python package").

    PYTHONPATH=build/python /usr/bin/python3 bench/python_bench.py verify
    PYTHONPATH=build/python /usr/bin/python3 bench/python_bench.py gap --count 100000 --workers 2 --chunk 2000

verify: the median time of one coba.verify call on the disaster example
(against build/bench/bench_verify, the same call in C++), over 7 rounds of
20,000 calls. gap: coba.distributed.gap_study on a LocalCluster of WORKERS
single-threaded processes, the cluster's start and stop timed apart from the
study; the study's time is the median of --rounds runs. Compare it with
`coba gap --count N --jobs 2` (farm-bench)."""
import argparse
import statistics
import sys
import time

import coba


def bench_verify(args):
    instance = coba.Instance.load("data/examples/disaster/instance.json")
    for name in ("valid.json", "invalid-schedule.json"):
        allocation = coba.Allocation.load(f"data/examples/disaster/{name}")
        rounds = []
        for _ in range(args.rounds):
            start = time.perf_counter()
            for _ in range(args.calls):
                coba.verify(instance, allocation)
            rounds.append((time.perf_counter() - start) / args.calls)
        print(f"coba.verify {name}: median {statistics.median(rounds) * 1e6:.2f} us per call "
              f"(min {min(rounds) * 1e6:.2f}, max {max(rounds) * 1e6:.2f}; {args.rounds} rounds of {args.calls})")


def bench_gap(args):
    import coba.distributed as cd
    start = time.perf_counter()
    with cd.local_client(args.workers) as client:
        up = time.perf_counter()
        times = []
        for _ in range(args.rounds):
            t = time.perf_counter()
            study = cd.gap_study(client, args.count, seed=1, chunk=args.chunk)
            times.append(time.perf_counter() - t)
        down = time.perf_counter()
    end = time.perf_counter()
    print(f"coba.distributed.gap_study count={args.count} workers={args.workers} chunk={args.chunk}: "
          f"median {statistics.median(times):.2f} s (min {min(times):.2f}, max {max(times):.2f}; {args.rounds} runs); "
          f"cluster start {up - start:.2f} s, stop {end - down:.2f} s; {study.instances} instances, {len(study.rows)} rows")


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("what", choices=["verify", "gap"])
    parser.add_argument("--rounds", type=int, default=7)
    parser.add_argument("--calls", type=int, default=20000)
    parser.add_argument("--count", type=int, default=100000)
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--chunk", type=int, default=2000)
    args = parser.parse_args()
    if args.what == "verify":
        bench_verify(args)
    else:
        bench_gap(args)


if __name__ == "__main__":
    sys.exit(main())
