#!/usr/bin/env python3
"""What the paper's study (cases/muller/paper.sweep.toml) costs on this machine, from the
bubbling-bed benchmark (BM_Fluidised of wetbed_gas_bench, bench/fluidised_bed.hpp):

    build/release/bench/wetbed_gas_bench --benchmark_filter=BM_Fluidised \\
        --benchmark_repetitions=3 --benchmark_out=fluid.json --benchmark_out_format=json
    bench/study_estimate.py fluid.json

Each case's bed time divided by its bed's rate (bed seconds per wall second): the dry cases
at the dry bed's rate (U = 0.6 m/s is taken at the 0.9 m/s bed's: a quieter bed costs no
more), each wet case at its V*'s. Two ways to spend two cores: one case at a time on two
threads, or two cases at once on one thread each (`wetbed sweep --jobs 2`; the longest
cases first, packed greedily onto the two). Medians over repetitions when the file has them.
"""
import argparse
import json
import re
import statistics
import sys

# (case, bed, bed seconds): paper.sweep.toml's cases and their run.duration.
STUDY = [("dry_u0.6", "dry", 15.0), ("dry_u0.9", "dry", 15.0), ("wet_1e-5", "wet_1e5", 25.0),
         ("wet_1e-4", "wet_1e4", 25.0), ("wet_1e-3", "wet_1e3", 25.0)]


def rates(path):
    """{(bed, threads): median bed seconds per wall second}."""
    with open(path) as f:
        runs = json.load(f)["benchmarks"]
    seen = {}
    for b in runs:
        if b.get("run_type") == "aggregate":
            continue
        m = re.match(r"BM_Fluidised/(\w+)/threads:(\d+)", b["name"])
        if m and "bed_s_per_s" in b:
            seen.setdefault((m.group(1), int(m.group(2))), []).append(b["bed_s_per_s"])
    return {k: statistics.median(v) for k, v in seen.items()}


def two_at_once(hours):
    """Wall time of jobs on two one-thread workers, longest first onto the less loaded."""
    load = [0.0, 0.0]
    for h in sorted(hours, reverse=True):
        load[load.index(min(load))] += h
    return max(load)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("json", help="wetbed_gas_bench --benchmark_out file with BM_Fluidised")
    args = ap.parse_args()
    r = rates(args.json)
    if not r:
        sys.exit(f"{args.json}: no BM_Fluidised results with bed_s_per_s")
    total = {1: [], 2: []}
    print(f"{'case':10} {'bed s':>6} {'1T bed s/s':>11} {'2T bed s/s':>11} {'2T h':>6}")
    for case, bed, seconds in STUDY:
        row = [f"{case:10} {seconds:6.1f}"]
        for t in (1, 2):
            rate = r.get((bed, t))
            row.append(f"{rate:11.4f}" if rate else f"{'-':>11}")
            total[t].append(seconds / rate / 3600.0 if rate else None)
        row.append(f"{total[2][-1]:6.2f}" if total[2][-1] else f"{'-':>6}")
        print(" ".join(row))
    if None not in total[2]:
        print(f"one case at a time on 2 threads: {sum(total[2]):.2f} h")
    if None not in total[1]:
        print(f"two cases at once on 1 thread each (--jobs 2): {two_at_once(total[1]):.2f} h")


if __name__ == "__main__":
    main()
