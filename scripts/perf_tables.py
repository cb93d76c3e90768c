#!/usr/bin/env python3
"""Tables for docs/performance.md from Google Benchmark JSON files (medians of the
repetitions): particle-steps/s per benchmark and the 2-thread / 1-thread ratios.

    /usr/bin/python3 scripts/perf_tables.py bench/baseline/*.json
"""
import json
import re
import sys


def medians(path):
    with open(path) as f:
        data = json.load(f)
    out = {}
    for b in data["benchmarks"]:
        if b.get("aggregate_name") not in (None, "median"):
            continue
        name = b.get("run_name", b["name"])
        if b.get("aggregate_name") is None and name in out:
            continue
        out[name] = b
    return out, data.get("context", {})


def main():
    for path in sys.argv[1:]:
        rows, ctx = medians(path)
        print(f"\n### {path} ({ctx.get('date', '?')}, {ctx.get('num_cpus', '?')} cpus, "
              f"library build {ctx.get('library_build_type', '?')})\n")
        print("| benchmark | median time | particle-steps/s | other |")
        print("|---|---|---|---|")
        for name, b in rows.items():
            rate = b.get("particle_steps_per_s")
            other = ", ".join(f"{k} {b[k]:.4g}" for k in ("bytes_per_particle", "ns_per_particle_step", "bridges",
                                                          "contacts", "core_rtt_ns")
                              if k in b)
            print(f"| {name} | {b['real_time']:.4g} {b.get('time_unit', '')} | "
                  f"{'' if rate is None else f'{rate:.3g}'} | {other} |")
        # Scaling: pair up threads:1 and threads:2 of the same benchmark.
        pairs = {}
        for name, b in rows.items():
            m = re.search(r"threads:(\d+)", name)
            if m and "particle_steps_per_s" in b:
                pairs.setdefault(re.sub(r"threads:\d+", "threads:N", name), {})[m.group(1)] = b["particle_steps_per_s"]
        lines = [(k, v["2"] / v["1"]) for k, v in pairs.items() if "1" in v and "2" in v]
        if lines:
            print("\n| benchmark | 2 threads / 1 thread |")
            print("|---|---|")
            for k, r in lines:
                print(f"| {k} | {r:.2f} |")


if __name__ == "__main__":
    main()
