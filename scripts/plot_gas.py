#!/usr/bin/env python3
"""Plots of a run with gas: the pressure drop against time, and void-fraction maps
(x-z, averaged over the thin y direction) with the particles of the same snapshots.

    /usr/bin/python3 scripts/plot_gas.py runs/fluidise_dry/fluidise_dry.h5 -o docs/img/fluidise_dry
        [--from 1.0] [--frames 6]

Writes <out>_pressure.png and <out>_bubbles.png. Needs Debian's python3-h5py and
python3-matplotlib (scripts/deps.sh installs both).
"""
import argparse
import tomllib

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("run", help="the run's .h5 file")
    ap.add_argument("-o", "--out", required=True, help="output prefix")
    ap.add_argument("--from", dest="t0", type=float, default=None,
                    help="first snapshot time of the maps, s (default: the last second)")
    ap.add_argument("--frames", type=int, default=6)
    a = ap.parse_args()

    with h5py.File(a.run, "r") as f:
        ts = f["timeseries"]
        t, dp = ts["time"][:], ts["pressure_drop"][:]
        n, dx = f["gas/cells"][:], f["gas/spacing"][:]
        box = n * dx
        radius = f["particles/radius"][:]
        text = f["case"].attrs["toml"]
        case = tomllib.loads(text.decode() if isinstance(text, bytes) else str(text))
        g = np.linalg.norm(case["physics"]["gravity"])
        weight = (4.0 / 3.0 * np.pi * radius ** 3).sum() * case["particles"]["density"] * g
        per_area = weight / (box[0] * box[1])
        snap_t = f["snapshots/time"][:]
        t0 = a.t0 if a.t0 is not None else max(0.0, snap_t[-1] - 1.0)
        picks = np.linspace(np.searchsorted(snap_t, t0), len(snap_t) - 1, a.frames).astype(int)
        eps = [f["snapshots/gas/void_fraction"][k].mean(axis=1) for k in picks]  # [z][x]
        pos = [f["snapshots/position"][k] for k in picks]
        times = snap_t[picks]

    fig, ax = plt.subplots(figsize=(8, 3.2))
    ax.plot(t, dp, lw=0.6, color="tab:blue", label="pressure drop (bottom - top cell layer)")
    ax.axhline(per_area, color="k", ls="--", lw=1, label=f"bed weight / area = {per_area:.1f} Pa")
    late = t >= t0
    if late.any():
        ax.axhline(dp[late].mean(), color="tab:red", lw=1,
                   label=f"mean over t >= {t0:g} s: {dp[late].mean():.1f} Pa")
    ax.set_xlabel("t (s)")
    ax.set_ylabel("pressure drop (Pa)")
    ax.legend(fontsize=7, loc="upper right")
    fig.tight_layout()
    fig.savefig(a.out + "_pressure.png", dpi=130)

    fig, axes = plt.subplots(2, len(picks), figsize=(1.6 * len(picks), 7.2), sharey=True)
    ext = [0, 1e3 * box[0], 0, 1e3 * box[2]]
    for c, (e, p, tt) in enumerate(zip(eps, pos, times)):
        im = axes[0, c].imshow(e, origin="lower", extent=ext, vmin=0.35, vmax=1.0, cmap="viridis",
                               aspect="auto")
        axes[0, c].set_title(f"t = {tt:.2f} s", fontsize=8)
        axes[1, c].scatter(1e3 * p[:, 0], 1e3 * p[:, 2], s=0.3, c="k", linewidths=0)
        axes[1, c].set_xlim(ext[0], ext[1])
        axes[1, c].set_ylim(ext[2], ext[3])
        axes[1, c].set_aspect("auto")
        for r in (0, 1):
            axes[r, c].set_xlabel("x (mm)", fontsize=7)
            axes[r, c].tick_params(labelsize=6)
    axes[0, 0].set_ylabel("z (mm): void fraction, y-mean", fontsize=7)
    axes[1, 0].set_ylabel("z (mm): particles (x-z)", fontsize=7)
    fig.colorbar(im, ax=axes.ravel().tolist(), shrink=0.5, label="eps (top row)")
    fig.savefig(a.out + "_bubbles.png", dpi=130)


if __name__ == "__main__":
    main()
