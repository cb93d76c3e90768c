#!/usr/bin/env python3
"""The reference protocol in LIGGGHTS 3.8, beside wetbed's, on this machine.

    bench/peers/liggghts.py                                  # LIGGGHTS alone, 3 rounds
    bench/peers/liggghts.py --wetbed build/release/bench/wetbed_protocol_bench --rounds 5
    bench/peers/liggghts.py --liggghts build/peers/lmp_native --wetbed build/release/bench/wetbed_protocol_bench

The last against LIGGGHTS built as wetbed is (-O3 -march=native, the protocol's contact
models only: scripts/build_liggghts.sh, or scripts/deps.sh --peers-optimised); Debian's
package is a generic -O2 build.

The targets are ratios to LIGGGHTS on the same machine, and figures taken on another
machine or day say little about them. This script runs the same protocol in
LIGGGHTS (Debian's package: apt-get install --no-install-recommends liggghts) with the
input files beside it (bench/peers/liggghts/*.in), so that the ratio is measured here and
now. With --wetbed, every round runs each segment in both engines back to back (the order
swapping each round, as bench/ab.py does), so that the machine's slow phases hit both,
and the table gives the medians and the median and range of the rounds' own ratios.

LIGGGHTS' side: linear springs (model hooke/stiffness, tangential history), absolute
dashpots from e = 0.97 with m_eff = m/2 between spheres and m at a wall (material.in), the
box as primitive planes, 1 or 2 MPI ranks (the box cut along x: the bed fills the lowest
third of the box, so a cut along z would leave one rank idle), one settled bed for both
rank counts (settled once with 2 ranks and cached as a restart file). The vibrated floor
is a two-triangle mesh moved by LIGGGHTS' wiggle, z = A sin(2 pi t/T); wetbed's floor
follows A (1 - cos(2 pi t/T)): the same amplitude and period, a quarter period apart,
after 20000 warm-up steps in both. packed_wet: LIGGGHTS' liquid bridges (cohesion
easo/capillary/viscous) at 1 % surface liquid, bridges of 1e-3 of a particle's volume as
wetbed's V* = 1e-3, without wall bridges (LIGGGHTS has none). Particle-steps per second = 9240 x steps / LIGGGHTS'
"Loop time" (the timed run alone, not start-up or restart reading).

--settle and --steps shorten the runs for the test suite's smoke run (not a measurement).
"""
import argparse
import json
import os
import re
import shutil
import statistics
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
INPUTS = os.path.join(HERE, "liggghts")
PARTICLES = 9240
SEGMENTS = ("packed", "kick", "vib", "packed_wet")
LOOP = re.compile(r"Loop time of ([0-9.eE+-]+) on (\d+) procs for (\d+) steps with (\d+) atoms")


def fail(msg):
    sys.exit(f"liggghts.py: {msg}")


def mpirun(ranks):
    cmd = ["mpirun", "-np", str(ranks), "--bind-to", "core"]
    if hasattr(os, "geteuid") and os.geteuid() == 0:
        cmd.append("--allow-run-as-root")
    return cmd


def liggghts(exe, ranks, script, variables, log):
    """Run one LIGGGHTS input; the seconds of its last timed loop."""
    # Not "-screen none": LIGGGHTS 3.8's mesh walls then crash (signal 11) writing to it.
    cmd = mpirun(ranks) + [exe, "-in", os.path.join(INPUTS, script), "-log", log, "-echo", "none"]
    for k, v in {"dir": INPUTS, "px": ranks, **variables}.items():
        cmd += ["-var", k, str(v)]
    env = dict(os.environ, OMP_NUM_THREADS="1")
    r = subprocess.run(cmd, env=env, capture_output=True, text=True, errors="replace")
    text = open(log, errors="replace").read() if os.path.exists(log) else ""
    if r.returncode != 0 or "ERROR" in text:
        lines = [l for l in (text + r.stdout + r.stderr).splitlines() if "ERROR" in l]
        fail(f"LIGGGHTS failed on {script} ({' '.join(cmd)}): " + ("; ".join(lines[:3]) or f"exit {r.returncode}"))
    loops = LOOP.findall(text)
    if not loops:
        fail(f"no 'Loop time' line in {log}")
    seconds, procs, steps, atoms = loops[-1]
    if int(atoms) != PARTICLES or int(procs) != ranks:
        fail(f"{log}: {atoms} atoms on {procs} procs; expected {PARTICLES} on {ranks}")
    return float(seconds), int(steps)


def settled_bed(exe, cache, settle, skin):
    """The settled bed, settled once (2 ranks) and cached: a restart file (with the contact
    history) and a data file (without it, for packed_wet's pair style)."""
    os.makedirs(cache, exist_ok=True)
    restart = os.path.join(cache, f"liggghts_settled_{settle}.restart")
    data = os.path.join(cache, f"liggghts_settled_{settle}.data")
    if not (os.path.exists(restart) and os.path.exists(data)):
        print(f"settling the protocol bed in LIGGGHTS, {settle} steps (once; cached in {restart})...",
              file=sys.stderr, flush=True)
        liggghts(exe, 2, "settle.in", {"skin": skin, "settle": settle, "restart": restart + ".partial",
                                       "data": data + ".partial"},
                 os.path.join(cache, "liggghts_settle.log"))
        os.replace(data + ".partial", data)
        os.replace(restart + ".partial", restart)
    return restart, data


def wetbed_rate(binary, segment, threads, workdir, cache):
    """particle_steps_per_s of wetbed's BM_Protocol/<segment>/threads:<threads>, its settled
    bed kept in `cache` (not in the working directory), and the run's core_rtt_ns (None on
    1 thread): the machine's phase (bench/core_round_trip.hpp), which the 2-rank LIGGGHTS
    run beside it shares."""
    out = os.path.join(workdir, "wetbed.json")
    filt = f"^BM_Protocol/{segment}/threads:{threads}/"
    r = subprocess.run([binary, f"--benchmark_filter={filt}", "--benchmark_format=json",
                        f"--benchmark_out={out}", "--benchmark_out_format=json"],
                       capture_output=True, text=True, env={**os.environ, "WETBED_BENCH_CACHE": cache})
    if r.returncode != 0:
        fail(f"{binary} failed: {r.stderr.strip()[-500:]}")
    runs = [b for b in json.load(open(out))["benchmarks"] if b.get("run_type") == "iteration"]
    if len(runs) != 1:
        fail(f"{binary}: {len(runs)} runs match {filt}")
    return runs[0]["particle_steps_per_s"], runs[0].get("core_rtt_ns")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--liggghts", default="liggghts", help="the LIGGGHTS executable (default: on PATH)")
    ap.add_argument("--wetbed", help="wetbed_protocol_bench, run beside LIGGGHTS in every round")
    ap.add_argument("--segments", default=",".join(SEGMENTS), help="comma-separated (default: all)")
    ap.add_argument("--ranks", default="1,2", help="MPI ranks / wetbed threads (default: 1,2)")
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--skin", type=float, default=0.12e-3, help="LIGGGHTS' neighbour skin (m; wetbed's default)")
    ap.add_argument("--settle", type=int, help="settling steps (default 60000, wetbed's)")
    ap.add_argument("--steps", type=int, help="steps per segment (default 20000, wetbed's)")
    ap.add_argument("--cache", default=os.environ.get("WETBED_BENCH_CACHE", os.path.join(ROOT, "build", "bench_cache")))
    ap.add_argument("--json", help="write every measured rate here")
    a = ap.parse_args()

    exe = shutil.which(a.liggghts)
    if not exe:
        fail(f"'{a.liggghts}' not found; install it with: apt-get install --no-install-recommends liggghts")
    if not shutil.which("mpirun"):
        fail("mpirun not found (Debian's openmpi-bin)")
    segments = a.segments.split(",")
    for s in segments:
        if s not in SEGMENTS:
            fail(f"--segments: unknown segment '{s}' (one of {', '.join(SEGMENTS)})")
    try:
        ranks = [int(r) for r in a.ranks.split(",")]
    except ValueError:
        fail(f"--ranks: '{a.ranks}' is not a comma-separated list of integers")
    # wetbed's protocol bench has its lengths built in (shortened by WETBED_BENCH_SETTLE_TIME).
    short = os.environ.get("WETBED_BENCH_SETTLE_TIME") is not None
    settle, steps = (600, 200) if short else (60000, 20000)
    if a.wetbed and (a.settle not in (None, settle) or a.steps not in (None, steps)):
        fail(f"--settle/--steps: with --wetbed they are wetbed's, {settle} and {steps}")
    a.settle = a.settle or settle
    a.steps = a.steps or steps
    if a.rounds < 1 or a.steps < 1 or a.settle < 1 or any(r < 1 for r in ranks):
        fail("--rounds, --steps, --settle and --ranks must be positive")
    if a.wetbed and not os.access(a.wetbed, os.X_OK):
        fail(f"--wetbed: '{a.wetbed}' is not an executable")

    restart, data = settled_bed(exe, a.cache, a.settle, a.skin)
    rates = {}  # (engine, segment, ranks) -> [particle-steps/s per round]
    rtts = {}  # (segment, ranks) -> [wetbed's core round trip per round, ns]
    with tempfile.TemporaryDirectory() as work:
        for rnd in range(a.rounds):
            for seg in segments:
                for n in ranks:
                    def run_liggghts():
                        secs, steps = liggghts(exe, n, "segment.in",
                                               {"skin": a.skin, "steps": a.steps, "restart": restart, "data": data,
                                                "start": "data" if seg == "packed_wet" else "restart",
                                                "segment": seg},
                                               os.path.join(work, f"{seg}.log"))
                        rates.setdefault(("liggghts", seg, n), []).append(PARTICLES * steps / secs)

                    def run_wetbed():
                        rate, rtt = wetbed_rate(a.wetbed, seg, n, work, a.cache)
                        rates.setdefault(("wetbed", seg, n), []).append(rate)
                        if rtt is not None:
                            rtts.setdefault((seg, n), []).append(rtt)

                    order = [run_liggghts] + ([run_wetbed] if a.wetbed else [])
                    for f in (order if rnd % 2 == 0 else order[::-1]):
                        f()
                    done = ", ".join(f"{e} {v[-1]:.3g}" for (e, s, r), v in rates.items() if s == seg and r == n)
                    if (seg, n) in rtts:
                        done += f", core rtt {rtts[(seg, n)][-1]:.0f} ns"
                    print(f"round {rnd + 1}/{a.rounds} {seg} {n}: {done}", file=sys.stderr, flush=True)

    print(f"\nparticle-steps/s, medians of {a.rounds} rounds ({a.steps} steps per segment, LIGGGHTS skin {a.skin:g} m)")
    head = f"{'segment':10} {'ranks':>5} {'LIGGGHTS':>10}"
    if a.wetbed:
        head += f" {'wetbed':>10} {'wetbed/LIGGGHTS':>16} {'rounds: median [range]':>26} {'core rtt ns':>12}"
    print(head)
    for seg in segments:
        for n in ranks:
            lig = rates[("liggghts", seg, n)]
            line = f"{seg:10} {n:>5} {statistics.median(lig):10.3g}"
            if a.wetbed:
                wet = rates[("wetbed", seg, n)]
                own = [w / l for w, l in zip(wet, lig)]
                line += (f" {statistics.median(wet):10.3g} {statistics.median(wet) / statistics.median(lig):16.2f}"
                         f" {statistics.median(own):13.2f} [{min(own):.2f}, {max(own):.2f}]")
                if (seg, n) in rtts:
                    line += f" {min(rtts[(seg, n)]):7.0f}-{max(rtts[(seg, n)]):.0f}"
            print(line)
    if a.json:
        with open(a.json, "w") as f:
            json.dump([{"engine": e, "segment": s, "ranks": n, "particle_steps_per_s": v}
                       for (e, s, n), v in rates.items()], f, indent=1)


if __name__ == "__main__":
    main()
