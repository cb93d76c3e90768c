#!/usr/bin/env python3
"""The sensitivity table of the wet Müller bed (docs/results.md): what each
choice of the unstated liquid parameters moves, against the sampling noise.

    /usr/bin/python3 scripts/sensitivity.py LABEL=RUN.h5 [LABEL=RUN.h5 ...] [--json OUT]
        [--window T0 T1]

Each run's figures are computed over its analysis window (or --window) and over the two
halves of it; a figure's error is the standard error of the mean of its two half-window
values, |a - b|/2 (for the dominant frequency at least half a bin, as `wetbed report`):
  dp_std        pressure-drop standard deviation, Pa (MODEL.md 7.1)
  f_dom         dominant frequency of the pressure drop, Welch with 2 s Hann segments, Hz
  h_bed         bed height mean, mm (7.2)
  mix_t         mixing time: the first reaching 95 % of the window's mean M, s (7.4); one
                value per run (no error: its spread is the seed spread)
  cw_10/20/30   v_z in the centre (the 6 bins within 6 mm of x = 22 mm) minus v_z at the
                walls (the 2 bins within 4 mm of each wall) at 10/20/30 mm, mm/s (7.6):
                > 0 is the dry bed's central up-core, < 0 the reversed circulation
  asym_10/...   the antisymmetric part of the profile, mean over x of |v(x) - v(L - x)|/2,
                mm/s: small against |cw| for a symmetric profile
  odd mode      per 1 s block of the window, the mean over x of v_z(x) sign(x - L/2) in the
                slab 5-35 mm, mm/s: a one-sided circulation (up on one side, down on the
                other) and how it wanders; its sign flipping between blocks means the
                window is too short to tell a symmetric bed from an antisymmetric one
The v_z profiles come from the run's snapshots (2 mm slabs, 2 mm bins across x, averaged
over y; every frame's bin means averaged over the frames, eq. 26-27), so runs for this
table are made with output.snapshot_interval = 0.02 s. Needs Debian's python3-h5py.
"""
import argparse
import json
import math
import tomllib

import h5py
import numpy as np

HEIGHTS = (0.010, 0.020, 0.030)
SLAB = 2e-3
BIN = 2e-3


def welch_dominant(x, dt, seconds):
    """The dominant frequency of Welch's estimate as the engine makes it (Hann segments
    overlapping by half, the whole series' mean removed); and the bin width."""
    n = len(x)
    m = int(min(max(4, round(seconds / dt)), n))
    w = 0.5 - 0.5 * np.cos(2.0 * np.pi * np.arange(m) / m)
    x = np.asarray(x) - np.mean(x)
    power = np.zeros(m // 2 + 1)
    for start in range(0, n - m + 1, max(1, m // 2)):
        power += np.abs(np.fft.rfft(x[start:start + m] * w)) ** 2
    k = 1 + int(np.argmax(power[1:]))
    return k / (m * dt), 1.0 / (m * dt)


def halves(values, figure):
    """The figure of the whole and the error |a - b|/2 of its two halves."""
    h = len(values) // 2
    whole = figure(values)
    a, b = figure(values[:h]), figure(values[h:])
    return whole, 0.5 * abs(a - b)


class Run:
    def __init__(self, label, path, window):
        self.label, self.path = label, path
        with h5py.File(path, "r", swmr=True) as f:
            text = f["case"].attrs["toml"]
            case = tomllib.loads(text.decode() if isinstance(text, bytes) else str(text))
            self.box = case["box"]["size"]
            t0, t1 = window or case.get("analysis", {}).get("average", [5.0, 15.0])
            ts = f["timeseries"]
            # A run still going may hold one more value in a column than in its time
            # index (the time grows last): every column is cut to the index.
            t = ts["time"][:]
            n = len(t)
            self.end = float(t[-1])
            t1 = min(t1, self.end)
            self.window = (t0, t1)
            dt = t[1] - t[0]
            sel = (t >= t0 - 0.5 * dt) & (t <= t1 + 0.5 * dt)
            dp = ts["pressure_drop"][:n][sel]
            self.frames = int(sel.sum())
            self.dp_std = halves(dp, lambda v: float(np.std(v, ddof=1)))
            self.dp_mean = float(np.mean(dp))
            f_whole, bin_width = welch_dominant(dp, dt, 2.0)
            _, f_err = halves(dp, lambda v: welch_dominant(v, dt, 2.0)[0])
            self.f_dom = (f_whole, max(f_err, 0.5 * bin_width))
            self.h_bed = halves(1e3 * ts["bed_height"][:n][sel], lambda v: float(np.mean(v)))
            m = ts["mixing_index"][:n]
            plateau = float(np.mean(m[sel]))
            reached = np.nonzero(m >= 0.95 * plateau)[0]
            self.mix_final = plateau
            self.mix_t = float(t[reached[0]]) if plateau - m[0] >= 0.5 and len(reached) else math.nan
            snap_t = f["snapshots/time"][:]
            frames = np.nonzero((snap_t >= t0 - 1e-9) & (snap_t <= t1 + 1e-9))[0]
            self.snapshot_frames = len(frames)
            h = len(frames) // 2
            self.odd_blocks = self.odd_mode(f, frames, snap_t)
            self.profiles = {}
            parts = [frames, frames[:h], frames[h:]]
            profs = [self.profile(f, p) for p in parts]
            for k, z in enumerate(HEIGHTS):
                key = int(round(z * 1e3))
                cw = [self.centre_minus_wall(p[k]) for p in profs]
                asym = [self.asymmetry(p[k]) for p in profs]
                self.profiles[key] = {
                    "vz": [float(v) for v in profs[0][k]],
                    "cw": (cw[0], 0.5 * abs(cw[1] - cw[2])),
                    "asym": (asym[0], 0.5 * abs(asym[1] - asym[2])),
                }

    def profile(self, f, frames):
        """Per height, the time-averaged v_z in each x bin (mm/s)."""
        nx = max(1, round(self.box[0] / BIN))
        wx = self.box[0] / nx
        sums = [np.zeros(nx) for _ in HEIGHTS]
        counts = [np.zeros(nx) for _ in HEIGHTS]
        pos, vel = f["snapshots/position"], f["snapshots/velocity"]
        for fr in frames:
            x = pos[fr]
            vz = vel[fr][:, 2]
            b = np.clip(np.floor(x[:, 0] / wx).astype(int), 0, nx - 1)
            for k, z in enumerate(HEIGHTS):
                inside = (x[:, 2] >= z - 0.5 * SLAB) & (x[:, 2] < z + 0.5 * SLAB)
                n = np.bincount(b[inside], minlength=nx)
                s = np.bincount(b[inside], weights=vz[inside], minlength=nx)
                occupied = n > 0
                sums[k][occupied] += s[occupied] / n[occupied]
                counts[k][occupied] += 1
        return [1e3 * np.where(c > 0, s / np.maximum(c, 1), np.nan) for s, c in zip(sums, counts)]

    def odd_mode(self, f, frames, snap_t):
        """The one-sided circulation's strength per 1 s block (mm/s)."""
        nx = max(1, round(self.box[0] / BIN))
        xc = (np.arange(nx) + 0.5) * self.box[0] / nx
        odd = np.sign(xc - 0.5 * self.box[0])
        blocks = {}
        pos, vel = f["snapshots/position"], f["snapshots/velocity"]
        for fr in frames:
            x, vz = pos[fr], vel[fr][:, 2]
            inside = (x[:, 2] > 5e-3) & (x[:, 2] < 35e-3)
            b = np.clip(np.floor(x[inside, 0] / (self.box[0] / nx)).astype(int), 0, nx - 1)
            n = np.bincount(b, minlength=nx)
            s = np.bincount(b, weights=vz[inside], minlength=nx)
            v = np.where(n > 0, s / np.maximum(n, 1), 0.0)
            blocks.setdefault(int(np.floor(snap_t[fr] - self.window[0] + 1e-9)), []).append(1e3 * np.mean(v * odd))
        whole = int(np.floor(self.window[1] - self.window[0] + 1e-9))  # whole blocks only
        return [float(np.mean(blocks[k])) for k in sorted(blocks) if k < whole and len(blocks[k]) > 1]

    def centre_minus_wall(self, v):
        nx = len(v)
        x = (np.arange(nx) + 0.5) * self.box[0] / nx
        centre = np.abs(x - 0.5 * self.box[0]) <= 6e-3
        wall = (x <= 4e-3) | (x >= self.box[0] - 4e-3)
        return float(np.nanmean(v[centre]) - np.nanmean(v[wall]))

    @staticmethod
    def asymmetry(v):
        return float(np.nanmean(np.abs(v - v[::-1])) / 2.0)

    def record(self):
        r = {"label": self.label, "file": self.path, "window": list(self.window), "end": self.end,
             "frames": self.frames, "snapshot_frames": self.snapshot_frames,
             "pressure_drop_mean": self.dp_mean, "pressure_drop_std": list(self.dp_std),
             "dominant_frequency": list(self.f_dom), "bed_height_mean_mm": list(self.h_bed),
             "mixing_final": self.mix_final, "mixing_time": self.mix_t, "odd_mode_blocks": self.odd_blocks}
        for key, p in self.profiles.items():
            r[f"centre_minus_wall_{key}mm"] = list(p["cw"])
            r[f"asymmetry_{key}mm"] = list(p["asym"])
            r[f"vz_{key}mm"] = p["vz"]
        return r


def pm(e, fmt="{:.1f}"):
    v, err = e
    if not math.isfinite(v):
        return "-"
    return (fmt + " ± " + fmt).format(v, err)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("runs", nargs="+", help="LABEL=RUN.h5")
    ap.add_argument("--window", nargs=2, type=float, help="T0 T1 (s); default each run's analysis.average")
    ap.add_argument("--json", help="write the figures as JSON here")
    a = ap.parse_args()
    runs = []
    for spec in a.runs:
        label, _, path = spec.partition("=")
        if not path:
            ap.error(f"'{spec}': give LABEL=RUN.h5")
        runs.append(Run(label, path, a.window))
    head = ("| run | window (s) | dp std (Pa) | f_dom (Hz) | bed height (mm) | mixing time (s) | "
            "centre - wall v_z at 10 / 20 / 30 mm (mm/s) | antisymmetric part at 10 / 20 / 30 mm (mm/s) | "
            "odd mode by 1 s block (mm/s) |")
    print(head)
    print("|" + "---|" * head.count(" | ") + "---|")
    for r in runs:
        cw = " / ".join(pm(r.profiles[k]["cw"], "{:.0f}") for k in (10, 20, 30))
        asym = " / ".join(pm(r.profiles[k]["asym"], "{:.0f}") for k in (10, 20, 30))
        mix = f"{r.mix_t:.2f}" if math.isfinite(r.mix_t) else "-"
        print(f"| {r.label} | {r.window[0]:g}-{r.window[1]:g} | {pm(r.dp_std)} | {pm(r.f_dom, '{:.2f}')} | "
              f"{pm(r.h_bed)} | {mix} | {cw} | {asym} | {' '.join(f'{v:+.0f}' for v in r.odd_blocks)} |")
    if a.json:
        with open(a.json, "w") as out:
            json.dump([r.record() for r in runs], out, indent=1)
            out.write("\n")


if __name__ == "__main__":
    main()
