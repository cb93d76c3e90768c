#!/usr/bin/env python3
"""A film of a wetbed run: the particles of a thin slab through the bed's middle (y),
coloured by their mixing tag, in front of the gas void fraction of the cell layer they lie
in, with the time and the inflow velocity in the corner.

    /usr/bin/python3 scripts/animate.py RUN.h5 -o bed.mp4 [--fps 20] [--frames N] [--every N]
                                        [--start T] [--slab 2e-3] [--dpi 100]

Writes MP4 (H.264) with Debian's ffmpeg, or a GIF when ffmpeg is absent or the name ends
in .gif. One frame per snapshot of the run (output.snapshot_interval), or every Nth from --start. Needs Debian's
python3-h5py and python3-matplotlib (scripts/deps.sh; --viz adds ffmpeg).
"""
import argparse
import os
import shutil
import sys
import tomllib

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib import animation  # noqa: E402
import numpy as np  # noqa: E402


def inflow_at(case, t):
    gas = case.get("gas", {})
    if "superficial_velocity" in gas:
        return float(gas["superficial_velocity"])
    pts = gas.get("inflow", [])
    if not pts:
        return float("nan")
    ts, us = [p[0] for p in pts], [p[1] for p in pts]
    return float(np.interp(t, ts, us))


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("run", help="a wetbed run file (.h5)")
    ap.add_argument("-o", "--out", required=True, help="the film: .mp4 (ffmpeg) or .gif")
    ap.add_argument("--fps", type=float, default=20.0)
    ap.add_argument("--frames", type=int, default=0, help="at most this many frames (0: every snapshot)")
    ap.add_argument("--every", type=int, default=1, help="every Nth snapshot")
    ap.add_argument("--start", type=float, default=0.0, help="from this time on, s")
    ap.add_argument("--slab", type=float, default=2e-3, help="slab thickness around the middle y, m")
    ap.add_argument("--dpi", type=int, default=100)
    a = ap.parse_args()

    f = h5py.File(a.run, "r", swmr=True)
    text = f["case"].attrs["toml"]
    case = tomllib.loads(text.decode() if isinstance(text, bytes) else str(text))
    box = case["box"]["size"]
    snap = f["snapshots"]
    times = snap["time"][:]
    chosen = [k for k in range(len(times)) if times[k] >= a.start - 1e-12][:: max(1, a.every)]
    if a.frames > 0:
        chosen = chosen[: a.frames]
    n = len(chosen)
    if n == 0:
        sys.exit(f"animate: {a.run} holds no snapshots")
    tags = f["particles/tag"][:]
    radius = f["particles/radius"][:]
    has_gas = "gas" in snap
    if has_gas:
        eps = snap["gas/void_fraction"]  # frames x nz x ny x nx
        ny = eps.shape[2]
        layer = min(ny - 1, int(0.5 * box[1] / (box[1] / ny)))

    width = 3.0
    fig, ax = plt.subplots(figsize=(width, width * box[2] / box[0]), dpi=a.dpi)
    fig.subplots_adjust(left=0.02, right=0.98, bottom=0.02, top=0.98)
    ax.set_xlim(0, 1e3 * box[0])
    ax.set_ylim(0, 1e3 * box[2])
    ax.set_aspect("equal")
    ax.set_xticks([])
    ax.set_yticks([])
    image = None
    if has_gas:
        image = ax.imshow(eps[chosen[0], :, layer, :], origin="lower", extent=(0, 1e3 * box[0], 0, 1e3 * box[2]),
                          cmap="Greys_r", vmin=0.3, vmax=1.0, interpolation="nearest", zorder=0)
    # Marker area in points^2 for a particle of the slab: its diameter in data units.
    pts_per_mm = (ax.get_window_extent().width / fig.dpi * 72.0) / (1e3 * box[0])
    size = (2e3 * float(np.median(radius)) * pts_per_mm) ** 2
    dots = ax.scatter([], [], s=size, c=[], cmap="coolwarm", vmin=0, vmax=1, edgecolors="none", zorder=1)
    label = ax.text(0.03, 0.97, "", transform=ax.transAxes, va="top", ha="left", fontsize=9,
                    bbox=dict(facecolor="white", alpha=0.8, edgecolor="none"))

    def frame(q):
        k = chosen[q]
        pos = snap["position"][k]
        y0, y1 = 0.5 * (box[1] - a.slab), 0.5 * (box[1] + a.slab)
        inside = (pos[:, 1] >= y0) & (pos[:, 1] <= y1)
        dots.set_offsets(1e3 * pos[inside][:, [0, 2]])
        dots.set_array(tags[inside].astype(float))
        if image is not None:
            image.set_data(eps[k, :, layer, :])
        u = inflow_at(case, times[k])
        label.set_text(f"t = {times[k]:.2f} s" + (f"\nU = {u:.2f} m/s" if np.isfinite(u) else ""))
        return dots, label

    ffmpeg = shutil.which("ffmpeg")
    out = a.out
    if out.endswith(".gif") or not ffmpeg:
        if not out.endswith(".gif"):
            out = os.path.splitext(out)[0] + ".gif"
            print(f"animate: ffmpeg not found, writing a GIF: {out}", file=sys.stderr)
        writer = animation.PillowWriter(fps=a.fps)
    else:
        writer = animation.FFMpegWriter(fps=a.fps, codec="libx264", extra_args=["-vf", "pad=ceil(iw/2)*2:ceil(ih/2)*2", "-pix_fmt", "yuv420p",
                                                                            "-crf", "32"])
    film = animation.FuncAnimation(fig, frame, frames=n, blit=False)
    film.save(out, writer=writer, dpi=a.dpi)
    print(f"animate: {n} frames of {a.run} -> {out}")


if __name__ == "__main__":
    main()
