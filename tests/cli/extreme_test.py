#!/usr/bin/env python3
"""The stiff-and-extreme suite: every case of cases/extreme/ either runs
stable (no NaN, energy bounded, no particle lost) or is refused up front with a message
that says why. Short runs: the cases are small columns of 300 particles.

Run by ctest as:  python3 tests/cli/extreme_test.py --wetbed build/<preset>/wetbed
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile
import tomllib
import unittest

import h5py
import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
CASES = os.path.join(ROOT, "cases", "extreme")
WETBED = None


def run(args):
    return subprocess.run([WETBED] + args, capture_output=True, text=True, timeout=600)


class Extreme(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory()

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def run_case(self, name, *extra, threads="2"):
        out = os.path.join(self.tmp.name, f"{name}-{threads}-{len(extra)}")
        proc = run(["run", os.path.join(CASES, name + ".toml"), "--out", out, "--threads", threads,
                    *extra])
        return proc, os.path.join(out, name + ".h5"), os.path.join(out, name + ".summary.json")

    def assert_stable(self, h5, energy_bound):
        """Finite state, every particle inside the box at every snapshot, kinetic energy
        below `energy_bound` (J) throughout."""
        with h5py.File(h5, "r") as f:
            text = f["case"].attrs["toml"]
            text = text.decode() if isinstance(text, bytes) else str(text)
            box = np.array(tomllib.loads(text)["box"]["size"])
            pos = f["snapshots/position"][:]
            r = f["particles/radius"][:]
            self.assertTrue(np.all(np.isfinite(pos)))
            self.assertTrue(np.all(np.isfinite(f["snapshots/velocity"][:])))
            self.assertTrue(np.all(pos >= r[None, :, None] * 0.9), "a particle left through a wall")
            self.assertTrue(np.all(pos <= box - r[None, :, None] * 0.9), "a particle left through a wall")
            ke = f["timeseries/kinetic_energy"][:] + f["timeseries/rotational_energy"][:]
            self.assertTrue(np.all(np.isfinite(ke)))
            self.assertLess(ke.max(), energy_bound)
            return pos, r

    def fall_energy(self, h5):
        # The most kinetic energy a bed without gas can hold: the potential energy of its
        # start above a floor contact (its centres at one radius).
        with h5py.File(h5, "r") as f:
            z = f["snapshots/position"][0][:, 2]
            r = f["particles/radius"][:]
        m = 1000.0 * 4.0 / 3.0 * np.pi * r ** 3
        return float((m * 9.81 * (z - r)).sum())

    def test_stiff_contacts(self):
        proc, h5, js = self.run_case("stiff")
        self.assertEqual(proc.returncode, 0, proc.stderr)
        # dt = t_c/20 of k_n = 80 000 N/m: 10 x shorter than the paper's 3.7355e-6 s.
        self.assertIn("dt = 3.73552e-07 s = t_c/20", proc.stderr)
        self.assert_stable(h5, self.fall_energy(h5))

    def test_viscous_liquid(self):
        # liquid.lubrication = "auto": the explicit force would bound the step at 1.3e-6 s,
        # so the lubrication is implicit and the step is the contact's t_c/20.
        proc, h5, js = self.run_case("viscous")
        self.assertEqual(proc.returncode, 0, proc.stderr)
        self.assertIn("lubrication implicit", proc.stderr)
        self.assertIn("dt = 3.73552e-06 s = t_c/20", proc.stderr)
        self.assert_stable(h5, self.fall_energy(h5))
        with open(js) as f:
            implicit = json.load(f)
        self.assertGreater(implicit["viscous_energy_dissipated"], 0.0)
        # Explicit lubrication: the automatic step follows it (10 x shorter) ...
        ex, h5x, jsx = self.run_case("viscous", "--set", "liquid.lubrication=explicit")
        self.assertEqual(ex.returncode, 0, ex.stderr)
        self.assertIn("lubrication, 10 m_eff/c_n at H_min", ex.stderr)
        self.assert_stable(h5x, self.fall_energy(h5x))
        with open(jsx) as f:
            explicit = json.load(f)
        # ... and the two agree on the state of the bed after 20 ms of falling: kinetic
        # energy within 5 % (the splitting's first-order error, and a chaotic bed).
        self.assertAlmostEqual(implicit["kinetic_energy"] / explicit["kinetic_energy"], 1.0, delta=0.05)
        # The contact's step with explicit lubrication would be unstable: refused.
        bad, _, _ = self.run_case("viscous", "--set", "liquid.lubrication=explicit", "--set", "run.dt=3.7e-6")
        self.assertEqual(bad.returncode, 2)
        self.assertIn("run.dt", bad.stderr)
        self.assertIn("stability bound", bad.stderr)
        self.assertIn("lubrication", bad.stderr)

    def test_large_bridges_fluidised(self):
        proc, h5, js = self.run_case("big_bridges")
        self.assertEqual(proc.returncode, 0, proc.stderr)
        # With gas the inflow feeds energy in; bounded by the bed moving at 10 x U.
        m = 300 * 1000.0 * np.pi / 6 * 1.2e-3 ** 3
        self.assert_stable(h5, 0.5 * m * 9.0 ** 2)
        with open(js) as f:
            s = json.load(f)
        self.assertGreater(s["bridges"], 300)
        self.assertEqual(s["void_fraction_clamps"], 0)

    def test_violent_bed(self):
        proc, h5, js = self.run_case("violent")
        self.assertEqual(proc.returncode, 0, proc.stderr)
        m = 300 * 1000.0 * np.pi / 6 * 1.2e-3 ** 3
        self.assert_stable(h5, 0.5 * m * 30.0 ** 2)
        with open(js) as f:
            s = json.load(f)
        self.assertLess(s["mass_residual"], 1e-12)
        self.assertLess(s["drag_imbalance"], 1e-12)

    def test_packed_wet_bed_carries_its_weight(self):
        proc, h5, js = self.run_case("packed_wet")
        self.assertEqual(proc.returncode, 0, proc.stderr)
        self.assert_stable(h5, self.fall_energy(h5))
        with open(js) as f:
            s = json.load(f)
        # At rest the walls carry the weight less the gas's buoyancy (rho_g / rho_p =
        # 1.205 / 1000 of it). After the fall the packing rings about rest (the
        # instantaneous support swings by +-5 % of the weight), and the ringing's slow part
        # decays over ~0.1 s: the mean over 0.08-0.10 s reads 0.983-1.007 of the weight by
        # packing seed and by the rounding of the build, over 0.16-0.20 s 0.998-0.9995
        # (packing seeds 1-5, two builds whose pressure solves differ by round-off). Hence
        # the mean over the last 40 ms, within 0.5 % of the expected value.
        with h5py.File(h5, "r") as f:
            t = f["timeseries/time"][:]
            support = f["timeseries/wall_support"][:]
            kinetic = f["timeseries/kinetic_energy"][:]
        at_rest = t >= 0.16
        self.assertAlmostEqual(support[at_rest].mean() / s["weight"], 1.0 - 1.205 / 1000.0, delta=0.005)
        # At rest: the mean kinetic energy over the same 40 ms below 2e-4 of the energy the
        # bed fell with (the fall's peak is 0.30 of it; at rest it reads 1.4e-9 of it).
        self.assertLess(kinetic[at_rest].mean(), 2e-4 * self.fall_energy(h5))

    def test_particle_in_a_corner_with_three_wall_bridges(self):
        proc, h5, js = self.run_case("corner")
        self.assertEqual(proc.returncode, 0, proc.stderr)
        pos, r = self.assert_stable(h5, 1e-9)
        with open(js) as f:
            s = json.load(f)
        self.assertEqual(s["wall_bridges"], 3)
        # Drawn into the corner: it rests at the walls (overlap below 1 % of the radius).
        self.assertTrue(np.all(np.abs(pos[-1][0] - r[0]) < 0.01 * r[0]), pos[-1][0])
        self.assertAlmostEqual(s["wall_support"] / s["weight"], 1.0, delta=1e-6)

    def test_initial_overlap_refused(self):
        proc, _, _ = self.run_case("overlap")
        self.assertEqual(proc.returncode, 2)
        self.assertIn("packing.lattice_spacing", proc.stderr)
        self.assertIn("overlapping", proc.stderr)

    def test_one_and_two_threads_same_bytes(self):
        one, h1, _ = self.run_case("big_bridges", threads="1")
        two, h2, _ = self.run_case("big_bridges", "--set", "run.duration=0.05", threads="2")
        self.assertEqual(one.returncode, 0, one.stderr)
        self.assertEqual(two.returncode, 0, two.stderr)
        with h5py.File(h1, "r") as a, h5py.File(h2, "r") as b:
            self.assertTrue(np.array_equal(a["snapshots/position"][-1], b["snapshots/position"][-1]))
            self.assertTrue(np.array_equal(a["snapshots/velocity"][-1], b["snapshots/velocity"][-1]))


if __name__ == "__main__":
    ap = argparse.ArgumentParser()
    ap.add_argument("--wetbed", required=True)
    args, rest = ap.parse_known_args()
    WETBED = os.path.abspath(args.wetbed)
    unittest.main(argv=[sys.argv[0]] + rest, verbosity=2)
