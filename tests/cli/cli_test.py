#!/usr/bin/env python3
"""End-to-end tests of the `wetbed` command line and its output files.

Run by ctest as:  python3 tests/cli/cli_test.py --wetbed build/<preset>/wetbed
Needs h5py and numpy (scripts/deps.sh installs Debian's python3-h5py).
"""
import argparse
import json
import math
import os
import re
import shutil
import signal
import subprocess
import sys
import tempfile
import time
import tomllib
import unittest
import xml.etree.ElementTree as ET

import h5py
import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
CASE = os.path.join(ROOT, "cases", "muller", "settle.toml")
WETBED = None

# A small, fast version of the Müller settle case: 300 particles for 10 ms.
SMALL = ["--set", "particles.count=300", "--set", "run.duration=0.01",
         "--set", "output.snapshot_interval=0.005"]


def run(args, **kw):
    return subprocess.run([WETBED] + args, capture_output=True, text=True, timeout=600, **kw)


class RunOutputs(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory()
        cls.out = os.path.join(cls.tmp.name, "a")
        cls.proc = run(["run", CASE, "--out", cls.out] + SMALL)

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def test_exit_code_progress_and_summary(self):
        self.assertEqual(self.proc.returncode, 0, self.proc.stderr)
        self.assertIn("wetbed run settle: completed", self.proc.stdout + self.proc.stderr)
        self.assertIn("particle-steps/s", self.proc.stdout + self.proc.stderr)

    def test_hdf5_holds_case_timeseries_and_snapshots(self):
        with h5py.File(os.path.join(self.out, "settle.h5"), "r") as f:
            toml = f["case"].attrs["toml"]
            toml = toml.decode() if isinstance(toml, bytes) else toml
            self.assertIn("count = 300", toml)
            dt = float(f["case"].attrs["dt"])
            ts = f["timeseries"]
            for col in ["time", "kinetic_energy", "pair_contacts", "max_overlap",
                        "floor_force", "bed_height"]:
                self.assertIn(col, ts)
            t = ts["time"][:]
            # One record per 1 ms of the 10 ms run, plus t = 0 (the record at 10 ms may
            # land a step either side: dt does not divide the interval exactly).
            self.assertGreaterEqual(len(t), 10)
            self.assertLessEqual(len(t), 12)
            self.assertTrue(np.all(np.diff(t) > 0))
            self.assertAlmostEqual(t[-1], 0.01, delta=2 * dt)
            pos = f["snapshots/position"]
            self.assertEqual(pos.shape[1:], (300, 3))
            self.assertEqual(pos.shape[0], len(f["snapshots/time"]))
            self.assertGreaterEqual(pos.shape[0], 3)   # t = 0, 5 ms, 10 ms
            np.testing.assert_array_equal(f["particles/id"][:], np.arange(300))
            self.assertEqual(f["summary"].attrs["status"].decode().strip(), "completed")
            # Free fall for 10 ms from rest: the bed's mean vertical speed is g t until
            # the lowest particles land (they start 0.6 mm above the floor), so the mean
            # is within a few per cent of 9.81 * 0.01 m/s.
            vz = f["snapshots/velocity"][-1, :, 2]
            self.assertAlmostEqual(-vz.mean(), 9.81 * 0.01, delta=0.05 * 9.81 * 0.01)

    def test_summary_json(self):
        with open(os.path.join(self.out, "settle.summary.json")) as fh:
            s = json.load(fh)
        self.assertEqual(s["status"], "completed")
        self.assertEqual(s["particles"], 300)
        self.assertGreater(s["particle_steps_per_second"], 0)
        # The particle phase's memory: at least the particle arrays (20 reals, 6 wall
        # springs, 2 ints: 216 B each), and far below 2 kB per particle (a settled bed
        # holds ~650 B, docs/performance.md).
        self.assertGreaterEqual(s["memory_bytes"], 216 * 300)
        self.assertLess(s["memory_bytes"], 2000 * 300)
        # Its parts add up to it, byte for byte, and the particle arrays are exactly
        # 216 B per particle.
        parts = s["memory_parts"]
        self.assertEqual(sum(parts.values()), s["memory_bytes"])
        self.assertEqual(parts["particles"], 216 * 300)
        # Where the steps' time went: laps of one clock inside the run's wall time, with
        # the force passes in it and no gas or implicit lubrication in this case.
        phases = s["phase_seconds"]
        self.assertEqual(set(phases), {"gas", "kick_drift", "rebuild", "pair_pass", "gather",
                                       "lubrication", "checks"})
        self.assertLessEqual(sum(phases.values()), s["wall_seconds"])
        self.assertGreater(phases["pair_pass"], 0)
        self.assertGreater(phases["gather"], 0)
        self.assertEqual(phases["gas"], 0)
        with h5py.File(os.path.join(self.out, "settle.h5"), "r") as f:
            # (the JSON keeps 6 significant digits)
            self.assertAlmostEqual(f["summary"].attrs["seconds_in_pair_pass"], phases["pair_pass"],
                                   delta=1e-5 * phases["pair_pass"])

    def test_xdmf_points_at_datasets_of_the_right_shape(self):
        tree = ET.parse(os.path.join(self.out, "settle.xdmf"))
        with h5py.File(os.path.join(self.out, "settle.h5"), "r") as f:
            frames = tree.getroot().findall(".//Grid[@GridType='Uniform']")
            self.assertEqual(len(frames), len(f["snapshots/time"]))
            for item in tree.getroot().iter("DataItem"):
                if item.get("Format") != "HDF":
                    continue
                name, path = item.text.strip().split(":")
                self.assertEqual(name, "settle.h5")
                dims = tuple(int(x) for x in item.get("Dimensions").split())
                self.assertEqual(f[path].shape, dims, path)

    def test_resolved_case_reproduces_the_run_bytes(self):
        again = os.path.join(self.tmp.name, "b")
        p = run(["run", os.path.join(self.out, "settle.resolved.toml"), "--out", again,
                 "--quiet", "--threads", "1"])
        self.assertEqual(p.returncode, 0, p.stderr)
        with h5py.File(os.path.join(self.out, "settle.h5"), "r") as a, \
             h5py.File(os.path.join(again, "settle.resolved.h5"), "r") as b:
            for name in ["position", "velocity", "angular_velocity"]:
                self.assertEqual(a["snapshots/" + name][:].tobytes(),
                                 b["snapshots/" + name][:].tobytes(), name)


class StartFromSnapshot(unittest.TestCase):
    """packing.method = "file" starts a case from a snapshot of an earlier run."""

    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory()
        cls.first = os.path.join(cls.tmp.name, "first")
        p = run(["run", CASE, "--out", cls.first, "--quiet"] + SMALL)
        assert p.returncode == 0, p.stderr
        cls.h5 = os.path.join(cls.first, "settle.h5")

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def start(self, *extra):
        out = os.path.join(self.tmp.name, "second")
        return out, run(["run", CASE, "--out", out, "--quiet", "--set", "packing.method=\"file\"",
                         "--set", 'packing.file="%s"' % self.h5, "--set", "particles.count=300",
                         "--set", "run.duration=0.001"] + list(extra))

    def test_second_run_starts_from_the_last_snapshot(self):
        out, p = self.start()
        self.assertEqual(p.returncode, 0, p.stderr)
        with h5py.File(self.h5, "r") as a, h5py.File(os.path.join(out, "settle.h5"), "r") as b:
            for name in ["position", "velocity", "angular_velocity"]:
                self.assertEqual(a["snapshots/" + name][-1].tobytes(),
                                 b["snapshots/" + name][0].tobytes(), name)
            toml = b["case"].attrs["toml"]
            self.assertIn(self.h5, toml.decode() if isinstance(toml, bytes) else toml)

    def test_mismatched_count_and_missing_file_are_refused(self):
        _, p = self.start("--set", "particles.count=301")
        self.assertEqual(p.returncode, 2, p.stdout + p.stderr)
        self.assertIn("particles.count", p.stderr)
        self.assertIn("holds 300 particles", p.stderr)
        _, p = self.start("--set", 'packing.file="/nonexistent/run.h5"')
        self.assertEqual(p.returncode, 2, p.stdout + p.stderr)
        self.assertIn("packing.file", p.stderr)
        self.assertIn("cannot open", p.stderr)
        _, p = self.start("--set", "packing.snapshot=7")
        self.assertEqual(p.returncode, 2, p.stdout + p.stderr)
        self.assertIn("packing.snapshot", p.stderr)


class WetRun(unittest.TestCase):
    """A wet run writes the bridge columns and per-particle bridge counts."""

    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory()
        cls.proc = run(["run", CASE, "--out", cls.tmp.name, "--quiet",
                        "--set", "particles.count=2000", "--set", "run.duration=0.05",
                        "--set", "output.snapshot_interval=0.025",
                        "--set", "liquid.relative_volume=1e-3"])

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def test_bridge_series_and_counts_agree(self):
        self.assertEqual(self.proc.returncode, 0, self.proc.stderr)
        with h5py.File(os.path.join(self.tmp.name, "settle.h5"), "r") as f:
            ts = f["timeseries"]
            alive = ts["bridges"][:] + ts["wall_bridges"][:]
            self.assertGreater(alive[-1], 100)       # the bed has landed and is wet
            self.assertGreater(ts["wall_bridges"][-1], 10)
            # Formed and ruptured are per interval: their running balance is the number alive.
            balance = np.cumsum(ts["bridges_formed"][:]) - np.cumsum(ts["bridges_ruptured"][:])
            np.testing.assert_array_equal(balance, alive)
            visc = ts["viscous_energy_dissipated"][:]
            self.assertTrue(np.all(np.diff(visc) >= 0))
            self.assertGreater(visc[-1], 0)
            self.assertIn("capillary_energy_dissipated", ts)
            counts = f["snapshots/bridge_count"]
            self.assertEqual(counts.shape, (f["snapshots/time"].shape[0], 2000))
            # Each particle-particle bridge has two ends, a wall bridge one.
            self.assertEqual(int(counts[-1].sum()),
                             2 * int(ts["bridges"][-1]) + int(ts["wall_bridges"][-1]))
        with open(os.path.join(self.tmp.name, "settle.xdmf")) as fh:
            self.assertIn("/snapshots/bridge_count", fh.read())

    def test_dry_run_has_no_bridge_or_gas_outputs(self):
        with tempfile.TemporaryDirectory() as d:
            p = run(["run", CASE, "--out", d, "--quiet"] + SMALL)
            self.assertEqual(p.returncode, 0, p.stderr)
            with h5py.File(os.path.join(d, "settle.h5"), "r") as f:
                self.assertNotIn("bridges", f["timeseries"])
                self.assertNotIn("bridge_count", f["snapshots"])
                self.assertNotIn("pressure_drop", f["timeseries"])
                self.assertNotIn("gas", f["snapshots"])
            self.assertFalse(os.path.exists(os.path.join(d, "settle.gas.xdmf")))


class GasRun(unittest.TestCase):
    """A run with gas writes the gas series, the gas fields and their XDMF."""

    FLUID = os.path.join(ROOT, "cases", "muller", "fluidise_dry.toml")

    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory()
        cls.proc = run(["run", cls.FLUID, "--out", cls.tmp.name,
                        "--set", "particles.count=2000", "--set", "run.duration=0.02",
                        "--set", "output.snapshot_interval=0.01"])

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def test_gas_series_fields_and_xdmf(self):
        self.assertEqual(self.proc.returncode, 0, self.proc.stderr)
        self.assertIn("pressure drop", self.proc.stdout)
        h5 = os.path.join(self.tmp.name, "fluidise_dry.h5")
        with h5py.File(h5, "r") as f:
            ts = f["timeseries"]
            frames = f["snapshots/time"].shape[0]
            self.assertEqual(frames, 3)
            for name in ["pressure_drop", "superficial_velocity", "pressure_iterations",
                         "mass_residual", "gas_cfl", "void_fraction_clamps", "drag_imbalance"]:
                self.assertIn(name, ts)
            np.testing.assert_allclose(ts["superficial_velocity"][1:], 0.9)
            # Every gas step conserves mass and exchanges momentum to round-off.
            self.assertLess(ts["mass_residual"][:].max(), 1e-12)
            self.assertLess(ts["drag_imbalance"][:].max(), 1e-12)
            self.assertGreater(ts["pressure_drop"][-1], 0.0)
            eps = f["snapshots/gas/void_fraction"]
            self.assertEqual(eps.shape, (frames, 24, 3, 12))
            self.assertEqual(f["snapshots/gas/velocity"].shape, (frames, 24, 3, 12, 3))
            # Solid volume on the grid = the particles' volume (trilinear, folded back).
            cell = 0.044 / 12 * 0.010 / 3 * 0.120 / 24
            solid = ((1.0 - eps[-1]) * cell).sum()
            np.testing.assert_allclose(solid, 2000 * np.pi / 6 * 1.2e-3 ** 3, rtol=1e-9)
            self.assertEqual(list(f["gas/cells"][:]), [12, 3, 24])
        tree = ET.parse(os.path.join(self.tmp.name, "fluidise_dry.gas.xdmf"))
        with h5py.File(h5, "r") as f:
            grids = tree.getroot().findall(".//Grid[@GridType='Uniform']")
            self.assertEqual(len(grids), frames)
            for item in tree.getroot().iter("DataItem"):
                if item.get("Format") != "HDF":
                    continue
                name, path = item.text.strip().split(":")
                dims = tuple(int(x) for x in item.get("Dimensions").split())
                self.assertEqual(f[path].shape, dims, path)


class BadInput(unittest.TestCase):
    def check_refused(self, args, *needles):
        p = run(args)
        self.assertEqual(p.returncode, 2, p.stdout + p.stderr)
        for n in needles:
            self.assertIn(n, p.stderr)
        return p

    def test_unknown_key_names_file_key_and_suggestion(self):
        self.check_refused(["run", CASE, "--set", "particles.diamter=0.001"],
                           "settle.toml", "particles.diamter", "particles.diameter")

    def test_nonphysical_value_refused_before_any_work(self):
        with tempfile.TemporaryDirectory() as d:
            self.check_refused(["run", CASE, "--out", d, "--set", "material.restitution=1.5"],
                               "material.restitution", "(0, 1]")
            self.assertEqual(os.listdir(d), [])  # nothing written

    def test_bad_liquid_refused(self):
        self.check_refused(["run", CASE, "--set", "liquid.contact_angle=2.0"],
                           "liquid.contact_angle", "[0, pi/2]")

    def test_missing_file(self):
        self.check_refused(["run", "/nonexistent/case.toml"], "/nonexistent/case.toml")

    def test_check_subcommand(self):
        p = run(["check", CASE])
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertIn("restitution = 0.97", p.stdout)


class Failures(unittest.TestCase):
    def test_blown_up_run_exits_1_and_keeps_its_output(self):
        # A time step 4.9 x over the t_c/20 default (just under the t_c/5 refusal) with an
        # absurd gravity throws particles through the floor: the engine must stop, say
        # which particle and step, and leave a readable file with the last snapshot.
        with tempfile.TemporaryDirectory() as d:
            p = run(["run", CASE, "--out", d, "--quiet"] + SMALL +
                    ["--set", "physics.gravity=[0.0, 0.0, -1e6]", "--set", "guards.max_overlap=0"])
            self.assertEqual(p.returncode, 1, p.stdout + p.stderr)
            self.assertIn("left the box", p.stderr)
            with h5py.File(os.path.join(d, "settle.h5"), "r") as f:
                self.assertEqual(f["summary"].attrs["status"].decode().strip(), "failed")
                self.assertGreaterEqual(f["snapshots/time"].shape[0], 2)

    def test_overlap_guard_names_the_pair_and_stops(self):
        # The same violent floor impact with the default 5 % overlap guard: the run stops at
        # the first contact that overlaps too far, naming the pair or wall, before anything
        # leaves the box.
        with tempfile.TemporaryDirectory() as d:
            p = run(["run", CASE, "--out", d, "--quiet"] + SMALL +
                    ["--set", "physics.gravity=[0.0, 0.0, -1e6]", "--set", "guards.max_overlap=0.05"])
            self.assertEqual(p.returncode, 1, p.stdout + p.stderr)
            self.assertRegex(p.stderr, r"step \d+: particle(s \d+ and \d+)? \d* ?overlap")
            self.assertIn("max_overlap", p.stderr)
            self.assertNotIn("left the box", p.stderr)
            with h5py.File(os.path.join(d, "settle.h5"), "r") as f:
                self.assertEqual(f["summary"].attrs["status"].decode().strip(), "failed")

    # The checks of a killed run's file, run in a child process (a time limit can stop it):
    # after SIGKILL the file still opens (read-only SWMR) and every record written before
    # the kill is there. The time columns are the indexes: they grow only after the rest of
    # their record is flushed, so wherever the kill fell (even mid-frame) every other array
    # holds at least as many rows. argv: the file, the frames seen before the kill.
    KILLED_FILE_CHECK = """
import sys
import h5py
import numpy as np
path, frames = sys.argv[1], int(sys.argv[2])
def need(ok, what):
    if not ok:
        sys.exit(what)
with h5py.File(path, "r", swmr=True) as f:
    n = f["snapshots/time"].shape[0]
    need(n >= frames, f"{n} snapshot times, {frames} seen before the kill")
    for name in ("position", "velocity", "angular_velocity", "step"):
        need(f["snapshots/" + name].shape[0] >= n, f"snapshots/{name} shorter than the times")
    pos = f["snapshots/position"][n - 1]
    need(pos.shape == (2000, 3), f"last snapshot's positions {pos.shape}")
    need(bool(np.all(np.isfinite(pos))), "last snapshot's positions not finite")
    records = len(f["timeseries/time"])
    need(records > 3, f"{records} time-series records")
    for name, column in f["timeseries"].items():
        need(column.shape[0] >= records, f"timeseries/{name} shorter than the times")
    need("summary" not in f, "a summary in a killed run's file")
"""

    def test_killed_run_leaves_a_readable_file(self):
        # A kill that lands while HDF5 writes a metadata entry can leave that entry torn;
        # HDF5 1.10's SWMR reader then retries it with doubling sleeps, in effect forever
        # (seen once in a fresh-clone run: the whole cli test stopped at its time limit).
        # So the checks run with a time limit, and a file they cannot open within it is
        # counted and the kill tried again: the test fails on a check that fails, or when
        # three kills in a row leave such a file.
        torn = 0
        for _ in range(3):
            with tempfile.TemporaryDirectory() as d:
                proc = subprocess.Popen([WETBED, "run", CASE, "--out", d, "--quiet",
                                         "--set", "particles.count=2000",
                                         "--set", "run.duration=5.0",
                                         "--set", "output.snapshot_interval=0.002"],
                                        stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
                path = os.path.join(d, "settle.h5")
                frames = 0
                deadline = time.time() + 120
                while time.time() < deadline and frames < 3:
                    time.sleep(0.5)
                    if os.path.exists(path):
                        try:
                            with h5py.File(path, "r", swmr=True) as f:
                                frames = f["snapshots/time"].shape[0]
                        except (OSError, KeyError):
                            pass
                proc.send_signal(signal.SIGKILL)
                proc.wait()
                self.assertGreaterEqual(frames, 3, "the run did not write 3 snapshots in 120 s")
                try:
                    check = subprocess.run([sys.executable, "-c", self.KILLED_FILE_CHECK, path, str(frames)],
                                           capture_output=True, text=True, timeout=60)
                except subprocess.TimeoutExpired:
                    torn += 1
                    continue
                self.assertEqual(check.returncode, 0, check.stdout + check.stderr)
                return
        self.fail(f"{torn} killed runs in a row left a file HDF5 did not open within 60 s")


SMALL_WET_BED = open(os.path.join(ROOT, "cases", "smoke", "small_wet_bed.toml")).read()


class ReportJson(unittest.TestCase):
    """`wetbed report --json` through nlohmann::json gives the keys and values the hand-written
    writer gave: tests/cli/fixtures/report_small_wet_bed.json is that writer's
    output (9 significant digits) for the smoke case over 20 ms, a deterministic run. Every
    key of it is still there with its value (run-only keys aside); new keys may be added.
    Should the engine's bits change, regenerate the fixture from the same command with the
    report of the commit before."""

    def test_same_keys_and_values_as_the_hand_written_json(self):
        with open(os.path.join(ROOT, "tests", "cli", "fixtures", "report_small_wet_bed.json")) as f:
            before = json.load(f)[0]
        with tempfile.TemporaryDirectory() as tmp:
            proc = run(["run", os.path.join(ROOT, "cases", "smoke", "small_wet_bed.toml"), "--out", tmp, "--quiet",
                        "--threads", "1", "--set", "run.duration=0.02", "--set", "analysis.average=[0.01,0.02]"])
            self.assertEqual(proc.returncode, 0, proc.stderr)
            rep = run(["report", "--json", os.path.join(tmp, "small_wet_bed.h5")])
            self.assertEqual(rep.returncode, 0, rep.stderr)
            after = json.loads(rep.stdout)[0]
        run_only = {"file", "wall_seconds", "particle_steps_per_second"}
        for key, value in before.items():
            self.assertIn(key, after)
            if key in run_only:
                continue
            if isinstance(value, float):
                self.assertAlmostEqual(after[key], value, delta=1e-8 * abs(value), msg=key)
            else:
                self.assertEqual(after[key], value, key)
        self.assertIn("pressure_drop_std_err", after)  # and the new figures beside them


def script_on_reports(script, reports):
    """Runs scripts/SCRIPT on made-up report files: each (prefix, objects) becomes a JSON file,
    passed as the argument PREFIX + path (a prefix ending in a letter is an option before it)."""
    with tempfile.TemporaryDirectory() as tmp:
        args = []
        for k, (prefix, body) in enumerate(reports):
            path = os.path.join(tmp, f"report{k}.json")
            with open(path, "w") as f:
                json.dump(body, f)
            args += [prefix, path] if prefix[-1:].isalpha() else [prefix + path]
        return subprocess.run([sys.executable, os.path.join(ROOT, "scripts", script)] + args,
                              capture_output=True, text=True, timeout=60)


class PaperTable(unittest.TestCase):
    """scripts/paper_table.py sets report figures beside the paper's: on a made-up report
    whose numbers are chosen against the paper's, each verdict is the one the rule gives
    (within two errors agrees; the seed spread stands in for a missing error)."""

    def table(self, runs):
        """paper_table.py's rows for these report objects, by (figure, case)."""
        with tempfile.TemporaryDirectory() as tmp:
            path = os.path.join(tmp, "paper.json")
            with open(path, "w") as f:
                json.dump(runs, f)
            proc = subprocess.run([sys.executable, os.path.join(ROOT, "scripts", "paper_table.py"), path],
                                  capture_output=True, text=True, timeout=60)
        self.assertEqual(proc.returncode, 0, proc.stderr)
        return {tuple(c.strip() for c in line.split("|")[1:3]): line for line in proc.stdout.splitlines()}

    def test_verdicts_of_a_made_up_study(self):
        nan = float("nan")
        wet = {"wet_1e-5": (31.0, 1.0, 0.64, 0.91, -0.2), "wet_1e-4": (45.0, 1.0, 0.66, 0.93, 0.02),
               "wet_1e-3": (50.0, 2.0, 0.50, -0.8, 0.0)}
        runs = [{"name": c, "pressure_drop_std": s, "pressure_drop_std_err": e, "u_mf": u, "u_mf_err": nan,
                 "profile_symmetry": sym, "vz_centre_minus_wall": core, "mixing_time": 3.0}
                for c, (s, e, u, sym, core) in wet.items()]
        runs += [{"name": "dry_u0.9", "theta_zz_mean": 0.04, "mixing_time": 2.4, "dominant_frequency_long": 3.3,
                  "dominant_frequency_long_err": 0.5},
                 {"name": "dry_u0.6", "theta_zz_mean": 0.01}]
        seeds = [{"name": "wet_1e-4", "mixing_time": 3.2, "pressure_drop_std": 49.0}]
        proc = script_on_reports("paper_table.py", [("", runs), ("--seeds", seeds)])
        self.assertEqual(proc.returncode, 0, proc.stderr)
        rows = {tuple(c.strip() for c in line.split("|")[1:3]): line for line in proc.stdout.splitlines()}
        std = "pressure-drop std (Pa)"
        self.assertIn("agrees (-0.1, 0.1 errors)", rows[(std, "wet_1e-5")])
        self.assertIn("differs by +6.6 (+17 %, 2.2 errors)", rows[(std, "wet_1e-4")])
        self.assertIn("differs by +5.7", rows[(std, "wet_1e-3")])  # 2.9 errors
        self.assertIn("no error to judge it by", rows[("U_mf (m/s)", "wet_1e-5")])
        # The seed spread |3.0 - 3.2| / sqrt 2 = 0.14 s: 3.0 is 2.1 of it from 3.3.
        self.assertIn("3.00 +- 0.14 (seed spread)", rows[("mixing time (s)", "wet_1e-4")])
        self.assertIn("differs by -0.30", rows[("mixing time (s)", "wet_1e-4")])
        self.assertIn("agrees (+0.06", rows[("dominant frequency, 5 s segments (Hz)", "dry_u0.9")])
        self.assertIn("| none |", rows[("dominant frequency, 5 s segments (Hz)", "wet_1e-4")])
        self.assertIn("4.00", rows[("theta_zz, 0.9 over 0.6 m/s", "dry")])
        self.assertIn("differs", rows[("theta_zz, 0.9 over 0.6 m/s", "dry")])
        shape = "v_z profile shape"
        self.assertIn("no central up-core (centre minus walls -200 mm/s) | differs", rows[(shape, "wet_1e-5")])
        self.assertIn("a central up-core (centre minus walls +20 mm/s) | agrees", rows[(shape, "wet_1e-4")])
        self.assertIn("antisymmetric (mirror correlation -0.80) | agrees", rows[(shape, "wet_1e-3")])
        # A figure with its own error and a seed spread: both in quadrature, hypot(1.0, 2.83).
        self.assertIn("45.0 +- 3.0 (with the seed spread)", rows[(std, "wet_1e-4")])
        self.assertIn("| agrees |", rows[("pressure-drop std rises with V*", "wet")])
        self.assertIn("| differs |", rows[("U_mf falls with V*", "wet")])  # 0.64, 0.66, 0.50

    def test_a_bed_at_rest(self):
        """A run whose pressure drop does not fluctuate (a plug at the lid: 606 Pa, std
        5e-9 Pa) differs as a bed at rest, not by 1e12 errors; a bubbling one is judged."""
        runs = [{"name": "wet_1e-3", "pressure_drop_mean": 606.3, "pressure_drop_std": 5.3e-9,
                 "pressure_drop_std_err": 4.7e-11, "profile_symmetry": 0.3, "vz_centre_minus_wall": 1e-9},
                {"name": "wet_1e-4", "pressure_drop_mean": 180.2, "pressure_drop_std": 49.0,
                 "pressure_drop_std_err": 5.1}]
        rows = self.table(runs)
        std = "pressure-drop std (Pa)"
        self.assertIn("5.3e-09 (round-off) | differs: the bed is at rest", rows[(std, "wet_1e-3")])
        self.assertIn("no motion | differs: the bed is at rest", rows[("v_z profile shape", "wet_1e-3")])
        self.assertIn("differs by +10.6 (+28 %, 2.1 errors)", rows[(std, "wet_1e-4")])

    def test_orderings_over_the_beds_that_move(self):
        """The paper's orderings with V* are judged over the runs that have the figure: a
        bed at rest has no fluctuation to order and a run without U_mf none, and the row
        names what it left out (the study's 0.1 % plug: 32.8 < 49.0, U_mf 0.400 < 0.472)."""
        runs = [{"name": "wet_1e-5", "pressure_drop_mean": 184.0, "pressure_drop_std": 32.8, "u_mf": 0.400},
                {"name": "wet_1e-4", "pressure_drop_mean": 180.2, "pressure_drop_std": 49.0, "u_mf": 0.472},
                {"name": "wet_1e-3", "pressure_drop_mean": 606.3, "pressure_drop_std": 5.3e-9, "u_mf": None}]
        rows = self.table(runs)
        self.assertIn("| 32.8 / 49 / at rest | agrees over the others (1e-3 at rest) |",
                      rows[("pressure-drop std rises with V*", "wet")])
        self.assertIn("| 0.4 / 0.472 / none | differs over the others (1e-3 gives none) |",
                      rows[("U_mf falls with V*", "wet")])


class CompareSteps(unittest.TestCase):
    """scripts/compare_steps.py sets one study beside others: on made-up reports each
    difference is over the two errors in quadrature, beyond 2 marked, and a bed at rest is
    compared by its differences."""

    def test_sigmas_and_a_bed_at_rest(self):
        a = [{"name": "dry", "pressure_drop_std": 13.2, "pressure_drop_std_err": 0.1,
              "bed_height_mean": 38.0, "bed_height_mean_err": 0.3, "mixing_time": 4.3},
             {"name": "plug", "pressure_drop_mean": 606.3, "pressure_drop_mean_err": 1e-9,
              "pressure_drop_std": 0.0, "bed_height_mean": 118.23}]
        b = [{"name": "dry", "pressure_drop_std": 13.5, "pressure_drop_std_err": 0.1,
              "bed_height_mean": 38.1, "bed_height_mean_err": 0.4, "mixing_time": 4.6},
             {"name": "plug", "pressure_drop_mean": 604.4, "pressure_drop_mean_err": 1e-9,
              "pressure_drop_std": 0.0, "bed_height_mean": 118.22}]
        proc = script_on_reports("compare_steps.py", [("A=", a), ("B=", b)])
        self.assertEqual(proc.returncode, 0, proc.stderr)
        rows = {tuple(c.strip() for c in line.split("|")[1:3]): line for line in proc.stdout.splitlines()}
        # (13.5 - 13.2) / hypot(0.1, 0.1) = 2.1: beyond 2; (38.1 - 38.0) / 0.5 = 0.2.
        self.assertIn("| +2.1 **>** |", rows[("dry", "pressure drop std (Pa)")])
        self.assertIn("| +0.2 |", rows[("dry", "bed height (mm)")])
        self.assertIn("| 4.30 | 4.60 | - |", rows[("dry", "mixing time (s)")])  # no error: values only
        self.assertIn("difference -1.90", rows[("plug (at rest)", "pressure drop (Pa)")])
        self.assertNotIn(("plug (at rest)", "pressure drop std (Pa)"), rows)
        self.assertIn("1 of 2 differences with an error beyond 2 sigma.", proc.stdout)
        self.assertNotEqual(script_on_reports("compare_steps.py", [("A=", a)]).returncode, 0)  # one study


class Film(unittest.TestCase):
    """scripts/animate.py renders a run's snapshots as a film: three frames of a
    small wet gas run, as MP4 where ffmpeg is installed and as GIF always."""

    def test_three_frames(self):
        with tempfile.TemporaryDirectory() as tmp:
            proc = run(["run", os.path.join(ROOT, "cases", "smoke", "small_wet_bed.toml"), "--out", tmp, "--quiet",
                        "--set", "run.duration=0.01", "--set", "output.snapshot_interval=0.005"])
            self.assertEqual(proc.returncode, 0, proc.stderr)
            script = os.path.join(ROOT, "scripts", "animate.py")
            h5 = os.path.join(tmp, "small_wet_bed.h5")
            films = [("bed.gif", b"GIF89a", 0)]
            if shutil.which("ffmpeg"):
                films.append(("bed.mp4", b"ftyp", 4))
            for name, magic, at in films:
                out = os.path.join(tmp, name)
                p = subprocess.run(["/usr/bin/python3", script, h5, "-o", out, "--dpi", "50"],
                                   capture_output=True, text=True, timeout=300)
                self.assertEqual(p.returncode, 0, p.stderr)
                self.assertIn("animate: 3 frames", p.stdout)
                with open(out, "rb") as f:
                    head = f.read(16)
                self.assertEqual(head[at:at + len(magic)], magic, name)
                self.assertGreater(os.path.getsize(out), 2000, name)


class SensitivityTable(unittest.TestCase):
    """scripts/sensitivity.py on a small run: the table row and the JSON record, each figure
    with the spread of the window's halves."""

    def test_table_and_json(self):
        with tempfile.TemporaryDirectory() as tmp:
            proc = run(["run", os.path.join(ROOT, "cases", "smoke", "small_wet_bed.toml"), "--out", tmp, "--quiet",
                        "--set", "run.duration=0.04", "--set", "output.snapshot_interval=0.002",
                        "--set", "analysis.average=[0.0,0.04]"])
            self.assertEqual(proc.returncode, 0, proc.stderr)
            out = os.path.join(tmp, "s.json")
            p = subprocess.run(["/usr/bin/python3", os.path.join(ROOT, "scripts", "sensitivity.py"),
                                "small=" + os.path.join(tmp, "small_wet_bed.h5"), "--json", out],
                               capture_output=True, text=True, timeout=300)
            self.assertEqual(p.returncode, 0, p.stderr)
            self.assertRegex(p.stdout, r"\| small \| 0-0.04 \| [0-9.]+ ± [0-9.]+ \|")
            with open(out) as f:
                r = json.load(f)[0]
            with h5py.File(os.path.join(tmp, "small_wet_bed.h5"), "r") as f:
                dp = f["timeseries/pressure_drop"][:]
            # The whole window's pressure std is the series' own (every record in 0-0.04 s).
            self.assertAlmostEqual(r["pressure_drop_std"][0], float(np.std(dp, ddof=1)), delta=1e-9)
            self.assertEqual(r["snapshot_frames"], 21)
            self.assertEqual(len(r["vz_20mm"]), 10)  # the smoke box is 20 mm wide: 2 mm bins
            self.assertEqual(len(r["odd_mode_blocks"]), 0)  # no whole 1 s block in 40 ms


class GasCflLimit(unittest.TestCase):
    """A gas step longer than gas.max_cfl allows is solved in sub-steps, counted and said."""

    def test_substeps_counted_and_reported(self):
        with tempfile.TemporaryDirectory() as tmp:
            case = os.path.join(tmp, "bed.toml")
            with open(case, "w") as f:
                f.write(SMALL_WET_BED)
            # ~1 m/s through the loose bed on 5 mm cells: CFL ~0.4 for 2 ms gas steps.
            proc = run(["run", case, "--out", tmp, "--set", "gas.dt=2e-3", "--set", "gas.max_cfl=0.2",
                        "--set", "run.duration=0.02",
                        "--set", "analysis.average=[0.01,0.02]"])
            self.assertEqual(proc.returncode, 0, proc.stderr)
            self.assertRegex(proc.stdout, r"gas CFL limit +10 of 10 gas steps split into sub-steps")
            with h5py.File(os.path.join(tmp, "bed.h5"), "r") as f:
                ts = f["timeseries"]
                self.assertEqual(ts["gas_cfl_substepped"][-1], 10)
                self.assertGreaterEqual(ts["gas_solves"][-1], 30)
                # The count is set from a step's start velocities, which rise ~2 % a step.
                self.assertLessEqual(ts["gas_cfl"][1:].max(), 0.2 * 1.05)
                self.assertLess(ts["mass_residual"][:].max(), 1e-12)
                self.assertLess(ts["drag_imbalance"][:].max(), 1e-12)


class Sweep(unittest.TestCase):
    """`wetbed sweep` over two liquid contents (a 500-particle bed, 0.1 s, so that the
    sanitizer build runs it too), every analysis in each run file, resumed
    without rerunning, and `wetbed report` over the results."""

    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory()
        case = os.path.join(cls.tmp.name, "bed.toml")
        with open(case, "w") as f:
            f.write(SMALL_WET_BED)
        cls.sweep = os.path.join(cls.tmp.name, "liquid.sweep.toml")
        with open(cls.sweep, "w") as f:
            f.write('[sweep]\ncase = "bed.toml"\nkey = "liquid.relative_volume"\n'
                    'values = [1e-5, 1e-3]\nout = "out"\n')
        cls.out = os.path.join(cls.tmp.name, "out")
        cls.start = time.time()
        cls.proc = run(["sweep", cls.sweep, "--jobs", "2"])
        cls.seconds = time.time() - cls.start
        cls.names = ["bed-relative_volume-1e-05", "bed-relative_volume-0.001"]

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def h5(self, name):
        return os.path.join(self.out, name, name + ".h5")

    def test_every_run_holds_every_analysis(self):
        self.assertEqual(self.proc.returncode, 0, self.proc.stderr + self.proc.stdout)
        with open(os.path.join(self.out, "sweep.json")) as f:
            listing = json.load(f)
        self.assertEqual([r["status"] for r in listing["runs"]], ["completed", "completed"])
        for name, vstar in zip(self.names, [1e-5, 1e-3]):
            with h5py.File(self.h5(name), "r") as f:
                toml = f["case"].attrs["toml"]
                toml = toml.decode() if isinstance(toml, bytes) else toml
                value = re.search(r"^relative_volume = (\S+)$", toml, re.M).group(1)
                self.assertEqual(float(value), vstar)
                a = f["analysis"]
                for key in ["pressure_drop_mean", "pressure_drop_std", "bed_height_mean",
                            "dominant_frequency", "mixing_final", "mixing_time", "u_mf"]:
                    self.assertIn(key, a.attrs, key)
                self.assertGreater(a.attrs["pressure_drop_mean"], 0.0)
                self.assertEqual(a.attrs["window_frames"], 51)  # 0.05..0.1 s every 1 ms
                self.assertEqual(a["profiles/vz"].shape, (3, 10))  # 3 heights, 2 mm bins
                self.assertEqual(a["profiles/theta"].shape, (3, 10))
                self.assertEqual(a["map/vz"].shape, (30, 10))
                # Every particle is in the map once per frame.
                self.assertAlmostEqual(float(a["map/count"][:].sum()), 500.0, places=6)
                self.assertGreater(a["spectrum/frequency"].shape[0], 2)
                m = f["timeseries/mixing_index"][:]
                self.assertEqual(m.shape, f["timeseries/time"].shape)
                # Tagged by the median height at t = 0: segregated, M near 0.
                self.assertLess(m[0], 0.2)
                self.assertEqual(int(f["particles/tag"][:].sum()), 250)

    def test_resumed_sweep_runs_nothing_again(self):
        self.assertEqual(self.proc.returncode, 0, self.proc.stderr)
        before = [os.path.getmtime(self.h5(n)) for n in self.names]
        again = run(["sweep", self.sweep])
        self.assertEqual(again.returncode, 0, again.stderr)
        self.assertIn("2 done earlier", again.stdout)
        self.assertEqual(before, [os.path.getmtime(self.h5(n)) for n in self.names])

    def test_runs_by_another_build_are_run_again(self):
        # A run completed by another build of wetbed is run again, unless asked to keep it
        # (--keep-other-builds). In place (a run's resolved case names its directory); the
        # run done again ends as it was, by this build.
        self.assertEqual(self.proc.returncode, 0, self.proc.stderr)
        summary = os.path.join(self.out, self.names[0], self.names[0] + ".summary.json")
        with open(summary) as f:
            original = f.read()
        data = json.loads(original)
        this_build = data["engine"]

        def restore():
            with open(summary, "w") as f:
                f.write(original)
        self.addCleanup(restore)  # whatever happens below, the fixture's summary as it was
        self.assertRegex(this_build, r"^\d+\.\d+\.\d+ exe:[0-9a-f]{16}$")
        with h5py.File(self.h5(self.names[0]), "r") as f:
            build = f.attrs["wetbed_build"]
            self.assertEqual(build.decode() if isinstance(build, bytes) else build, this_build)
        data["engine"] = "0.0.1 exe:0000000000000000"
        with open(summary, "w") as f:
            json.dump(data, f, indent=2)
        kept = run(["sweep", self.sweep, "--keep-other-builds"])
        self.assertEqual(kept.returncode, 0, kept.stderr)
        self.assertIn("2 done earlier", kept.stdout)
        self.assertNotIn("another build", kept.stdout)
        again = run(["sweep", self.sweep])
        self.assertEqual(again.returncode, 0, again.stderr)
        self.assertIn("1 done earlier", again.stdout)
        self.assertIn(self.names[0] + ": completed earlier by another build of wetbed "
                      "(0.0.1 exe:0000000000000000", again.stdout)
        with open(summary) as f:
            self.assertEqual(json.load(f)["engine"], this_build)

    def test_report_side_by_side_and_json(self):
        self.assertEqual(self.proc.returncode, 0, self.proc.stderr)
        files = [self.h5(n) for n in self.names]
        table = run(["report"] + files)
        self.assertEqual(table.returncode, 0, table.stderr)
        for label in ["pressure drop (Pa)", "dominant frequency (Hz)", "final mixing index",
                      "mixing time (s)", "bed height (mm)"]:
            self.assertIn(label, table.stdout)
        out = run(["report", "--json"] + files)
        self.assertEqual(out.returncode, 0, out.stderr)
        rows = json.loads(out.stdout)
        self.assertEqual([r["name"] for r in rows], self.names)
        self.assertEqual([r["relative_volume"] for r in rows], [1e-5, 1e-3])
        for r in rows:
            self.assertTrue(r["analysis"])
            self.assertGreater(r["pressure_drop_mean"], 0.0)
        bad = run(["report", os.path.join(self.tmp.name, "bed.toml")])
        self.assertEqual(bad.returncode, 2)
        self.assertIn("bed.toml", bad.stderr)

    def test_report_of_a_finished_run_recomputes_its_analysis_to_the_bit(self):
        # The report takes the windowed figures from the time series with its own build: for
        # a run of the same build they must be the run's /analysis, errors included.
        self.assertEqual(self.proc.returncode, 0, self.proc.stderr)
        out = run(["report", "--json"] + [self.h5(n) for n in self.names])
        self.assertEqual(out.returncode, 0, out.stderr)
        rows = json.loads(out.stdout)
        for name, row in zip(self.names, rows):
            self.assertFalse(row["from_series"])
            with h5py.File(self.h5(name), "r") as f:
                a = f["analysis"].attrs
                for k in ["pressure_drop_mean", "pressure_drop_std", "pressure_drop_std_err",
                          "face_pressure_drop_std_err", "dominant_frequency", "dominant_frequency_err",
                          "mixing_final", "mixing_final_err", "mixing_time"]:
                    v = float(a[k])
                    if math.isnan(v):  # JSON's null
                        self.assertIsNone(row[k], f"{name} {k}")
                        continue
                    # Equal up to the JSON's 9 significant digits.
                    self.assertAlmostEqual(row[k], v, delta=1e-8 * max(1e-3, abs(v)), msg=f"{name} {k}")
        # An older build's /analysis (here: an error it wrote otherwise) gives way to the series.
        older = os.path.join(self.tmp.name, "older.h5")
        shutil.copy(self.h5(self.names[0]), older)
        with h5py.File(older, "a") as f:
            f["analysis"].attrs["pressure_drop_std_err"] = 12345.0
        row = json.loads(run(["report", "--json", older]).stdout)[0]
        self.assertAlmostEqual(row["pressure_drop_std_err"], rows[0]["pressure_drop_std_err"], delta=1e-12)
        # U_mf too is fitted anew from the records: made into a ramp from 0.9 to 0 m/s over
        # the run's 0.1 s with a knee dp = min(372 U, 186) Pa (U_mf 0.5 m/s), the report
        # finds it where the run's own /analysis had none, and the time the schedule passes
        # it: (0.9 - 0.5) / 0.9 x 0.1 s.
        with h5py.File(older, "a") as f:
            toml = f["case"].attrs["toml"]
            toml = toml.decode() if isinstance(toml, bytes) else toml
            toml, n = re.subn(r"^(inflow|superficial_velocity) = .*$", "inflow = [[0.0, 0.9], [0.1, 0.0]]",
                              toml, count=1, flags=re.M)
            self.assertEqual(n, 1)
            f["case"].attrs["toml"] = toml
            t = f["timeseries/time"][:]
            u = 0.9 * (1.0 - t / 0.1)
            f["timeseries/superficial_velocity"][:] = u
            f["timeseries/pressure_drop"][:] = [min(372.0 * v, 186.0) + (1.0 if k % 2 else -1.0)
                                                for k, v in enumerate(u)]
            self.assertTrue(math.isnan(float(f["analysis"].attrs["u_mf"])))
        row = json.loads(run(["report", "--json", older]).stdout)[0]
        self.assertAlmostEqual(row["u_mf"], 0.5, delta=0.01)
        self.assertAlmostEqual(row["defluidisation_time"], 0.4 / 0.9 * 0.1, delta=0.002)

    def test_report_of_an_unfinished_run_from_its_time_series(self):
        # A run killed before its end has no /analysis; the report computes the same
        # window figures from the time series, so they must equal the observer's.
        self.assertEqual(self.proc.returncode, 0, self.proc.stderr)
        import shutil
        cut = os.path.join(self.tmp.name, "unfinished.h5")
        shutil.copy(self.h5(self.names[0]), cut)
        with h5py.File(cut, "a") as f:
            expected = {k: float(f["analysis"].attrs[k]) for k in
                        ["pressure_drop_mean", "pressure_drop_std", "bed_height_mean",
                         "dominant_frequency", "mixing_final"]}
            expected["bed_height_mean"] *= 1e3  # the report's unit is mm
            del f["analysis"]
            del f["summary"]
        out = run(["report", "--json", cut])
        self.assertEqual(out.returncode, 0, out.stderr)
        row = json.loads(out.stdout)[0]
        self.assertEqual(row["status"], "unfinished")
        self.assertTrue(row["from_series"])
        for k, v in expected.items():
            # Equal up to the JSON's 9 significant digits.
            self.assertAlmostEqual(row[k], v, delta=1e-8 * max(1e-3, abs(v)), msg=k)
        table = run(["report", cut])
        self.assertIn("from the time series so far", table.stdout)

    def test_bad_sweep_refused_naming_file_and_key(self):
        bad = os.path.join(self.tmp.name, "bad.sweep.toml")
        with open(bad, "w") as f:
            f.write('[sweep]\ncase = "bed.toml"\nkey = "liquid.relative_volume"\n'
                    'values = [1e-4, 2.0]\nout = "bad"\n')
        proc = run(["sweep", bad])
        self.assertEqual(proc.returncode, 2)
        self.assertIn("liquid.relative_volume", proc.stderr)
        self.assertIn("bed-relative_volume-2.0", proc.stderr)

    def test_named_runs_of_one_case(self):
        """sweep.runs: one case under named sets of overrides (the sensitivity study's
        form), each run in <out>/<name>/<name>.h5 with its own overrides."""
        named = os.path.join(self.tmp.name, "named.sweep.toml")
        with open(named, "w") as f:
            f.write('[sweep]\ncase = "bed.toml"\nout = "named"\nset = ["run.duration=0.004"]\n'
                    'runs = [{name = "base"}, {name = "thin", set = ["liquid.viscosity=1e-4"]}]\n')
        proc = run(["sweep", named, "--jobs", "2", "--quiet"])
        self.assertEqual(proc.returncode, 0, proc.stderr)
        for name, mu in (("base", 1e-3), ("thin", 1e-4)):
            with h5py.File(os.path.join(self.tmp.name, "named", name, name + ".h5"), "r") as f:
                text = f["case"].attrs["toml"]
                case = tomllib.loads(text.decode() if isinstance(text, bytes) else text)
                self.assertEqual(case["liquid"]["viscosity"], mu)
                self.assertAlmostEqual(float(f["summary"].attrs["time"]), 0.004, places=9)
        with open(named, "w") as f:
            f.write('[sweep]\ncase = "bed.toml"\nout = "named"\n'
                    'runs = [{name = "a b"}, {name = "c", set = [1]}, {name = "d", sett = []}, {name = ".."}]\n')
        bad = run(["sweep", named])
        self.assertEqual(bad.returncode, 2)
        self.assertIn("sweep.runs: element 0 needs a name", bad.stderr)
        self.assertIn("run c: set must be an array", bad.stderr)
        self.assertIn("run d: unknown key sett", bad.stderr)
        self.assertIn("sweep.runs: element 3 needs a name", bad.stderr)  # not outside the sweep's folder


    def test_a_run_left_alone_takes_the_finished_runs_threads(self):
        """Two runs on two cores, one at a time each on one thread; once the short one is
        done the long one goes on with both threads (its summary says 2), and its bytes are
        those of the same run on one thread throughout."""
        sweep = os.path.join(self.tmp.name, "share.sweep.toml")
        with open(sweep, "w") as f:
            f.write('[sweep]\ncase = "bed.toml"\nout = "share"\n'
                    'runs = [{name = "short", set = ["run.duration=0.002"]}, {name = "long"}]\n')
        proc = run(["sweep", sweep, "--jobs", "2", "--threads", "2", "--quiet"])
        self.assertEqual(proc.returncode, 0, proc.stderr)
        threads = {}
        for name in ("short", "long"):
            with open(os.path.join(self.tmp.name, "share", name, name + ".summary.json")) as f:
                summary = json.load(f)
                threads[name] = (summary["threads_start"], summary["threads"])
        self.assertEqual(threads, {"short": (1, 1), "long": (1, 2)})
        alone = os.path.join(self.tmp.name, "alone")
        single = run(["run", os.path.join(self.tmp.name, "bed.toml"), "--out", alone, "--threads", "1", "--quiet"])
        self.assertEqual(single.returncode, 0, single.stderr)
        with h5py.File(os.path.join(self.tmp.name, "share", "long", "long.h5"), "r") as a, \
                h5py.File(os.path.join(alone, "bed.h5"), "r") as b:
            for field in ("position", "velocity"):
                x, y = a["snapshots/" + field][-1], b["snapshots/" + field][-1]
                self.assertEqual(x.tobytes(), y.tobytes(), field)


class CompareBaseline(unittest.TestCase):
    """bench/compare.py --update with --filter replaces only the benchmarks the filtered run
    has in the suite's baseline and keeps the others (a whole-suite baseline is hours of
    the machine; one benchmark's is minutes)."""

    def test_a_filtered_update_keeps_the_rest(self):
        def bench(name, t):
            return {"name": name + "_median", "run_name": name, "aggregate_name": "median", "real_time": t,
                    "time_unit": "ms", "run_type": "aggregate"}
        with tempfile.TemporaryDirectory() as tmp:
            base = {"context": {"date": "old"}, "benchmarks": [bench("BM_A", 1.0), bench("BM_Fluidised/dry", 9.0)]}
            new = {"context": {"date": "new"}, "benchmarks": [bench("BM_Fluidised/dry", 5.0),
                                                               bench("BM_Fluidised/wet_1e4", 7.0)]}
            with open(os.path.join(tmp, "gas.json"), "w") as f:
                json.dump(base, f)
            with open(os.path.join(tmp, "new.json"), "w") as f:
                json.dump(new, f)
            proc = subprocess.run([sys.executable, os.path.join(ROOT, "bench", "compare.py"), "--suite", "gas",
                                   "--new", os.path.join(tmp, "new.json"), "--filter", "BM_Fluidised", "--update",
                                   "--baseline-dir", tmp], capture_output=True, text=True, timeout=60)
            self.assertEqual(proc.returncode, 0, proc.stderr)
            with open(os.path.join(tmp, "gas.json")) as f:
                merged = json.load(f)
        times = {b["run_name"]: (b["real_time"], b.get("baseline_date")) for b in merged["benchmarks"]}
        self.assertEqual(times, {"BM_A": (1.0, None), "BM_Fluidised/dry": (5.0, "new"),
                                 "BM_Fluidised/wet_1e4": (7.0, "new")})


class StudyEstimate(unittest.TestCase):
    """bench/study_estimate.py: the study's wall time from made-up bed rates whose answer is
    known by hand."""

    def estimate(self, rates, aggregates=False):
        def entries(name, r):
            if not aggregates:
                return [{"name": name, "bed_s_per_s": r}]
            # compare.py's form: aggregates only, the median the one to read.
            return [{"name": f"{name}_{a}", "run_name": name, "run_type": "aggregate", "aggregate_name": a,
                     "bed_s_per_s": v} for a, v in (("mean", 9.0), ("median", r), ("stddev", 1.0))]
        with tempfile.TemporaryDirectory() as tmp:
            path = os.path.join(tmp, "fluid.json")
            with open(path, "w") as f:
                json.dump({"benchmarks": [e for bed, pair in rates.items() for t, r in zip((1, 2), pair)
                                          for e in entries(f"BM_Fluidised/{bed}/threads:{t}", r)]}, f)
            proc = subprocess.run([sys.executable, os.path.join(ROOT, "bench", "study_estimate.py"), path],
                                  capture_output=True, text=True)
        self.assertEqual(proc.returncode, 0, proc.stderr)
        one = float(re.search(r"one case at a time on 2 threads: ([\d.]+) h", proc.stdout).group(1))
        two = float(re.search(r"\(--jobs 2\): ([\d.]+) h", proc.stdout).group(1))
        return one, two

    def test_wall_times_of_both_ways(self):
        # Threads that scale perfectly: both ways take the same time, 15 + 15 + 3 x 25 bed s
        # at 2 x 1e-3 bed s per wall s = 14.58 h.
        one, two = self.estimate({b: (1e-3, 2e-3) for b in ("dry", "wet_1e5", "wet_1e4", "wet_1e3")})
        self.assertAlmostEqual(one, 105.0 / 2e-3 / 3600, places=2)
        self.assertAlmostEqual(two, one, places=2)
        # No gain from a second thread (a wet case takes 25 ks, a dry one 15 ks on one or two),
        # in paper.sweep.toml's order: worker A takes wet_1e-3 (0-25 ks), then wet_1e-5
        # (25-50 ks); worker B wet_1e-4 (0-25 ks), dry_u0.6 (25-40 ks), then dry_u0.9
        # (40-55 ks), alone on both threads from 50 ks, which help nothing: 55 ks, against
        # 105 ks one at a time.
        one, two = self.estimate({"dry": (1e-3, 1e-3), "wet_1e5": (1e-3, 1e-3), "wet_1e4": (1e-3, 1e-3),
                                  "wet_1e3": (1e-3, 1e-3)})
        self.assertAlmostEqual(one, 105.0 / 1e-3 / 3600, places=1)
        self.assertAlmostEqual(two, 55.0 / 1e-3 / 3600, places=1)

    def test_a_baseline_of_aggregates(self):
        # bench/compare.py keeps aggregates only: their medians are the rates.
        rates = {b: (1e-3, 2e-3) for b in ("dry", "wet_1e5", "wet_1e4", "wet_1e3")}
        self.assertEqual(self.estimate(rates, aggregates=True), self.estimate(rates))

class Convergence(unittest.TestCase):
    """`wetbed convergence` over the time step of the wet sphere-wall impact."""

    CASE = os.path.join(ROOT, "cases", "convergence", "wet_drop.toml")

    def test_table_json_and_errors(self):
        with tempfile.TemporaryDirectory() as tmp:
            proc = run(["convergence", self.CASE, "--vary", "dt=2.5e-7,1e-6,4e-6", "--out", tmp,
                        "--threads", "1"])
            self.assertEqual(proc.returncode, 0, proc.stderr)
            self.assertIn("reference run.dt = 2.5e-7", proc.stdout)
            with open(os.path.join(tmp, "convergence.json")) as f:
                t = json.load(f)
            self.assertEqual([r["setting"] for r in t["runs"]], ["2.5e-7", "1e-6", "4e-6"])
            ref, mid, coarse = t["runs"]
            # The sphere rebounds (it breaks free of the floor bridge): upward at the end.
            self.assertGreater(ref["final_vz_particle_0"], 0.1)
            # The rebound velocity converges: the coarsest step (t_c/19) is within 1e-3 m/s
            # (0.7 %) of the reference and the finer step closer than the coarsest.
            self.assertLess(coarse["final_vz_particle_0_error"], 1e-3)
            self.assertLess(mid["final_vz_particle_0_error"], coarse["final_vz_particle_0_error"])
            self.assertTrue(os.path.exists(os.path.join(tmp, "convergence.csv")))

    def test_bed_noise_fitted_order_and_reuse(self):
        """A small wet bed over gas.dt: the pressure drop's sampling noise is reported, a
        fitted order is written, and running the study again reuses its completed runs."""
        with tempfile.TemporaryDirectory() as tmp:
            case = os.path.join(tmp, "bed.toml")
            with open(case, "w") as f:
                f.write(SMALL_WET_BED)
            args = ["convergence", case, "--vary", "gas.dt=2.5e-5,5e-5,1e-4", "--out",
                    os.path.join(tmp, "study"), "--set", "run.dt=2.5e-6", "--threads", "2"]
            first = run(args)
            self.assertEqual(first.returncode, 0, first.stderr)
            with open(os.path.join(tmp, "study", "convergence.json")) as f:
                t = json.load(f)
            ref, mid, coarse = t["runs"]
            self.assertGreater(ref["pressure_drop_mean_standard_error"], 0.0)
            # Noise of a difference: twice the quadrature sum of two standard errors.
            self.assertAlmostEqual(
                mid["pressure_drop_mean_noise"],
                2 * np.hypot(ref["pressure_drop_mean_standard_error"],
                             mid["pressure_drop_mean_standard_error"]), delta=1e-6)
            self.assertIn("pressure_drop_mean", t["fitted_order"])
            # Every windowed figure with a standard error has a noise, and the verdict lists
            # exactly the figures whose difference exceeds theirs.
            for name in ("pressure_drop_std", "bed_height_mean", "dominant_frequency", "mixing_final"):
                self.assertAlmostEqual(
                    coarse[name + "_noise"],
                    2 * np.hypot(ref[name + "_standard_error"], coarse[name + "_standard_error"]),
                    delta=1e-9 * coarse[name + "_noise"])
            for r in (mid, coarse):
                beyond = [k[:-6] for k in r if k.endswith("_noise") and k not in ("within_noise", "beyond_noise")
                          and r[k] is not None and r[k[:-6] + "_error"] > r[k]]
                self.assertEqual(sorted(r["beyond_noise"]), sorted(beyond))
                self.assertEqual(r["within_noise"], not beyond)
            self.assertNotIn("within_noise", ref)
            self.assertIn("within the noise on every figure" if mid["within_noise"] else "beyond the noise",
                          first.stdout)
            self.assertFalse(any(r["done_earlier"] for r in t["runs"]))
            second = run(args)
            self.assertEqual(second.returncode, 0, second.stderr)
            self.assertEqual(second.stderr.count("done earlier"), 3, second.stderr)
            with open(os.path.join(tmp, "study", "convergence.json")) as f:
                again = json.load(f)
            self.assertTrue(all(r["done_earlier"] for r in again["runs"]))
            for a, b in zip(t["runs"], again["runs"]):
                self.assertEqual(a["pressure_drop_mean"], b["pressure_drop_mean"])

    def test_needs_three_values(self):
        proc = run(["convergence", self.CASE, "--vary", "dt=1e-6,2e-6"])
        self.assertEqual(proc.returncode, 2)
        self.assertIn("at least three values", proc.stderr)


if __name__ == "__main__":
    ap = argparse.ArgumentParser()
    ap.add_argument("--wetbed", required=True)
    args, rest = ap.parse_known_args()
    WETBED = os.path.abspath(args.wetbed)
    unittest.main(argv=[sys.argv[0]] + rest, verbosity=2)
