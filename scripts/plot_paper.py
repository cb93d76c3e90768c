#!/usr/bin/env python3
"""The paper's figures (He et al.; MODEL.md 7) from wetbed run files, as PNG.

    /usr/bin/python3 scripts/plot_paper.py RUN.h5 [RUN.h5 ...] -o DIR

With several runs (e.g. a liquid-content sweep) the curves are overlaid, one colour per
run. Writes into DIR:
    profiles_vz.png        time-averaged vertical particle velocity across x at each
                           profile height (Fig. 7, 17)
    profiles_theta.png     granular temperature theta_zz across x (Fig. 8, 18)
    pressure_height.png    pressure drop and bed height against time (Fig. 10, 14)
    spectrum.png           Welch spectrum of the pressure drop in the window (Fig. 11)
    mixing.png             Lacey mixing index against time (Fig. 13, 15)
    velocity_map_<run>.png time-averaged vertical velocity on the x-z grid (Fig. 16)
    snapshot_<run>.png     particles of snapshots coloured by tag (Fig. 6, 9, 12)
    umf.png                pressure drop against U on the ramp with the fit (Fig. 14),
                           for runs with a ramp
Needs Debian's python3-h5py and python3-matplotlib (scripts/deps.sh installs both).
"""
import argparse
import math
import os
import tomllib

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


class Run:
    def __init__(self, path):
        self.path = path
        self.name = os.path.splitext(os.path.basename(path))[0]
        with h5py.File(path, "r", swmr=True) as f:
            text = f["case"].attrs["toml"]
            self.case = tomllib.loads(text.decode() if isinstance(text, bytes) else str(text))
            ts = f["timeseries"]
            self.t = ts["time"][:]
            self.dp = ts["pressure_drop"][:] if "pressure_drop" in ts else None
            self.u = ts["superficial_velocity"][:] if "superficial_velocity" in ts else None
            self.h = ts["bed_height"][:]
            self.m = ts["mixing_index"][:] if "mixing_index" in ts else None
            if "analysis" not in f:
                raise SystemExit(f"{path}: no /analysis group (a run without analyses, or unfinished)")
            a = f["analysis"]
            self.attrs = {k: float(v) for k, v in a.attrs.items()}
            self.freq, self.power = a["spectrum/frequency"][:], a["spectrum/power"][:]
            self.heights, self.px = a["profiles/heights"][:], a["profiles/x"][:]
            self.pvz, self.ptheta_zz = a["profiles/vz"][:], a["profiles/theta_zz"][:]
            self.mx, self.mz, self.mvz, self.mcount = (a["map/x"][:], a["map/z"][:], a["map/vz"][:],
                                                       a["map/count"][:])
            self.snap_t = f["snapshots/time"][:]
            self.snapshots = f["snapshots/position"]
            self.tag = f["particles/tag"][:]
            self.radius = f["particles/radius"][:]
            self.box = np.array(self.case["box"]["size"])
            # Positions of up to 6 snapshots spread over the run (read now, the file closes).
            k = np.unique(np.linspace(0, len(self.snap_t) - 1, min(6, len(self.snap_t))).astype(int))
            self.frames = [(self.snap_t[i], self.snapshots[i]) for i in k]
        vstar = self.case.get("liquid", {}).get("relative_volume", 0.0)
        self.label = f"{self.name} (V* = {vstar:g})" if vstar else f"{self.name} (dry)"


def window(ax, r):
    ax.axvspan(r.attrs["window_start"], r.attrs["window_end"], color="0.92", zorder=0)


def profiles(runs, out, field, ylabel, fname, fig_no):
    nh = max(len(r.heights) for r in runs)
    fig, axes = plt.subplots(1, nh, figsize=(4.2 * nh, 3.6), sharey=True, squeeze=False)
    for r in runs:
        for k, z in enumerate(r.heights):
            ax = axes[0][k]
            ax.plot(1e3 * r.px, getattr(r, field)[k], marker="o", ms=3, label=r.label)
            ax.set_title(f"z = {1e3 * z:.0f} mm")
            ax.set_xlabel("x (mm)")
    axes[0][0].set_ylabel(ylabel)
    axes[0][0].legend(fontsize=7)
    fig.suptitle(f"{ylabel} across the bed, averaged over the window (paper Fig. {fig_no})", fontsize=9)
    fig.tight_layout()
    fig.savefig(os.path.join(out, fname), dpi=120)
    plt.close(fig)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("runs", nargs="+", help="run files (.h5)")
    ap.add_argument("-o", "--out", required=True, help="output directory")
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    runs = [Run(p) for p in a.runs]
    written = []

    profiles(runs, a.out, "pvz", "v_z (m/s)", "profiles_vz.png", "7, 17")
    profiles(runs, a.out, "ptheta_zz", "theta_zz (m^2/s^2)", "profiles_theta.png", "8, 18")
    written += ["profiles_vz.png", "profiles_theta.png"]

    fig, (ax1, ax2) = plt.subplots(2, 1, figsize=(8, 5.5), sharex=True)
    for r in runs:
        if r.dp is not None:
            ax1.plot(r.t, r.dp, lw=0.5, label=r.label)
        ax2.plot(r.t, 1e3 * r.h, lw=0.5, label=r.label)
    window(ax1, runs[0])
    window(ax2, runs[0])
    ax1.set_ylabel("pressure drop (Pa)")
    ax2.set_ylabel("bed height (mm)")
    ax2.set_xlabel("t (s)")
    ax1.legend(fontsize=7)
    ax1.set_title("Pressure drop (bottom minus top cell layer) and bed height, 95 % of centres "
                  "(paper Fig. 10, 14)", fontsize=9)
    fig.tight_layout()
    fig.savefig(os.path.join(a.out, "pressure_height.png"), dpi=120)
    plt.close(fig)
    written.append("pressure_height.png")

    fig, ax = plt.subplots(figsize=(7, 4))
    for r in runs:
        f_dom = float(r.attrs["dominant_frequency"])
        # No dominant frequency: the pressure drop does not fluctuate (a bed at rest; the
        # spectrum is round-off).
        peak = f"peak {f_dom:.2g} Hz" if math.isfinite(f_dom) else "no fluctuation (round-off)"
        ax.semilogy(r.freq[1:], r.power[1:], label=f"{r.label}: {peak}")
    ax.set_xlim(0, 20)
    top = max(r.power[1:].max() for r in runs if len(r.power) > 1)
    ax.set_ylim(top * 1e-4, top * 3)
    ax.set_xlabel("frequency (Hz)")
    ax.set_ylabel("PSD of the pressure drop (Pa^2/Hz)")
    ax.legend(fontsize=7)
    ax.set_title("Pressure spectrum over the window, Welch (paper Fig. 11)", fontsize=9)
    fig.tight_layout()
    fig.savefig(os.path.join(a.out, "spectrum.png"), dpi=120)
    plt.close(fig)
    written.append("spectrum.png")

    fig, ax = plt.subplots(figsize=(7, 4))
    for r in runs:
        if r.m is not None:
            mt = r.attrs.get("mixing_time", float("nan"))
            ax.plot(r.t, r.m, lw=0.7, label=f"{r.label}: final {r.attrs['mixing_final']:.2f}, "
                    f"95 % at {mt:.2f} s")
    window(ax, runs[0])
    ax.set_xlabel("t (s)")
    ax.set_ylabel("Lacey mixing index M")
    ax.set_ylim(-0.05, 1.05)
    ax.legend(fontsize=7)
    ax.set_title("Mixing of the lower and upper halves of the settled bed (paper Fig. 13, 15)", fontsize=9)
    fig.tight_layout()
    fig.savefig(os.path.join(a.out, "mixing.png"), dpi=120)
    plt.close(fig)
    written.append("mixing.png")

    for r in runs:
        fig, ax = plt.subplots(figsize=(3.6, 6))
        vz = np.where(r.mcount > 0.05, r.mvz, np.nan)  # bins hardly ever occupied are blank
        lim = np.nanmax(np.abs(vz)) if np.isfinite(vz).any() else 1.0
        im = ax.pcolormesh(1e3 * r.mx, 1e3 * r.mz, vz, cmap="RdBu_r", vmin=-lim, vmax=lim, shading="nearest")
        fig.colorbar(im, ax=ax, label="mean v_z (m/s)")
        zmax = 1e3 * r.mz[np.any(r.mcount > 0.05, axis=1)].max() if (r.mcount > 0.05).any() else 1e3 * r.box[2]
        ax.set_ylim(0, min(1e3 * r.box[2], zmax * 1.2 + 5))
        ax.set_aspect("equal")
        ax.set_xlabel("x (mm)")
        ax.set_ylabel("z (mm)")
        ax.set_title(f"{r.label}\n(paper Fig. 16)", fontsize=8)
        fig.tight_layout()
        name = f"velocity_map_{r.name}.png"
        fig.savefig(os.path.join(a.out, name), dpi=120)
        plt.close(fig)
        written.append(name)

        n = len(r.frames)
        fig, axes = plt.subplots(1, n, figsize=(1.9 * n, 5.2), sharey=True, squeeze=False)
        for ax, (t, pos) in zip(axes[0], r.frames):
            ax.scatter(1e3 * pos[:, 0], 1e3 * pos[:, 2], s=0.4, c=np.where(r.tag == 1, "tab:red", "tab:blue"),
                       linewidths=0)
            ax.set_xlim(0, 1e3 * r.box[0])
            ax.set_ylim(0, 1e3 * r.box[2])
            ax.set_aspect("equal")
            ax.set_title(f"t = {t:.2f} s", fontsize=8)
            ax.set_xlabel("x (mm)", fontsize=7)
        axes[0][0].set_ylabel("z (mm)")
        fig.suptitle(f"{r.label}: tag 1 (upper half at t = 0) red, tag 0 blue (paper Fig. 6, 9, 12)", fontsize=8)
        fig.tight_layout()
        name = f"snapshot_{r.name}.png"
        fig.savefig(os.path.join(a.out, name), dpi=120)
        plt.close(fig)
        written.append(name)

    # Runs with frames on their ramp (a run that stops where its ramp begins has one).
    ramp_runs = [r for r in runs if r.attrs.get("ramp", 0) and r.attrs.get("ramp_frames", 0) > 1]
    if ramp_runs:
        fig, ax = plt.subplots(figsize=(7, 4.5))
        for r in ramp_runs:
            on = (r.t >= r.attrs["ramp_start"]) & (r.t <= r.attrs["ramp_end"])
            lines = ax.plot(r.u[on], r.dp[on], ".", ms=1, alpha=0.4)
            c = lines[0].get_color()
            umf = r.attrs.get("u_mf", float("nan"))
            if np.isfinite(umf):
                uu = np.linspace(0, umf, 20)
                ax.plot(uu, r.attrs["fixed_bed_intercept"] + r.attrs["fixed_bed_slope"] * uu, "-", color=c)
                ax.plot([umf, r.u[on].max()], [r.attrs["fluidised_plateau"]] * 2, "-", color=c,
                        label=f"{r.label}: U_mf = {umf:.3f} m/s")
            else:
                lines[0].set_label(f"{r.label}: no U_mf found")
        ax.set_xlabel("U (m/s)")
        ax.set_ylabel("pressure drop (Pa)")
        ax.legend(fontsize=7)
        ax.set_title("Defluidisation: pressure drop on the falling ramp, fixed-bed line and plateau "
                     "(paper Fig. 14)", fontsize=9)
        fig.tight_layout()
        fig.savefig(os.path.join(a.out, "umf.png"), dpi=120)
        plt.close(fig)
        written.append("umf.png")
    for w in written:
        print(os.path.join(a.out, w))


if __name__ == "__main__":
    main()
