#!/usr/bin/env python3
"""The tables of docs/reproduction.md from a `coba sweep` output folder.

    python3 scripts/reproduction-tables.py SWEEP_DIR

Per figure (SWEEP_DIR/figN.csv): mean ± 95 % confidence half-width of NCT and
NFT per point and approach. Then, from the per-run files (SWEEP_DIR/figN/runs/
pK-APPROACH-rR.json; run R of every approach uses the same seed, so the site
arrivals are the same), the paired difference CoBA − baseline in NCT per point,
mean ± 95 % half-width (Student t), and how many of those intervals exclude 0.
"""
import csv
import json
import math
import os
import re
import statistics
import sys

# Two-sided 95 % quantiles of Student's t for 1..30 degrees of freedom.
T975 = [12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228, 2.201, 2.179, 2.160, 2.145, 2.131,
        2.120, 2.110, 2.101, 2.093, 2.086, 2.080, 2.074, 2.069, 2.064, 2.060, 2.056, 2.052, 2.048, 2.045, 2.042]
FIGURES = {5: "n_r", 6: "lambda", 7: "mu2", 8: "composition", 9: "mu1"}


def half_width(values):
    if len(values) < 2:
        return float("nan")
    df = len(values) - 1
    t = T975[df - 1] if df <= len(T975) else 1.960
    return t * statistics.stdev(values) / math.sqrt(len(values))


def figure_table(path, number):
    rows = list(csv.DictReader(open(path)))
    approaches = list(dict.fromkeys(r["approach"] for r in rows))
    points = list(dict.fromkeys(r["point"] for r in rows))
    by = {(r["point"], r["approach"]): r for r in rows}
    runs = rows[0]["runs"]
    print(f"Figure {number} ({FIGURES[number]}), {runs} runs per point")
    head = [FIGURES[number]] + (["Het"] if number == 8 else []) + ["issued"]
    head += [f"NCT {a}" for a in approaches] + [f"NFT {a}" for a in approaches]
    head += ["sub-networks", "indirect awards (CoBA)"]
    print("| " + " | ".join(head) + " |")
    print("|" + "---|" * len(head))
    for p in points:
        first = by[(p, approaches[0])]
        cells = [first["label"]] + ([f"{float(first['social_entropy']):.2f}"] if number == 8 else [])
        cells.append(f"{float(first['sites_issued_mean']):.1f}")
        for key in ("nct", "nft"):
            for a in approaches:
                r = by[(p, a)]
                cells.append(f"{float(r[key + '_mean']):.1f} ± {float(r[key + '_ci95']):.1f}")
        coba = by.get((p, "coba"), first)
        cells += [f"{float(coba['mean_subnetworks_mean']):.2f}", f"{float(coba['indirect_awards_mean']):.1f}"]
        print("| " + " | ".join(cells) + " |")
    print()
    return rows


def paired(folder, number, rows):
    runs_dir = os.path.join(folder, f"fig{number}", "runs")
    if not os.path.isdir(runs_dir):
        return []
    nct = {}
    for name in os.listdir(runs_dir):
        m = re.fullmatch(r"p(\d+)-([a-z]+)-r(\d+)\.json", name)
        if m:
            nct[(m.group(1), m.group(2), int(m.group(3)))] = json.load(open(os.path.join(runs_dir, name)))["nct"]
    want = int(rows[0]["runs"])
    labels = {r["point"]: r["label"] for r in rows}
    out = []
    for p, label in labels.items():
        for base in ("traderbots", "cobos"):
            diffs = [nct[(p, "coba", k)] - nct[(p, base, k)] for k in range(want)
                     if (p, "coba", k) in nct and (p, base, k) in nct]
            if len(diffs) >= 2:
                out.append((number, label, base, statistics.mean(diffs), half_width(diffs)))
    return out


def main():
    if len(sys.argv) != 2:
        sys.exit("usage: reproduction-tables.py SWEEP_DIR")
    folder = sys.argv[1]
    comparisons = []
    for number in FIGURES:
        path = os.path.join(folder, f"fig{number}.csv")
        if os.path.exists(path):
            comparisons += paired(folder, number, figure_table(path, number))
    if comparisons:
        print("Paired CoBA − baseline in NCT (same seeds), mean ± 95 % half-width")
        print("| figure | point | baseline | difference |")
        print("|---|---|---|---|")
        for number, label, base, mean, hw in comparisons:
            mark = " *" if abs(mean) > hw else ""
            print(f"| {number} | {label} | {base} | {mean:+.2f} ± {hw:.2f}{mark} |")
        excluding = sum(1 for c in comparisons if abs(c[3]) > c[4])
        print()
        print(f"{excluding} of {len(comparisons)} intervals exclude 0 (marked *).")


if __name__ == "__main__":
    main()
