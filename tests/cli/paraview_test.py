#!/usr/bin/env python3
"""ParaView opens every output: ParaView's own XDMF reader (pvpython, Debian's
python3-paraview) reads a short wet gas run's .xdmf and .gas.xdmf at every time, and what
it sees (counts, bounds, arrays and their ranges) is what the .h5 holds.

Run by ctest as:  python3 tests/cli/paraview_test.py --wetbed build/<preset>/wetbed
Skipped (exit 77) when pvpython is absent: scripts/deps.sh --viz installs it.
"""
import argparse
import json
import os
import shutil
import subprocess
import sys
import tempfile
import unittest

import h5py
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from cli_test import SMALL_WET_BED  # noqa: E402

WETBED = None
PVPYTHON = shutil.which("pvpython")
PROBE = os.path.join(os.path.dirname(os.path.abspath(__file__)), "pv_probe.py")


def probe(path):
    p = subprocess.run([PVPYTHON, "--force-offscreen-rendering", PROBE, path], capture_output=True, text=True,
                       timeout=300)
    if p.returncode != 0:
        raise AssertionError(f"pvpython failed on {path}: {p.stderr[-2000:]}")
    return json.loads(p.stdout.strip().splitlines()[-1])


def ranges(a):
    """Per component [min, max] of an array of rows (n) or (n, c)."""
    a = np.asarray(a, dtype=float)
    a = a.reshape(len(a), -1) if a.ndim > 1 else a.reshape(-1, 1)
    return [[float(a[:, c].min()), float(a[:, c].max())] for c in range(a.shape[1])]


class ParaView(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory()
        case = os.path.join(cls.tmp.name, "bed.toml")
        with open(case, "w") as f:
            f.write(SMALL_WET_BED)
        cls.out = os.path.join(cls.tmp.name, "out")
        p = subprocess.run([WETBED, "run", case, "--out", cls.out, "--quiet", "--set", "run.duration=0.02",
                            "--set", "output.snapshot_interval=0.005", "--set", "analysis.average=[0.01,0.02]"],
                           capture_output=True, text=True, timeout=600)
        assert p.returncode == 0, p.stderr
        cls.h5 = h5py.File(os.path.join(cls.out, "bed.h5"), "r")

    @classmethod
    def tearDownClass(cls):
        cls.h5.close()
        cls.tmp.cleanup()

    def assert_ranges(self, seen, expected, what):
        self.assertEqual(len(seen), len(expected), what)
        for (a0, a1), (b0, b1) in zip(seen, expected):
            scale = max(1e-300, abs(b0), abs(b1))
            self.assertLessEqual(abs(a0 - b0), 1e-12 * scale, what)
            self.assertLessEqual(abs(a1 - b1), 1e-12 * scale, what)

    def test_particles_at_every_time(self):
        # WETBED_TEST_XDMF: another file to check against this run's .h5 (e.g. one with an
        # attribute renamed by hand, which must fail).
        frames = probe(os.environ.get("WETBED_TEST_XDMF", os.path.join(self.out, "bed.xdmf")))
        snap = self.h5["snapshots"]
        times = snap["time"][:]
        self.assertEqual(len(frames), len(times))
        self.assertEqual(len(frames), 5)  # t = 0, 5, 10, 15, 20 ms
        n = self.h5["particles/id"].shape[0]
        static = {"id": self.h5["particles/id"][:], "radius": self.h5["particles/radius"][:],
                  "tag": self.h5["particles/tag"][:]}
        for f, frame in enumerate(frames):
            self.assertAlmostEqual(frame["time"], times[f], delta=1e-12)
            self.assertEqual(frame["points"], n)
            self.assertEqual(sorted(frame["point"]),
                             sorted(["velocity", "angular_velocity", "id", "radius", "tag", "bridges"]))
            pos = snap["position"][f]
            box = [v for c in range(3) for v in (pos[:, c].min(), pos[:, c].max())]
            for a, b in zip(frame["bounds"], box):
                self.assertAlmostEqual(a, b, delta=1e-12)
            self.assert_ranges(frame["point"]["velocity"], ranges(snap["velocity"][f]), f"velocity at {f}")
            self.assert_ranges(frame["point"]["angular_velocity"], ranges(snap["angular_velocity"][f]),
                               f"angular_velocity at {f}")
            self.assert_ranges(frame["point"]["bridges"], ranges(snap["bridge_count"][f]), f"bridges at {f}")
            for name, v in static.items():
                self.assert_ranges(frame["point"][name], ranges(v), f"{name} at {f}")
        # The bed moved: the last frame is not the first.
        self.assertNotEqual(frames[0]["point"]["velocity"], frames[-1]["point"]["velocity"])

    def test_gas_fields_at_every_time(self):
        frames = probe(os.path.join(self.out, "bed.gas.xdmf"))
        gas = self.h5["snapshots/gas"]
        nz, ny, nx = gas["pressure"].shape[1:]
        self.assertEqual(len(frames), self.h5["snapshots/time"].shape[0])
        for f, frame in enumerate(frames):
            self.assertEqual(frame["cells"], nx * ny * nz)
            self.assertEqual(sorted(frame["cell"]), ["pressure", "velocity", "void_fraction"])
            for name in ("void_fraction", "pressure", "velocity"):
                self.assert_ranges(frame["cell"][name], ranges(gas[name][f].reshape(nx * ny * nz, -1)),
                                   f"{name} at {f}")
        self.assertGreater(frames[-1]["cell"]["pressure"][0][1], 0.0)  # the bed carries a pressure drop


if __name__ == "__main__":
    ap = argparse.ArgumentParser()
    ap.add_argument("--wetbed", required=True)
    args, rest = ap.parse_known_args()
    WETBED = os.path.abspath(args.wetbed)
    if PVPYTHON is None:
        print("SKIP: pvpython not found (scripts/deps.sh --viz installs Debian's python3-paraview)")
        sys.exit(77)
    unittest.main(argv=[sys.argv[0]] + rest, verbosity=2)
