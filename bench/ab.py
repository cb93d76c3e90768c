#!/usr/bin/env python3
"""Interleaved A/B of the benchmarks: an earlier commit against the working build.

    bench/ab.py --base d593077 --suite dem --filter 'BM_(Step|Gather)/threads:2'
    bench/ab.py --base HEAD~3 --suite protocol --filter 'BM_Protocol/vib' --rounds 5

This machine has slow phases that last minutes (the same binary runs up to 1.35 x slower,
docs/performance.md), so a run compared with a baseline taken on another day can show a
change that is only the machine's. Here the two binaries run in turn, round after round,
on the same beds, one benchmark at a time (base and new of a benchmark back to back, the
order swapping each round), and the medians over the rounds are compared: a slow phase
hits both. Each round also gives a ratio of its own pair; the table shows their median
and range. Claim a ratio only when every round agrees on its direction and the range
clears 1, or with enough rounds that the medians are apart by more than the rounds'
spread. A null run, the base against itself (--new build/ab/<commit>-build/bench), shows
the noise floor of the moment: in the older form (every benchmark of one side, then every
one of the other) a null run of 4 rounds once read packed 2T 1.20 with every round
agreeing, which is why the two sides now alternate benchmark by benchmark.

The base commit is checked out as a git worktree in build/ab/<commit> and built there with
the release flags (Ninja, -DWETBED_NATIVE=ON: the release preset's), once; "new" is the
current build (build/release: build it first). Beds are cached in $WETBED_BENCH_CACHE
(default build/bench_cache) for new and in its ab-<commit>/ for the base (a cached bed
names its case as resolved from its own tree); the protocol's settled bed and the bubbling
beds (BM_Fluidised) are the new side's, copied there, so that both sides time the same
beds. Results go to build/ab/<commit>-results/.
"""
import argparse
import glob
import json
import os
import re
import shutil
import statistics
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SUITES = {"dem": "wetbed_bench", "gas": "wetbed_gas_bench", "protocol": "wetbed_protocol_bench"}
UNIT_US = {"ns": 1e-3, "us": 1.0, "ms": 1e3, "s": 1e6}


def git(*args):
    return subprocess.run(["git", "-C", ROOT, *args], check=True, capture_output=True, text=True).stdout.strip()


def build_base(commit, targets):
    """Build the benchmark targets of `commit` in its own worktree; the bench directory."""
    sha = git("rev-parse", "--short=12", commit)
    tree = os.path.join(ROOT, "build", "ab", sha)
    build = tree + "-build"
    if not os.path.isdir(tree):
        git("worktree", "add", "--detach", "-f", tree, sha)
    if not os.path.isfile(os.path.join(build, "build.ninja")):
        subprocess.run(["cmake", "-S", tree, "-B", build, "-G", "Ninja", "-DCMAKE_BUILD_TYPE=Release",
                        "-DWETBED_NATIVE=ON"], check=True, stdout=subprocess.DEVNULL)
    subprocess.run(["cmake", "--build", build, "--target", *targets], check=True)
    return sha, os.path.join(build, "bench")


def run(binary, filt, out, env):
    cmd = [binary, "--benchmark_format=json", f"--benchmark_out={out}", "--benchmark_out_format=json"]
    if filt:
        cmd.append(f"--benchmark_filter={filt}")
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL, env=env)
    with open(out) as f:
        data = json.load(f)
    times = {}
    for b in data["benchmarks"]:
        if b.get("run_type") == "aggregate":
            continue
        times[b["name"]] = (b["real_time"] * UNIT_US[b.get("time_unit", "ns")], b.get("core_rtt_ns"))
    return times


def share_protocol_bed(new_binary, new_cache, base_cache, new_env):
    """Both sides start the protocol's segments from one settled bed: the new side's.

    The protocol bed's cache key names the protocol, not the engine, so each side would
    otherwise keep the bed its own engine (or an older one) settled. Beds settled by
    engines whose bits differ are different beds, and the vib and kick segments that
    follow them do different work (1543 against 1059 contacts at the end of vib were
    measured; the pair pass read 5 % slower for code that had not changed)."""
    for name in ("protocol_settled.h5", "protocol_settled_smoke.h5"):
        mine = os.path.join(new_cache, name)
        if name == "protocol_settled.h5" and not os.path.isfile(mine):
            print("settling the protocol bed with the new binary (once), for both sides", flush=True)
            subprocess.run([new_binary, "--benchmark_filter=^BM_Protocol/packed/threads:2/"],
                           check=True, stdout=subprocess.DEVNULL, env=new_env)
        if os.path.isfile(mine):
            shutil.copyfile(mine, os.path.join(base_cache, name))


def share_fluidised_beds(new_cache, base_cache):
    """Both sides time the bubbling beds (BM_Fluidised) from the new side's cached states,
    as share_protocol_bed() does for the protocol: a base would otherwise make its own,
    5-15 minutes a bed. A bed is copied when the base has none, or has an earlier copy of
    the new side's (a marker file beside it holds the copy's time). A base whose case text
    differs (or older than the cache key's source-line rule, bench/state_cache.hpp) does
    not take it and makes its own over it; that one (no marker matches it) is never
    replaced, so the base does not make it again at every run."""
    for path in glob.glob(os.path.join(new_cache, "fluidised_*.checkpoint.h5")):
        target = os.path.join(base_cache, os.path.basename(path))
        marker = target + ".copied"
        if os.path.isfile(target):
            copied = os.path.isfile(marker) and open(marker).read().strip() == repr(os.path.getmtime(target))
            if not copied or os.path.getmtime(target) == os.path.getmtime(path):
                continue  # the base's own bed, or already this copy
        shutil.copy2(path, target)
        with open(marker, "w") as m:
            m.write(repr(os.path.getmtime(target)))


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--base", required=True, help="the commit to compare against (e.g. HEAD~2, a tag)")
    ap.add_argument("--suite", action="append", choices=sorted(SUITES),
                    help="dem, gas or protocol (repeatable; default dem)")
    ap.add_argument("--filter", default="", help="Google Benchmark --benchmark_filter regex")
    ap.add_argument("--rounds", type=int, default=3, help="alternations of base and new (default 3)")
    ap.add_argument("--new", default=os.path.join(ROOT, "build", "release", "bench"),
                    help="the new binaries' directory (default build/release/bench)")
    args = ap.parse_args()
    if args.rounds < 1:
        sys.exit("bench/ab.py: --rounds must be >= 1")
    suites = args.suite or ["dem"]
    binaries = [SUITES[s] for s in suites]
    for b in binaries:
        if not os.access(os.path.join(args.new, b), os.X_OK):
            sys.exit(f"bench/ab.py: {os.path.join(args.new, b)} is missing: build the release preset first")
    sha, base_dir = build_base(args.base, binaries)
    results = os.path.join(ROOT, "build", "ab", sha + "-results")
    os.makedirs(results, exist_ok=True)
    # Each side keeps its own cache: a cached bed carries its case as resolved from the
    # binary's own source tree, so one shared cache would be settled again at every turn.
    cache = os.path.abspath(os.environ.get("WETBED_BENCH_CACHE", os.path.join(ROOT, "build", "bench_cache")))
    envs = {}
    for side, directory in (("base", os.path.join(cache, "ab-" + sha)), ("new", cache)):
        os.makedirs(directory, exist_ok=True)
        envs[side] = dict(os.environ, WETBED_BENCH_CACHE=directory)
    if "wetbed_gas_bench" in binaries:
        share_fluidised_beds(cache, os.path.join(cache, "ab-" + sha))
    if "wetbed_protocol_bench" in binaries:
        share_protocol_bed(os.path.join(args.new, "wetbed_protocol_bench"), cache,
                           os.path.join(cache, "ab-" + sha), envs["new"])

    # The benchmarks to run, one process each, so that base and new of one benchmark run
    # seconds apart rather than a whole suite apart.
    names = []
    for b in binaries:
        cmd = [os.path.join(args.new, b), "--benchmark_list_tests"]
        if args.filter:
            cmd.append(f"--benchmark_filter={args.filter}")
        listed = subprocess.run(cmd, check=True, capture_output=True, text=True).stdout.split()
        names += [(b, n) for n in listed]
    if not names:
        sys.exit(f"bench/ab.py: no benchmark matches --filter {args.filter!r}")

    times = {"base": {}, "new": {}}
    rtts = {}  # each run's core round trip (bench/core_round_trip.hpp), both sides
    for r in range(args.rounds):
        # The order swaps each round (base first, then new first): a machine that speeds up
        # or slows down over the run then favours neither side.
        sides = (("base", base_dir), ("new", args.new))
        for q, (b, name) in enumerate(names):
            for side, directory in (sides if r % 2 == 0 else sides[::-1]):
                out = os.path.join(results, f"{side}.{b}.{q + 1}.{r + 1}.json")
                print(f"round {r + 1}/{args.rounds}: {side} {name}", flush=True)
                exact = "^" + re.escape(name) + "$"
                for got, (t, rtt) in run(os.path.join(directory, b), exact, out, envs[side]).items():
                    times[side].setdefault(got, []).append(t)
                    if rtt is not None:
                        rtts.setdefault(got, []).append(rtt)

    print(f"\nbase {sha} against new ({args.new}); medians of {args.rounds} rounds, us;"
          " per round: the median and range of each round's new/base; on 2 threads the range of the"
          " runs' core round trip (ns): a 2-thread ratio compares like with like only within one"
          " phase of the machine (docs/performance.md)")
    print(f"{'benchmark':60s} {'base':>11s} {'new':>11s} {'new/base':>8s} {'per round':>17s}  rounds agree"
          "  core rtt")
    for name in times["new"]:
        a, b = times["base"].get(name), times["new"][name]
        if not a:
            print(f"{name:60s} {'':>11s} {statistics.median(b):11.1f}   (only new)")
            continue
        ratio = statistics.median(b) / statistics.median(a)
        pairs = list(zip(a, b))
        per_round = [n / o for o, n in pairs]
        spread = f"{statistics.median(per_round):.3f} {min(per_round):.2f}-{max(per_round):.2f}"
        faster = sum(n < o for o, n in pairs)
        agree = "yes" if faster in (0, len(pairs)) else f"{faster}/{len(pairs)} faster"
        rtt = f"  {min(rtts[name]):.0f}-{max(rtts[name]):.0f}" if name in rtts else ""
        print(f"{name:60s} {statistics.median(a):11.1f} {statistics.median(b):11.1f} {ratio:8.3f}"
              f" {spread:>17s}  {agree:12s}{rtt}")


if __name__ == "__main__":
    main()
