#!/usr/bin/env python3
"""What the paper's study (cases/muller/paper.sweep.toml) costs on this machine, from the
bubbling-bed benchmark (BM_Fluidised of wetbed_gas_bench, bench/fluidised_bed.hpp):

    build/release/bench/wetbed_gas_bench --benchmark_filter=BM_Fluidised \\
        --benchmark_repetitions=3 --benchmark_out=fluid.json --benchmark_out_format=json
    bench/study_estimate.py fluid.json

Each case's bed time divided by its bed's rate (bed seconds per wall second): the dry cases
at the dry bed's rate (U = 0.6 m/s is taken at the 0.9 m/s bed's: a quieter bed costs no
more), each wet case at its V*'s. Two ways to spend two cores: one case at a time on two
threads, or two cases at once on one thread each (`wetbed sweep --jobs 2 --threads 2`: in
the sweep's order, the last run left alone on both threads). The cases, their order and
their run.duration come from the sweep file (--sweep). Medians over repetitions when the
file has them.
"""
import argparse
import json
import os
import re
import statistics
import sys
import tomllib

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def study(sweep_path):
    """[(case, bed, bed seconds)]: the sweep's cases in its order, each with the benchmark
    bed that stands for it (a dry case: the dry bed; a wet one: its V*'s) and its
    run.duration."""
    with open(sweep_path, "rb") as f:
        sweep = tomllib.load(f)["sweep"]
    out = []
    for name in sweep["cases"]:
        with open(os.path.join(os.path.dirname(sweep_path), name), "rb") as f:
            case = tomllib.load(f)
        stem = os.path.splitext(os.path.basename(name))[0]
        m = re.fullmatch(r"wet_1e-(\d)", stem)
        bed = f"wet_1e{m.group(1)}" if m else "dry" if stem.startswith("dry") else None
        if bed is None:
            sys.exit(f"{sweep_path}: case {name}: no benchmark bed stands for it (dry_* or wet_1e-N)")
        out.append((stem, bed, float(case["run"]["duration"])))
    return out


def rates(path):
    """{(bed, threads): median bed seconds per wall second}: of the repetitions, or where a
    file holds aggregates only (bench/compare.py's runs, the baselines), their median."""
    with open(path) as f:
        runs = json.load(f)["benchmarks"]
    seen, medians = {}, {}
    for b in runs:
        m = re.match(r"BM_Fluidised/(\w+)/threads:(\d+)", b.get("run_name", b["name"]))
        if not m or "bed_s_per_s" not in b:
            continue
        key = (m.group(1), int(m.group(2)))
        if b.get("run_type") != "aggregate":
            seen.setdefault(key, []).append(b["bed_s_per_s"])
        elif b.get("aggregate_name") == "median":
            medians[key] = b["bed_s_per_s"]
    out = {k: statistics.median(v) for k, v in seen.items()}
    return {**{k: v for k, v in medians.items() if k not in out}, **out}


def two_at_once(cases):
    """Wall time of `wetbed sweep --jobs 2 --threads 2`: cases in the sweep's order, each on
    one thread, the next case onto the first worker free; once none waits, the run left
    alone goes on with both threads. cases: (1-thread hours, 2-thread hours) per case."""
    queue = list(cases)
    running = []  # [fraction of the case left, 1-thread hours, 2-thread hours]
    clock = 0.0
    while queue or running:
        while queue and len(running) < 2:
            h1, h2 = queue.pop(0)
            running.append([1.0, h1, h2])
        alone = not queue and len(running) == 1
        speed = [1.0 / (c[2] if alone else c[1]) for c in running]  # fraction per hour
        dt = min(c[0] / v for c, v in zip(running, speed))
        clock += dt
        for c, v in zip(running, speed):
            c[0] -= v * dt
        running = [c for c in running if c[0] > 1e-12]
    return clock


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("json", help="wetbed_gas_bench --benchmark_out file with BM_Fluidised")
    ap.add_argument("--sweep", default=os.path.join(ROOT, "cases", "muller", "paper.sweep.toml"),
                    help="the study's sweep file (default: cases/muller/paper.sweep.toml)")
    args = ap.parse_args()
    r = rates(args.json)
    if not r:
        sys.exit(f"{args.json}: no BM_Fluidised results with bed_s_per_s")
    total = {1: [], 2: []}
    print(f"{'case':10} {'bed s':>6} {'1T bed s/s':>11} {'2T bed s/s':>11} {'2T h':>6}")
    for case, bed, seconds in study(args.sweep):
        row = [f"{case:10} {seconds:6.1f}"]
        for t in (1, 2):
            rate = r.get((bed, t))
            row.append(f"{rate:11.4f}" if rate else f"{'-':>11}")
            total[t].append(seconds / rate / 3600.0 if rate else None)
        row.append(f"{total[2][-1]:6.2f}" if total[2][-1] else f"{'-':>6}")
        print(" ".join(row))
    if None not in total[2]:
        print(f"one case at a time on 2 threads: {sum(total[2]):.2f} h")
    if None not in total[1] and None not in total[2]:
        print(f"two cases at once on 1 thread each, the last alone on 2 (--jobs 2): "
              f"{two_at_once(list(zip(total[1], total[2]))):.2f} h")


if __name__ == "__main__":
    main()
