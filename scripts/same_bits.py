#!/usr/bin/env python3
"""Whether two wetbed binaries give the same bytes, on 1 and 2 threads: the check of a
refactor that must not change a result (every dataset of the run files compared bit for
bit; timings, build names and paths aside).

    scripts/same_bits.py OLD_WETBED NEW_WETBED [--settled runs/settle/settle.h5] [--keep DIR]
                         [--only CASE ...]

Cases: the smoke case (wet, gas, 50 ms), the Müller bed settling (dry, 9240 particles),
the same bed on a vibrating floor, and, given the settled bed, the wet coupled bed at
V* = 1e-4 with explicit and with implicit lubrication. Every case also compares 1 thread
with 2. Prints one line per comparison (a float dataset that differs, by how much: its
largest difference over its largest value); exits 1 on any difference.
Needs Debian's python3 (h5py, numpy): /usr/bin/python3 scripts/same_bits.py ...
"""
import argparse
import os
import subprocess
import sys
import tempfile

import h5py
import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def cases(settled):
    muller = os.path.join(ROOT, "cases", "muller")
    out = [
        ("smoke", os.path.join(ROOT, "cases", "smoke", "small_wet_bed.toml"), ["run.duration=0.05"]),
        ("settle", os.path.join(muller, "settle.toml"), ["run.duration=0.02"]),
        ("vibrated", os.path.join(muller, "settle.toml"),
         ["run.duration=0.02", "walls.vibration_amplitude=2e-4", "walls.vibration_period=0.01"]),
    ]
    if settled:
        wet = ["run.duration=0.02", "output.snapshot_interval=0.01", f'packing.file="{settled}"']
        out.append(("wet_coupled", os.path.join(muller, "wet_1e-4.toml"), wet))
        out.append(("wet_implicit", os.path.join(muller, "wet_1e-4.toml"),
                    wet + ['liquid.lubrication="implicit"']))
    return out


def run(binary, case, sets, threads, out):
    cmd = [binary, "run", case, "--out", out, "--quiet", "--threads", str(threads)]
    for s in sets:
        cmd += ["--set", s]
    p = subprocess.run(cmd, capture_output=True, text=True)
    if p.returncode != 0:
        sys.exit(f"same_bits: {' '.join(cmd)} failed ({p.returncode}):\n{p.stderr}")
    return os.path.join(out, os.path.splitext(os.path.basename(case))[0] + ".h5")


def datasets(path):
    found = {}

    def visit(name, obj):
        if isinstance(obj, h5py.Dataset):
            found[name] = obj[()]
    with h5py.File(path, "r") as f:
        f.visititems(visit)
    return found


def differences(a, b):
    da, db = datasets(a), datasets(b)
    problems = [f"only in one file: {n}" for n in sorted(set(da) ^ set(db))]
    for n in sorted(set(da) & set(db)):
        x, y = np.asarray(da[n]), np.asarray(db[n])
        if x.shape != y.shape or x.dtype != y.dtype or x.tobytes() != y.tobytes():
            size = ""
            if x.shape == y.shape and np.issubdtype(x.dtype, np.floating) and x.size:
                scale = np.nanmax(np.abs(x))
                size = f" by {np.nanmax(np.abs(x - y)) / scale if scale else np.nanmax(np.abs(y)):.1e}" \
                       " of its largest value"
            problems.append(f"{n} differs{size}")
    return problems, len(da)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("old")
    ap.add_argument("new")
    ap.add_argument("--settled", default=os.path.join(ROOT, "runs", "settle", "settle.h5"))
    ap.add_argument("--keep", help="write the runs here instead of a temporary folder")
    ap.add_argument("--only", nargs="+", metavar="CASE", help="these cases only (smoke, settle, "
                    "vibrated, wet_coupled, wet_implicit)")
    a = ap.parse_args()
    settled = os.path.abspath(a.settled) if os.path.exists(a.settled) else None
    if not settled:
        print(f"same_bits: no settled bed at {a.settled}: the wet coupled cases are left out")
    bad = 0
    with tempfile.TemporaryDirectory() as tmp:
        top = a.keep or tmp
        for name, case, sets in cases(settled):
            if a.only and name not in a.only:
                continue
            files = {}
            for side, binary in (("old", a.old), ("new", a.new)):
                for threads in (1, 2):
                    files[side, threads] = run(os.path.abspath(binary), case, sets, threads,
                                               os.path.join(top, f"{name}_{side}_{threads}"))
            for what, x, y in (("old vs new, 1 thread", ("old", 1), ("new", 1)),
                               ("old vs new, 2 threads", ("old", 2), ("new", 2)),
                               ("new, 1 vs 2 threads", ("new", 1), ("new", 2))):
                problems, n = differences(files[x], files[y])
                bad += bool(problems)
                print(f"{name:13s} {what:22s} " +
                      (f"same ({n} datasets)" if not problems else "; ".join(problems[:5])))
    sys.exit(1 if bad else 0)


if __name__ == "__main__":
    main()
