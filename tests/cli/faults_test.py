#!/usr/bin/env python3
"""Hostile input and faults: impossible cases refused before any work, a prompt
stop on a signal with the same bytes after resume, damaged checkpoints refused, one writer
per output folder, a full disk, and a fuzz of the shipped cases.

Run by ctest as:  python3 tests/cli/faults_test.py --wetbed build/<preset>/wetbed
Needs h5py and numpy (scripts/deps.sh installs Debian's python3-h5py).
"""
import argparse
import glob
import hashlib
import os
import random
import re
import resource
import shutil
import signal
import subprocess
import sys
import tempfile
import time
import unittest

import h5py

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from cli_test import ROOT, SMALL_WET_BED  # noqa: E402
from restart_test import datasets  # noqa: E402

WETBED = None
SMOKE = os.path.join(ROOT, "cases", "smoke", "small_wet_bed.toml")


def run(args, timeout=600, **kw):
    return subprocess.run([WETBED] + args, capture_output=True, text=True, timeout=timeout, **kw)


def start(case, out, extra=()):
    """A run in the background, returned once its run file exists."""
    proc = subprocess.Popen([WETBED, "run", case, "--out", out, "--quiet", "--threads", "1", *extra],
                            stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    h5 = os.path.join(out, "bed.h5")
    deadline = time.time() + 120
    while proc.poll() is None and not os.path.exists(h5) and time.time() < deadline:
        time.sleep(0.02)
    return proc


def folder_hashes(folder):
    out = {}
    for path in sorted(glob.glob(os.path.join(folder, "**"), recursive=True)):
        if os.path.isfile(path):
            with open(path, "rb") as f:
                out[os.path.relpath(path, folder)] = hashlib.sha256(f.read()).hexdigest()
    return out


class ImpossibleCases(unittest.TestCase):
    """The issue's commands, each refused with exit 2 naming the key and the reason, and
    nothing written to the output folder."""

    def refused(self, sets, key, reason):
        with tempfile.TemporaryDirectory() as d:
            out = os.path.join(d, "out")
            args = ["run", SMOKE, "--out", out]
            for s in sets:
                args += ["--set", s]
            p = run(args, timeout=60)
            self.assertEqual(p.returncode, 2, p.stderr)
            self.assertIn("small_wet_bed.toml: " + key, p.stderr)
            self.assertRegex(p.stderr, reason)
            self.assertNotIn("terminate called", p.stderr)
            self.assertFalse(os.path.exists(out), "a refused case wrote its output folder")

    def test_a_box_beyond_memory(self):
        self.refused(["box.size=[1e9,1e9,1e9]"], "box.size",
                     r"needs about [0-9.e+]+ GB .*neighbour-search cells.*this machine has [0-9.]+ GB")

    def test_a_stiffness_that_makes_the_step_vanish(self):
        # Was: a negative automatic step, one step, status completed.
        self.refused(["material.normal_stiffness=1e300"], "gas.dt", r"particle steps of .* more than any run")
        self.refused(["material.normal_stiffness=1e300", "gas.dt=1e-4", "run.duration=1e-3"], "gas.dt",
                     r"more than any run can make")

    def test_a_run_beyond_any_reason(self):
        self.refused(["run.duration=1e9"], "run.duration", r"takes [0-9.e+]+ steps .* years of wall time")
        self.refused(["output.timeseries_interval=1e6", "run.duration=1e6"], "output.timeseries_interval",
                     r"[0-9.e+]+ steps of .* days of wall time between records")

    def test_bridges_outside_the_model(self):
        self.refused(["liquid.relative_volume=0.999"], "liquid.relative_volume", r"pendular bridge model")
        self.refused(["liquid.h_min=1e300"], "liquid.h_min", r"not below the pair bridges' rupture distance")


class Faults(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory()
        cls.case = os.path.join(cls.tmp.name, "bed.toml")
        with open(cls.case, "w") as f:
            f.write(SMALL_WET_BED)

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    # --- signals -------------------------------------------------------------------------
    # Gas steps of 1 ns, one particle step each: every step solves the gas, and a record
    # (10 us of bed time, 10 000 steps) is seconds of wall time away. The case
    # (gas.dt = 1e-12) ignored SIGTERM until its next record, 12 minutes away.
    TINY = ["--set", "gas.dt=1e-9", "--set", "run.duration=3e-5", "--set", "output.timeseries_interval=1e-5",
            "--set", "output.snapshot_interval=1e-5", "--set", "output.checkpoint_interval=0",
            "--set", "analysis.average=[0.0,3e-5]"]

    def test_sigterm_between_records_stops_within_two_seconds_and_resumes_bitwise(self):
        ref = os.path.join(self.tmp.name, "tiny_ref")
        straight = run(["run", self.case, "--out", ref, "--quiet", "--threads", "1"] + self.TINY)
        self.assertEqual(straight.returncode, 0, straight.stderr)
        out = os.path.join(self.tmp.name, "tiny")
        proc = start(self.case, out, self.TINY)
        h5 = os.path.join(out, "bed.h5")
        time.sleep(1.0)  # into the first record interval (10 000 gas solves)
        sent = time.time()
        proc.send_signal(signal.SIGTERM)
        _, err = proc.communicate(timeout=60)
        stopped = time.time() - sent
        if proc.returncode == 0:
            self.skipTest("the run ended before the signal (a very fast machine)")
        print(f"\n  stopped {stopped:.2f} s after SIGTERM", file=sys.stderr)
        self.assertEqual(proc.returncode, 128 + signal.SIGTERM, err)
        self.assertLess(stopped, 2.0)
        m = re.search(r"stopped by SIGTERM at step (\d+)", err)
        self.assertTrue(m, err)
        self.assertNotEqual(int(m.group(1)) % 10000, 0, "the test meant to stop between records")
        ckpt = os.path.join(out, "bed.checkpoint.h5")
        self.__class__.interrupted = out + ".interrupted"
        shutil.copytree(out, self.interrupted)
        res = run(["run", "--resume", ckpt, "--quiet", "--threads", "2"])
        self.assertEqual(res.returncode, 0, res.stderr)
        ref_data, ref_attrs = datasets(os.path.join(ref, "bed.h5"))
        data, attrs = datasets(h5)
        self.assertEqual(sorted(ref_data), sorted(data))
        for path, a in ref_data.items():
            self.assertEqual(a.tobytes(), data[path].tobytes(), f"{path} differs from the straight run")
        for k, v in ref_attrs.items():
            self.assertEqual(repr(v), repr(attrs[k]), k)

    # --- checkpoint integrity ------------------------------------------------------------
    def checkpoint_of_an_interrupted_run(self):
        out = os.path.join(self.tmp.name, "ck")
        if os.path.exists(os.path.join(out, "bed.checkpoint.h5")):
            return out
        proc = start(self.case, out)
        time.sleep(0.5)
        proc.send_signal(signal.SIGTERM)
        proc.communicate(timeout=60)
        if proc.returncode == 0:
            self.skipTest("the run ended before the signal (a very fast machine)")
        return out

    def test_a_damaged_checkpoint_is_refused_and_the_run_left_as_it_was(self):
        out = self.checkpoint_of_an_interrupted_run()
        ckpt = os.path.join(out, "bed.checkpoint.h5")
        with open(ckpt, "rb") as f:
            good = f.read()
        before = folder_hashes(out)
        n = len(good)
        # The integrity block's text and padding, the HDF5 superblock, and spread over the
        # rest (metadata and arrays alike); then truncated, and extended.
        offsets = [0, 30, 300, 511, 512, 520] + [int(n * q) for q in (0.1, 0.25, 0.4, 0.5, 0.6, 0.75, 0.9)] + [n - 1]
        damaged = os.path.join(self.tmp.name, "damaged.checkpoint.h5")
        variants = []
        for off in offsets:
            b = bytearray(good)
            b[off] ^= 0x5A
            variants.append((f"byte {off} of {n} flipped", bytes(b)))
        variants += [("truncated", good[: n - 100]), ("extended", good + b"\0" * 64)]
        for what, data in variants:
            with open(damaged, "wb") as f:
                f.write(data)
            p = run(["run", "--resume", damaged, "--quiet", "--out", out], timeout=120)
            self.assertEqual(p.returncode, 2, f"{what}: {p.stderr}")
            self.assertIn("damaged.checkpoint.h5", p.stderr, what)
            self.assertIn("the checkpoint is damaged", p.stderr, what)
            self.assertNotIn("HDF5-DIAG", p.stderr, what)
            self.assertEqual(folder_hashes(out), before, f"{what}: the run's files changed")
        # The good one still resumes.
        p = run(["run", "--resume", ckpt, "--quiet"])
        self.assertEqual(p.returncode, 0, p.stderr)

    # --- one writer per folder -----------------------------------------------------------
    def test_a_second_run_into_a_folder_in_use_is_refused(self):
        out = os.path.join(self.tmp.name, "busy")
        first = start(self.case, out)
        h5 = os.path.join(out, "bed.h5")
        second = run(["run", self.case, "--out", out, "--quiet"], timeout=120)
        sweep = os.path.join(self.tmp.name, "busy.sweep.toml")
        with open(sweep, "w") as f:
            f.write('[sweep]\ncases = ["bed.toml"]\nout = "busy"\n')
        third = run(["sweep", sweep, "--quiet"], timeout=120)
        _, err = first.communicate(timeout=600)
        if second.returncode == 0:
            self.skipTest("the first run ended before the second began (a very fast machine)")
        self.assertEqual(second.returncode, 2, second.stderr)
        self.assertIn(f"{out} is in use by another wetbed run (pid {first.pid})", second.stderr)
        self.assertEqual(third.returncode, 2, third.stderr)
        self.assertIn("in use by another wetbed run", third.stderr)
        self.assertEqual(first.returncode, 0, err)
        with h5py.File(h5, "r") as f:  # the first run's file is whole
            self.assertEqual(f["timeseries/time"].shape[0], 101)
            self.assertEqual(f["summary"].attrs["status"], b"completed" if isinstance(
                f["summary"].attrs["status"], bytes) else "completed")
        # The lock of a process that ended does not block.
        again = run(["run", self.case, "--out", out, "--quiet", "--set", "run.duration=0.002"], timeout=120)
        self.assertEqual(again.returncode, 0, again.stderr)

    # --- a full disk ---------------------------------------------------------------------
    def run_out_of_space(self, out, preexec=None):
        p = subprocess.run([WETBED, "run", self.case, "--out", out, "--quiet", "--threads", "1",
                            "--set", "output.checkpoint_interval=0.01", "--set", "output.snapshot_interval=0.01"],
                           capture_output=True, text=True, timeout=600, preexec_fn=preexec)
        self.assertEqual(p.returncode, 1, p.stderr)
        self.assertRegex(p.stderr, r"wetbed: output failed: .*(No space left on device|File too large)")
        self.assertNotIn("HDF5-DIAG", p.stderr)
        self.assertNotIn("Segmentation", p.stderr)
        self.assertEqual(glob.glob(os.path.join(out, "*.tmp")), [])
        return p

    def test_a_full_disk_stops_with_our_message_and_a_readable_file(self):
        mnt = os.path.join(self.tmp.name, "small_disk")
        os.makedirs(mnt)
        if os.geteuid() != 0 or subprocess.run(["mount", "-t", "tmpfs", "-o", "size=600k", "tmpfs", mnt],
                                               capture_output=True).returncode != 0:
            self.skipTest("no tmpfs can be mounted here (not root); the file-size limit test stands in")
        try:
            out = os.path.join(mnt, "o")
            self.run_out_of_space(out)
            # The run file stays readable to its last flushed record.
            with h5py.File(os.path.join(out, "bed.h5"), "r", swmr=True) as f:
                self.assertGreater(f["timeseries/time"].shape[0], 10)
        finally:
            subprocess.run(["umount", mnt])

    def test_a_file_size_limit_stops_with_our_message(self):
        # RLIMIT_FSIZE makes writes fail with EFBIG (wetbed ignores SIGXFSZ). HDF5 has
        # written its end-of-file mark beyond the limit by then, so the file is not
        # checked for readability here (the tmpfs test does that for a full disk).
        out = os.path.join(self.tmp.name, "limited")
        self.run_out_of_space(out, lambda: resource.setrlimit(resource.RLIMIT_FSIZE, (300 * 1024,) * 2))

    # --- fuzz ----------------------------------------------------------------------------
    def test_mutated_cases_are_refused_or_run_never_crash(self):
        """300 mutations of the shipped cases (values, types, missing and duplicate keys,
        truncation, junk bytes): `wetbed check` ends 0 or 2 on each, never by a signal or a
        hang; a sample of the accepted ones runs a few steps, ending 0, 1 or 2."""
        sources = sorted(glob.glob(os.path.join(ROOT, "cases", "**", "*.toml"), recursive=True))
        sources = [s for s in sources if not s.endswith(".sweep.toml")]
        rng = random.Random(31)
        values = ["-1", "0", "1e300", "-1e300", "nan", "inf", "1e-300", '"x"', "true", "[]", "[1, 2]",
                  "{}", "9999999999999999999", "0.5", '""', "[0.0, 0.0, 0.0]"]
        start = time.time()
        accepted, ran = [], 0
        work = os.path.join(self.tmp.name, "fuzz")
        os.makedirs(work)
        for k in range(300):
            src = rng.choice(sources)
            with open(src, "rb") as f:
                text = f.read()
            lines = text.split(b"\n")
            kind = rng.randrange(6)
            keyed = [i for i, l in enumerate(lines) if b"=" in l and not l.lstrip().startswith(b"#")]
            i = rng.choice(keyed) if keyed else 0
            if kind == 0:
                key = lines[i].split(b"=")[0]
                lines[i] = key + b"= " + rng.choice(values).encode()
            elif kind == 1:
                del lines[i]
            elif kind == 2:
                lines.insert(i, lines[i])
            elif kind == 3:
                lines = b"\n".join(lines)[: rng.randrange(len(text))].split(b"\n")
            elif kind == 4:
                pos = rng.randrange(len(text))
                blob = b"\n".join(lines)
                lines = (blob[:pos] + bytes(rng.randrange(256) for _ in range(8)) + blob[pos:]).split(b"\n")
            else:
                key = lines[i].split(b"=")[0]
                lines[i] = key + b"= " + lines[i].split(b"=", 1)[1].strip()[::-1]
            # In a folder of its own: a case's relative packing.file no longer resolves,
            # which is one more refusal to meet.
            case = os.path.join(work, f"fuzz_{k}.toml")
            with open(case, "wb") as f:
                f.write(b"\n".join(lines))
            p = run(["check", case], timeout=30)
            self.assertIn(p.returncode, (0, 2), f"mutation {k} of {src}: {p.stderr[-500:]}")
            if p.returncode == 0 and len(accepted) < 12 and rng.random() < 0.3:
                q = run(["run", case, "--quiet", "--out", os.path.join(work, str(k)), "--threads", "1",
                         "--set", "run.duration=2e-5"], timeout=60)
                self.assertIn(q.returncode, (0, 1, 2), f"mutation {k} of {src}: {q.stderr[-500:]}")
                accepted.append(k)
                ran += 1
        elapsed = time.time() - start
        # The bound scales with this binary's own speed (a sanitizer build starts ~10 x
        # slower): no mutation may cost more than 3 checks of a valid case, plus 5 s for
        # each sampled run. In Release that is under a minute (300 checks take ~10 s).
        base = []
        for _ in range(3):
            t0 = time.time()
            run(["check", SMOKE], timeout=30)
            base.append(time.time() - t0)
        bound = 3.0 * 300 * sorted(base)[1] + 5.0 * ran
        print(f"\n  300 mutations in {elapsed:.1f} s (bound {bound:.1f} s), {ran} of the accepted run",
              file=sys.stderr)
        self.assertLess(elapsed, bound)


if __name__ == "__main__":
    ap = argparse.ArgumentParser()
    ap.add_argument("--wetbed", required=True)
    args, rest = ap.parse_known_args()
    WETBED = os.path.abspath(args.wetbed)
    unittest.main(argv=[sys.argv[0]] + rest, verbosity=2)
