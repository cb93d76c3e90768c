#!/usr/bin/env python3
"""Interrupted runs and their resumption.

A small wet bed with gas and analyses (500 particles, 0.1 s) is run three ways: straight
through; stopped by SIGTERM at a random record and resumed with `wetbed run --resume`; and
killed with SIGKILL after a periodic checkpoint and resumed from it. The resumed runs must
give the same bytes as the straight one in every dataset of the run file (time series,
snapshots, gas fields, analyses) and in the final state of the summary. The random stop is
seeded from the clock and printed, so a failure names the step to reproduce it.

Run by ctest as:  python3 tests/cli/restart_test.py --wetbed build/<preset>/wetbed
"""
import argparse
import json
import os
import random
import signal
import subprocess
import sys
import tempfile
import time
import unittest

import h5py
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from cli_test import SMALL_WET_BED  # noqa: E402

WETBED = None

# The CLI suite's small wet bed with gas and analyses, snapshots every 10 ms and a
# checkpoint every 20 ms.
BED = SMALL_WET_BED.replace("snapshot_interval = 0.05",
                            "snapshot_interval = 0.01\ncheckpoint_interval = 0.02")
assert "checkpoint_interval" in BED

# Written at the end of a run (status, wall time, rates, the step loop's time by part):
# not part of the trajectory.
RUN_ONLY = {"wall_seconds", "particle_steps_per_second", "threads", "threads_start", "status", "message"}
RUN_ONLY_PREFIXES = ("seconds_in_",)


def datasets(path):
    """Every dataset of a run file as a numpy array, by path."""
    out = {}
    with h5py.File(path, "r") as f:
        f.visititems(lambda name, obj: out.__setitem__(name, obj[()])
                     if isinstance(obj, h5py.Dataset) else None)
        attrs = {}
        for group in ["summary", "analysis"]:
            if group in f:
                for k, v in f[group].attrs.items():
                    if k not in RUN_ONLY and not k.startswith(RUN_ONLY_PREFIXES):
                        attrs[group + "@" + k] = v
    return out, attrs


def reseal(path):
    """A checkpoint edited on purpose, sealed again: its first 512 bytes hold
    "wetbed checkpoint digest <16 hex> bytes <n>\\n" and zeros, the 64-bit FNV-1a of every
    byte after them (io/checkpoint.hpp)."""
    with open(path, "rb") as f:
        data = f.read()
    h = 0xCBF29CE484222325
    for b in data[512:]:
        h = ((h ^ b) * 0x100000001B3) & 0xFFFFFFFFFFFFFFFF
    block = f"wetbed checkpoint digest {h:016x} bytes {len(data) - 512}\n".encode().ljust(512, b"\0")
    with open(path, "r+b") as f:
        f.write(block)


def records(path):
    try:
        with h5py.File(path, "r", swmr=True) as f:
            return f["timeseries/time"].shape[0]
    except (OSError, KeyError):
        return 0


class Restart(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory()
        cls.case = os.path.join(cls.tmp.name, "bed.toml")
        with open(cls.case, "w") as f:
            f.write(BED)
        cls.ref = os.path.join(cls.tmp.name, "ref")
        cls.proc = subprocess.run([WETBED, "run", cls.case, "--out", cls.ref, "--quiet", "--threads", "2"],
                                  capture_output=True, text=True, timeout=600)

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def assert_same_run(self, out, name="bed"):
        ref_data, ref_attrs = datasets(os.path.join(self.ref, "bed.h5"))
        data, attrs = datasets(os.path.join(out, name + ".h5"))
        self.assertEqual(sorted(ref_data), sorted(data))
        for path, a in ref_data.items():
            b = data[path]
            self.assertEqual(a.shape, b.shape, path)
            self.assertEqual(a.dtype, b.dtype, path)
            self.assertEqual(a.tobytes(), b.tobytes(), f"{path} differs from the straight run")
        self.assertEqual(sorted(ref_attrs), sorted(attrs))
        for k, v in ref_attrs.items():
            self.assertEqual(np.asarray(v).tobytes(), np.asarray(attrs[k]).tobytes(), k)
        with open(os.path.join(out, name + ".summary.json")) as f:
            self.assertEqual(json.load(f)["status"], "completed")
        # A finished run needs its checkpoint no more.
        self.assertFalse(os.path.exists(os.path.join(out, name + ".checkpoint.h5")))

    def start(self, out, threads):
        return subprocess.Popen([WETBED, "run", self.case, "--out", out, "--quiet", "--threads", str(threads)],
                                stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)

    def test_straight_run_completed(self):
        self.assertEqual(self.proc.returncode, 0, self.proc.stderr)
        with h5py.File(os.path.join(self.ref, "bed.h5"), "r") as f:
            self.assertEqual(f["timeseries/time"].shape[0], 101)  # t = 0, 1 ms, ..., 0.1 s

    def test_sigterm_at_a_random_record_then_resume(self):
        seed = int(time.time())
        stop = random.Random(seed).randint(5, 90)
        print(f"\n  SIGTERM after record {stop} (seed {seed})", file=sys.stderr)
        out = os.path.join(self.tmp.name, f"term{stop}")
        proc = self.start(out, 1)
        h5 = os.path.join(out, "bed.h5")
        deadline = time.time() + 300
        while proc.poll() is None and records(h5) < stop and time.time() < deadline:
            time.sleep(0.02)
        proc.send_signal(signal.SIGTERM)
        _, err = proc.communicate(timeout=120)
        if proc.returncode == 0:
            self.skipTest("the run ended before the signal (a very fast machine)")
        self.assertEqual(proc.returncode, 128 + signal.SIGTERM, err)
        self.assertIn("stopped by SIGTERM", err)
        self.assertIn("--resume", err)
        ckpt = os.path.join(out, "bed.checkpoint.h5")
        self.assertTrue(os.path.exists(ckpt))
        with open(os.path.join(out, "bed.summary.json")) as f:
            self.assertEqual(json.load(f)["status"], "interrupted")
        with h5py.File(h5, "r") as f:  # the interrupted file is complete and closed
            self.assertIn("analysis", f)
        # Resumed on another thread count: the bytes do not depend on it.
        res = subprocess.run([WETBED, "run", "--resume", ckpt, "--quiet", "--threads", "2"],
                             capture_output=True, text=True, timeout=600)
        self.assertEqual(res.returncode, 0, res.stderr)
        self.assert_same_run(out)

    def test_sigkill_then_resume_from_the_last_checkpoint(self):
        out = os.path.join(self.tmp.name, "kill")
        proc = self.start(out, 2)
        ckpt = os.path.join(out, "bed.checkpoint.h5")
        h5 = os.path.join(out, "bed.h5")
        deadline = time.time() + 300
        # Past the second checkpoint (t = 0.04 s): records beyond it are lost and redone.
        while proc.poll() is None and records(h5) < 50 and time.time() < deadline:
            time.sleep(0.02)
        proc.send_signal(signal.SIGKILL)
        proc.communicate()
        if proc.returncode == 0:
            self.skipTest("the run ended before the signal (a very fast machine)")
        self.assertTrue(os.path.exists(ckpt), "no checkpoint was written before the kill")
        self.assertFalse(os.path.exists(os.path.join(out, "bed.summary.json")))
        res = subprocess.run([WETBED, "run", "--resume", ckpt, "--quiet"],
                             capture_output=True, text=True, timeout=600)
        self.assertEqual(res.returncode, 0, res.stderr)
        self.assert_same_run(out)

    def test_interrupted_sweep_resumes_its_unfinished_runs(self):
        sweep = os.path.join(self.tmp.name, "s.sweep.toml")
        with open(sweep, "w") as f:
            f.write('[sweep]\ncase = "bed.toml"\nkey = "liquid.relative_volume"\n'
                    'values = [1e-4, 1e-3]\nout = "sweep"\n')
        first = "bed-relative_volume-0.0001"
        h5 = os.path.join(self.tmp.name, "sweep", first, first + ".h5")
        proc = subprocess.Popen([WETBED, "sweep", sweep, "--jobs", "1", "--threads", "1", "--quiet"],
                                stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
        deadline = time.time() + 300
        while proc.poll() is None and records(h5) < 30 and time.time() < deadline:
            time.sleep(0.02)
        proc.send_signal(signal.SIGTERM)
        _, err = proc.communicate(timeout=120)
        if proc.returncode == 0:
            self.skipTest("the sweep ended before the signal (a very fast machine)")
        self.assertEqual(proc.returncode, 128 + signal.SIGTERM, err)
        out = os.path.join(self.tmp.name, "sweep")
        with open(os.path.join(out, "sweep.json")) as f:
            self.assertEqual([r["status"] for r in json.load(f)["runs"]], ["interrupted", "not started"])
        import shutil
        shutil.copytree(out, out + ".interrupted")
        checkpoint = os.path.join(out, first, first + ".checkpoint.h5")

        def build_of(path, other=None):  # the checkpoint's wetbed_build, or set it to other
            with h5py.File(path, "r" if other is None else "a") as f:
                if other is not None:
                    f["meta"].attrs["wetbed_build"] = other
                b = f["meta"].attrs["wetbed_build"]
            if other is not None:
                reseal(path)  # an edit on purpose, not damage
            return b.decode() if isinstance(b, bytes) else b
        self.assertRegex(build_of(checkpoint), r"^\d+\.\d+\.\d+ exe:[0-9a-f]{16}$")
        other = "0.0.1 exe:0000000000000000"

        def finish(*extra):
            again = subprocess.run([WETBED, "sweep", sweep, "--jobs", "1", "--threads", "2", *extra],
                                   capture_output=True, text=True, timeout=600)
            self.assertEqual(again.returncode, 0, again.stderr)
            with open(os.path.join(out, "sweep.json")) as f:
                self.assertEqual([r["status"] for r in json.load(f)["runs"]], ["completed", "completed"])
            # The first run's case is the straight run's (V* = 1e-4): the same bytes.
            self.assert_same_run(os.path.join(out, first), first)
            return again

        # A checkpoint of another build is not continued: the run starts afresh.
        build_of(checkpoint, other)
        again = finish()
        self.assertIn(f"run {first}: its checkpoint is from another build of wetbed ({other}", again.stderr)
        self.assertNotIn("resumed at", again.stdout)
        # Unless asked to: the sweep resumes its unfinished run from the checkpoint.
        shutil.rmtree(out)
        shutil.copytree(out + ".interrupted", out)
        build_of(checkpoint, other)
        again = finish("--keep-other-builds")
        self.assertIn("resumed at", again.stdout)
        self.assertNotIn("another build", again.stderr)
        with h5py.File(os.path.join(out, first, first + ".h5"), "r") as f:
            b = f.attrs["wetbed_build"]
            b = b.decode() if isinstance(b, bytes) else b
        self.assertRegex(b, r"^\d+\.\d+\.\d+ exe:[0-9a-f]{16}$")  # the run file's, one build

    def test_bad_resume_refused(self):
        res = subprocess.run([WETBED, "run", "--resume", os.path.join(self.tmp.name, "none.h5")],
                             capture_output=True, text=True, timeout=60)
        self.assertEqual(res.returncode, 2)
        self.assertIn("none.h5: no such checkpoint file", res.stderr)
        # A run file is no checkpoint.
        res = subprocess.run([WETBED, "run", "--resume", os.path.join(self.ref, "bed.h5")],
                             capture_output=True, text=True, timeout=60)
        self.assertEqual(res.returncode, 2)
        self.assertIn("not a wetbed checkpoint", res.stderr)
        res = subprocess.run([WETBED, "run", self.case, "--resume", "x.h5"],
                             capture_output=True, text=True, timeout=60)
        self.assertEqual(res.returncode, 2)


if __name__ == "__main__":
    ap = argparse.ArgumentParser()
    ap.add_argument("--wetbed", required=True)
    args, rest = ap.parse_known_args()
    WETBED = os.path.abspath(args.wetbed)
    unittest.main(argv=[sys.argv[0]] + rest, verbosity=2)
