#!/usr/bin/env python3
"""`mpirun -np 2 wetbed sweep`: a four-run sweep spread over two MPI ranks runs
every case once and gives the same bytes, run by run, as the plain threaded sweep.

Run by ctest as:  python3 tests/cli/mpi_test.py --wetbed build/<preset>/wetbed --mpirun mpirun
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile
import unittest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from restart_test import BED, datasets  # noqa: E402  the same small wet bed

WETBED = None
MPIRUN = None
VALUES = ["0.0", "1e-05", "0.0001", "0.001"]


class MpiSweep(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory()
        d = cls.tmp.name
        with open(os.path.join(d, "bed.toml"), "w") as f:
            f.write(BED.replace("duration = 0.1", "duration = 0.03"))
        for out in ["serial", "mpi"]:
            with open(os.path.join(d, out + ".sweep.toml"), "w") as f:
                f.write('[sweep]\ncase = "bed.toml"\nkey = "liquid.relative_volume"\n'
                        f'values = [{", ".join(VALUES)}]\nout = "{out}"\n')
        cls.serial = subprocess.run([WETBED, "sweep", os.path.join(d, "serial.sweep.toml"), "--jobs", "2"],
                                    capture_output=True, text=True, timeout=600)
        cls.mpi = subprocess.run([MPIRUN, "-np", "2", "--allow-run-as-root", "--oversubscribe",
                                  WETBED, "sweep", os.path.join(d, "mpi.sweep.toml")],
                                 capture_output=True, text=True, timeout=600)

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def test_every_case_once_on_the_ranks(self):
        self.assertEqual(self.serial.returncode, 0, self.serial.stderr)
        self.assertEqual(self.mpi.returncode, 0, self.mpi.stderr + self.mpi.stdout)
        self.assertIn("on 2 MPI ranks", self.mpi.stdout)
        with open(os.path.join(self.tmp.name, "mpi", "sweep.json")) as f:
            runs = json.load(f)["runs"]
        self.assertEqual([r["name"] for r in runs], [f"bed-relative_volume-{v}" for v in VALUES])
        self.assertEqual([r["status"] for r in runs], ["completed"] * 4)
        self.assertTrue(all(r["rank"] in (0, 1) for r in runs))
        # Each run was done exactly once: one "completed" line per run in rank 0's log.
        for v in VALUES:
            self.assertEqual(self.mpi.stdout.count(f"[sweep] bed-relative_volume-{v} completed"), 1)

    def test_results_identical_to_the_plain_sweep(self):
        self.assertEqual(self.mpi.returncode, 0, self.mpi.stderr)
        for v in VALUES:
            name = f"bed-relative_volume-{v}"
            a, a_attrs = datasets(os.path.join(self.tmp.name, "serial", name, name + ".h5"))
            b, b_attrs = datasets(os.path.join(self.tmp.name, "mpi", name, name + ".h5"))
            self.assertEqual(sorted(a), sorted(b), name)
            for path in a:
                self.assertEqual(a[path].tobytes(), b[path].tobytes(), f"{name}: {path}")
            self.assertEqual(sorted(a_attrs), sorted(b_attrs))


if __name__ == "__main__":
    ap = argparse.ArgumentParser()
    ap.add_argument("--wetbed", required=True)
    ap.add_argument("--mpirun", required=True)
    args, rest = ap.parse_known_args()
    WETBED = os.path.abspath(args.wetbed)
    MPIRUN = args.mpirun
    unittest.main(argv=[sys.argv[0]] + rest, verbosity=2)
