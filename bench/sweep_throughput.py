#!/usr/bin/env python3
"""Sweep throughput: the four-case liquid-content sweep of the Müller bed run two
cases at a time on one thread each (a run left alone, the sweep's last, on both), against one
case at a time on two threads. Each
configuration runs the whole sweep from scratch (a fresh output directory, so nothing is
reused) `--reps` times; the figure is the sweep's particle-steps (the sum over its runs of
steps x particles, from their summary.json) over its wall time, median over the reps.

    /usr/bin/python3 bench/sweep_throughput.py --wetbed build/release/wetbed
    /usr/bin/python3 bench/sweep_throughput.py --wetbed build/release/wetbed --smoke   # seconds

The Müller cases start from the settled bed (run cases/muller/settle.toml first); --smoke
uses a 500-particle bed of its own instead and only checks that the measurement runs.
"""
import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

SMOKE_CASE = os.path.join(ROOT, "cases", "smoke", "small_wet_bed.toml")

CONFIGS = [("2 runs at a time x 1 thread", 2), ("1 run at a time x 2 threads", 1)]


def sweep_once(wetbed, case, duration, jobs, threads, values):
    with tempfile.TemporaryDirectory() as tmp:
        sweep = os.path.join(tmp, "liquid.sweep.toml")
        with open(sweep, "w") as f:
            f.write('[sweep]\ncase = "{}"\nkey = "liquid.relative_volume"\nvalues = [{}]\nout = "{}"\n'.format(
                case, ", ".join(values), os.path.join(tmp, "out")))
        args = [wetbed, "sweep", sweep, "--jobs", str(jobs), "--threads", str(threads), "--quiet",
                "--set", "run.duration={}".format(duration),
                "--set", "analysis.average=[0.0,{}]".format(duration),
                "--set", "output.snapshot_interval={}".format(duration)]
        start = time.monotonic()
        proc = subprocess.run(args, capture_output=True, text=True)
        wall = time.monotonic() - start
        if proc.returncode != 0:
            sys.exit("sweep failed ({}):\n{}".format(" ".join(args), proc.stderr))
        steps = 0
        out = os.path.join(tmp, "out")
        for name in sorted(os.listdir(out)):
            summary = os.path.join(out, name, name + ".summary.json")
            if os.path.exists(summary):
                with open(summary) as f:
                    s = json.load(f)
                steps += s["steps"] * s["particles"]
        if steps == 0:
            sys.exit("no run summaries in " + out)
        return steps / wall, wall


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--wetbed", required=True)
    ap.add_argument("--reps", type=int, default=3)
    ap.add_argument("--duration", type=float, default=0.05, help="simulated s per case")
    ap.add_argument("--threads", type=int, default=2, help="threads in all (the machine's cores)")
    ap.add_argument("--smoke", action="store_true", help="a small bed, one rep, a few ms")
    ap.add_argument("--json", help="write the medians here")
    a = ap.parse_args()
    wetbed = os.path.abspath(a.wetbed)
    values = ["0.0", "1e-5", "1e-4", "1e-3"]
    if a.smoke:
        case, reps, duration = SMOKE_CASE, 1, 0.005
    else:
        case, reps, duration = os.path.join(ROOT, "cases", "muller", "wet_1e-4.toml"), a.reps, a.duration
        settled = os.path.join(ROOT, "runs", "settle", "settle.h5")
        if not os.path.exists(settled):
            sys.exit("no settled bed at {}: run `wetbed run cases/muller/settle.toml` first".format(settled))
    results = {}
    # Interleaved repetitions, so that a slow spell of a shared machine hits both.
    for rep in range(reps):
        for label, jobs in CONFIGS:
            rate, wall = sweep_once(wetbed, case, duration, jobs, a.threads, values)
            results.setdefault(label, []).append(rate)
            print("  rep {} {:<30} {:.3e} particle-steps/s ({:.1f} s)".format(rep + 1, label, rate, wall),
                  flush=True)
    med = {label: statistics.median(r) for label, r in results.items()}
    print("sweep of {} cases ({} s each{}), medians of {}:".format(len(values), duration,
                                                                   ", smoke bed" if a.smoke else "", reps))
    for label, _ in CONFIGS:
        print("  {:<30} {:.3e} particle-steps/s".format(label, med[label]))
    ratio = med[CONFIGS[0][0]] / med[CONFIGS[1][0]]
    print("  ratio (two at a time / one on two threads): {:.3f}".format(ratio))
    if a.json:
        with open(a.json, "w") as f:
            json.dump({"duration": duration, "reps": reps, "smoke": a.smoke, "runs": results,
                       "medians": med, "ratio": ratio}, f, indent=2)


if __name__ == "__main__":
    main()
