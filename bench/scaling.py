#!/usr/bin/env python3
"""Thread scaling of the reference protocol, by part of the step, in one interleaved run.

    bench/scaling.py                                  # packed, kick, vib, packed_wet; 3 rounds
    bench/scaling.py --segments packed kick --rounds 5 --json build/scaling.json

The target is 2 threads >= 1.8 x one thread. On this machine the same binary runs up to
1.35 x slower for minutes at a time, so 1-thread and 2-thread figures from runs minutes
apart say little about scaling. Here each segment runs on 1 and on 2 threads back to back
(one process each, the order swapping every round, as bench/ab.py does), and the table
gives, per segment and thread count, the medians of particle-steps/s and of the
microseconds per step in each part of the step (Simulation::phase_seconds, the
benchmark's us_* counters), then the scaling: the median and range of the rounds' own
2-thread / 1-thread ratios of the rate, and of each part's time.

Each round also runs the segment's twin (BM_ProtocolTwin, unless --no-twin): two beds side
by side in one process, each on its own thread, sharing nothing. Its rate over the
1-thread rate is the ceiling, what the two cores give when the threads share no data; the
2-thread rate over the twin's says how much of that ceiling one shared bed reaches. The
three runs of a segment take turns at going first.

Beds are cached in $WETBED_BENCH_CACHE (default build/bench_cache), as for the benchmark
itself. --smoke runs the shortened protocol of the test suite (WETBED_BENCH_SETTLE_TIME):
it checks that the script works, and measures nothing.
"""
import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SEGMENTS = ["packed", "kick", "vib", "packed_wet"]
PARTS = ["gas", "kick_drift", "rebuild", "pair_pass", "gather", "lubrication", "checks"]


def run(binary, segment, threads, env):
    """One segment on `threads` threads, or "twin" (two beds on one thread each, side by
    side): (particle-steps/s, {part: us per step})."""
    with tempfile.NamedTemporaryFile(suffix=".json") as out:
        name = f"BM_ProtocolTwin/{segment}/" if threads == "twin" else f"BM_Protocol/{segment}/threads:{threads}/"
        cmd = [binary, f"--benchmark_filter=^{name}",
               f"--benchmark_out={out.name}", "--benchmark_out_format=json"]
        done = subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True, env=env)
        if done.returncode != 0:
            sys.exit(f"bench/scaling.py: {' '.join(cmd)} failed ({done.returncode}):\n{done.stderr}")
        with open(out.name) as f:
            runs = [b for b in json.load(f)["benchmarks"] if b.get("run_type") != "aggregate"]
    if len(runs) != 1:
        sys.exit(f"bench/scaling.py: expected one benchmark for {segment} on {threads} threads, got {len(runs)}")
    b = runs[0]
    return b["particle_steps_per_s"], {p: b.get("us_" + p, 0.0) for p in PARTS}


def ratio_text(pairs):
    """The median and range of one/two ratios of (one-thread, two-thread) figure pairs."""
    r = [a / b for a, b in pairs if b > 0]
    return f"{statistics.median(r):.2f} [{min(r):.2f}, {max(r):.2f}]" if r else "-"


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--bench", default=os.path.join(ROOT, "build", "release", "bench", "wetbed_protocol_bench"),
                    help="the protocol benchmark binary (default build/release/bench/wetbed_protocol_bench)")
    ap.add_argument("--segments", nargs="+", default=SEGMENTS, help=f"of {', '.join(SEGMENTS)} (default all)")
    ap.add_argument("--rounds", type=int, default=3, help="rounds of the 1-thread, 2-thread and twin runs (default 3)")
    ap.add_argument("--json", help="write every round's figures to this file")
    ap.add_argument("--no-twin", action="store_true",
                    help="skip the twin runs (two beds on one thread each: the ceiling for 2 threads)")
    ap.add_argument("--smoke", action="store_true", help="the test suite's shortened protocol (measures nothing)")
    args = ap.parse_args()
    if args.rounds < 1:
        sys.exit("bench/scaling.py: --rounds must be >= 1")
    unknown = [s for s in args.segments if s not in SEGMENTS]
    if unknown:
        sys.exit(f"bench/scaling.py: unknown segment {unknown[0]!r} (the protocol has {', '.join(SEGMENTS)})")
    if not os.access(args.bench, os.X_OK):
        sys.exit(f"bench/scaling.py: {args.bench} is missing or not executable: build the release preset first")
    env = dict(os.environ)
    env.setdefault("WETBED_BENCH_CACHE", os.path.join(ROOT, "build", "bench_cache"))
    os.makedirs(env["WETBED_BENCH_CACHE"], exist_ok=True)
    if args.smoke:
        env["WETBED_BENCH_SETTLE_TIME"] = "0.005"

    kinds = (1, 2) if args.no_twin else (1, 2, "twin")
    figures = {s: {t: [] for t in kinds} for s in args.segments}
    for r in range(args.rounds):
        for s in args.segments:
            for t in kinds[r % len(kinds):] + kinds[:r % len(kinds)]:  # who runs first rotates
                what = "two beds on one thread each" if t == "twin" else f"{t} thread{'s' if t > 1 else ''}"
                print(f"round {r + 1}/{args.rounds}: {s} on {what}", flush=True)
                figures[s][t].append(run(args.bench, s, t, env))

    shown = [p for p in PARTS if any(f[1][p] > 0 for s in args.segments for t in kinds for f in figures[s][t])]
    print(f"\nmedians of {args.rounds} rounds; parts in us per step; scaling = 1-thread time / 2-thread time,"
          " the median [range] of the rounds' own ratios")
    if not args.no_twin:
        print("twin = two beds side by side in one process, one thread each (rate: both beds; parts: per bed);"
              " ceiling = twin rate / 1-thread rate, the scaling when the threads share no data")
    header = f"{'segment':11s} {'threads':>7s} {'steps/s':>9s} " + " ".join(f"{p:>10s}" for p in shown)
    print(header)
    for s in args.segments:
        for t in kinds:
            rows = figures[s][t]
            rate = statistics.median(f[0] for f in rows)
            parts = " ".join(f"{statistics.median(f[1][p] for f in rows):10.1f}" for p in shown)
            print(f"{s:11s} {t:>7} {rate:9.3g} {parts}")
        one, two = figures[s][1], figures[s][2]
        scaling = [f"rate {ratio_text([(b[0], a[0]) for a, b in zip(one, two)])}"]
        scaling += [f"{p} {ratio_text([(a[1][p], b[1][p]) for a, b in zip(one, two)])}"
                    for p in shown if statistics.median(f[1][p] for f in one) >= 1.0]
        print(f"{'':11s} scaling: " + ", ".join(scaling))
        if not args.no_twin:
            twin = figures[s]["twin"]
            print(f"{'':11s} ceiling: rate {ratio_text([(b[0], a[0]) for a, b in zip(one, twin)])};"
                  f" 2 threads reach {ratio_text([(b[0], a[0]) for a, b in zip(twin, two)])} of it")
    if args.json:
        with open(args.json, "w") as f:
            json.dump({s: {str(t): [{"particle_steps_per_s": a, "us_per_step": b} for a, b in figures[s][t]]
                           for t in kinds} for s in args.segments}, f, indent=1)
        print(f"\nwritten: {args.json}")


if __name__ == "__main__":
    main()
