#!/usr/bin/env python3
"""Run the benchmark suite and compare it with the committed baseline.

    bench/compare.py                      run every suite, compare with bench/baseline/
    bench/compare.py --suite protocol     one suite (dem, gas, protocol)
    bench/compare.py --filter 'Pair'      only benchmarks matching a regex
    bench/compare.py --update             make this run the new baseline
    bench/compare.py --suite gas --filter BM_Fluidised --update   replace only those entries
    bench/compare.py --new a.json --suite dem   compare an existing result file

Each suite runs with --benchmark_repetitions (default 5) and its aggregates; the median
real time of every benchmark is compared with the baseline's, and a benchmark more than
--threshold (default 15 %) slower is flagged as a regression (exit 1). The full statistical
comparison of Google Benchmark's own tool (Debian's libbenchmark-tools,
/usr/share/benchmark/compare.py, a Mann-Whitney U test over the repetitions) is printed
too when it is installed. Results go to build/bench/<suite>.json.

Machines are shared and noisy: compare runs taken on the same machine, quiet, and read a
flag against the noise the repetitions show (the "cv" column).
"""
import argparse
import json
import os
import re
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SUITES = {"dem": "wetbed_bench", "gas": "wetbed_gas_bench", "protocol": "wetbed_protocol_bench"}
GBENCH_COMPARE = "/usr/share/benchmark/compare.py"


def run_suite(binary, out, repetitions, filt):
    cmd = [binary, f"--benchmark_repetitions={repetitions}", "--benchmark_report_aggregates_only=true",
           "--benchmark_format=console", "--benchmark_out_format=json", f"--benchmark_out={out}"]
    if filt:
        cmd.append(f"--benchmark_filter={filt}")
    print("+", " ".join(cmd), flush=True)
    # The binaries run in the output's directory: a relative cache directory is the
    # caller's, so make it absolute first.
    env = dict(os.environ)
    if env.get("WETBED_BENCH_CACHE"):
        env["WETBED_BENCH_CACHE"] = os.path.abspath(env["WETBED_BENCH_CACHE"])
    subprocess.run(cmd, check=True, cwd=os.path.dirname(out), env=env)


def medians(path):
    """run_name -> (median real time in the file's unit, cv, particle_steps_per_s median)."""
    with open(path) as f:
        data = json.load(f)
    out = {}
    cvs = {}
    for b in data["benchmarks"]:
        name = b.get("run_name", b["name"])
        agg = b.get("aggregate_name")
        if agg == "median" or (agg is None and b.get("run_type") == "iteration" and name not in out):
            out[name] = (b["real_time"], b.get("time_unit", "ns"), b.get("particle_steps_per_s"))
        if agg == "cv":
            cvs[name] = b["real_time"]
    return {k: (t, u, r, cvs.get(k)) for k, (t, u, r) in out.items()}, data.get("context", {})


def compare(baseline, new, threshold):
    base, base_ctx = medians(baseline)
    cur, cur_ctx = medians(new)
    print(f"\nbaseline {os.path.relpath(baseline, ROOT)} ({base_ctx.get('date', '?')}, "
          f"{base_ctx.get('num_cpus', '?')} cpus) vs this run ({cur_ctx.get('date', '?')})")
    print(f"{'benchmark':<62} {'base':>10} {'now':>10} {'change':>8} {'cv':>6}  particle-steps/s")
    regressions = []
    for name in sorted(set(base) | set(cur)):
        if name not in base or name not in cur:
            print(f"{name:<62} {'(only in ' + ('baseline' if name in base else 'this run') + ')':>28}")
            continue
        tb, unit, _, _ = base[name]
        tn, unit_n, rate, cv = cur[name]
        if unit != unit_n:
            print(f"{name:<62} units differ ({unit} vs {unit_n})")
            continue
        change = tn / tb - 1.0
        flag = change > threshold
        if flag:
            regressions.append((name, change))
        print(f"{name:<62} {tb:>9.4g}{unit[0] if unit != 's' else 's'} {tn:>9.4g}{unit[0] if unit != 's' else 's'} "
              f"{100 * change:>+7.1f}% {'' if cv is None else f'{100 * cv:5.1f}%'}"
              f"  {'' if rate is None else f'{rate:.3g}'}{'  <-- REGRESSION' if flag else ''}")
    return regressions


def merge_baseline(baseline, new):
    """The baseline with the benchmarks of `new` (a filtered run) in place of its entries
    of the same names, the rest kept; each entry carries its own run's date
    (`baseline_date`), since the file's context is the older run's. Returns how many names."""
    with open(baseline) as f:
        base = json.load(f)
    with open(new) as f:
        cur = json.load(f)
    date = cur.get("context", {}).get("date", "?")
    names = {b.get("run_name", b["name"]) for b in cur["benchmarks"]}
    kept = [b for b in base["benchmarks"] if b.get("run_name", b["name"]) not in names]
    for b in cur["benchmarks"]:
        b["baseline_date"] = date
    base["benchmarks"] = kept + cur["benchmarks"]
    with open(baseline, "w") as g:
        json.dump(base, g, indent=2)
        g.write("\n")
    return len(names)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--suite", choices=sorted(SUITES), action="append", help="suite(s) to run (default all)")
    ap.add_argument("--build", default=os.path.join(ROOT, "build", "release"), help="the Release build directory")
    ap.add_argument("--repetitions", type=int, default=5)
    ap.add_argument("--filter", default="", help="benchmark name regex")
    ap.add_argument("--threshold", type=float, default=0.15, help="slower by more than this fraction flags")
    ap.add_argument("--baseline-dir", default=os.path.join(ROOT, "bench", "baseline"))
    ap.add_argument("--new", help="an existing result file to compare (with one --suite) instead of running")
    ap.add_argument("--update", action="store_true", help="store this run as the baseline (with --filter: only the entries it ran)")
    args = ap.parse_args()
    suites = args.suite or sorted(SUITES)
    if args.new and len(suites) != 1:
        ap.error("--new needs exactly one --suite")
    out_dir = os.path.join(args.build, "bench")
    os.makedirs(out_dir, exist_ok=True)
    regressions = []
    for suite in suites:
        new = args.new or os.path.join(out_dir, suite + ".json")
        if not args.new:
            binary = os.path.join(args.build, "bench", SUITES[suite])
            if not os.path.exists(binary):
                sys.exit(f"{binary}: not built (cmake --preset release && cmake --build --preset release)")
            run_suite(binary, new, args.repetitions, args.filter)
        baseline = os.path.join(args.baseline_dir, suite + ".json")
        if args.update:
            os.makedirs(args.baseline_dir, exist_ok=True)
            if args.filter and os.path.exists(baseline):
                merged = merge_baseline(baseline, new)
                print(f"baseline {baseline}: {merged} benchmark(s) matching {args.filter!r} replaced or added")
            else:
                with open(new) as f, open(baseline, "w") as g:
                    g.write(f.read())
                print(f"baseline {baseline} updated")
            continue
        if not os.path.exists(baseline):
            print(f"{suite}: no baseline {baseline} yet (--update makes one)")
            continue
        regressions += compare(baseline, new, args.threshold)
        if os.path.exists(GBENCH_COMPARE):
            r = subprocess.run([sys.executable, GBENCH_COMPARE, "--no-color", "-a", "benchmarks", baseline, new],
                               capture_output=True, text=True)
            print("\nGoogle Benchmark compare.py:\n" + (r.stdout if r.returncode == 0 else r.stderr))
    if regressions:
        print(f"\n{len(regressions)} regression(s) above {100 * args.threshold:.0f} %:")
        for name, change in regressions:
            print(f"  {name}: {100 * change:+.1f} %")
        sys.exit(1)


if __name__ == "__main__":
    main()
