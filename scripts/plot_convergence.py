#!/usr/bin/env python3
"""The work-precision diagram of a `wetbed convergence` study: error of each observable
against the reference, over wall time, one panel per observable (wall time on a linear
axis: a study's settings span a few times in cost).

    /usr/bin/python3 scripts/plot_convergence.py runs/x-convergence/convergence.json -o x.png
"""
import argparse
import json

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("table", help="convergence.json")
    ap.add_argument("-o", "--out", required=True)
    a = ap.parse_args()
    with open(a.table) as f:
        t = json.load(f)
    runs = t["runs"][1:]
    # Observables have a value, an _error and an _order; a windowed figure's standard error
    # and noise are drawn as a line in its panel instead.
    names = [k[:-6] for k in t["runs"][0] if k.endswith("_error") and k[:-6] in t["runs"][0]
             and not k.endswith("_standard_error")]
    cols = min(3, len(names))
    rows = -(-len(names) // cols)
    fig, axes = plt.subplots(rows, cols, figsize=(4.5 * cols, 3.8 * rows), squeeze=False)
    for ax in axes.flat[len(names):]:
        ax.set_visible(False)
    for ax, n in zip(axes.flat, names):
        pts = [(r["wall_seconds"], r[n + "_error"], r["setting"]) for r in runs
               if r.get(n + "_error") not in (None, 0.0)]
        if pts:
            ax.semilogy([p[0] for p in pts], [p[1] for p in pts], "o-")
            for w, e, s in pts:
                ax.annotate(s, (w, e), fontsize=7, textcoords="offset points", xytext=(4, 4))
        noise = [r.get(n + "_noise") for r in runs]
        if any(v for v in noise):
            ax.axhline(max(v for v in noise if v), color="0.6", ls="--", lw=1)
            ax.annotate("noise (2 x s.e. of a difference)", (0.02, 0.93), xycoords="axes fraction",
                        fontsize=7, color="0.4")
        if not pts:
            zero = any(r.get(n + "_error") == 0.0 for r in runs)
            ax.annotate("no difference from the reference" if zero else "no value", (0.5, 0.5),
                        xycoords="axes fraction", ha="center", fontsize=8, color="0.4")
        ax.set_xlabel("wall time (s)")
        ax.set_ylabel(f"error of {n}")
        ax.set_title(n, fontsize=9)
    fig.suptitle(f"{t['case']}: {t['key']} varied, reference {t['reference']}", fontsize=9)
    fig.tight_layout()
    fig.savefig(a.out, dpi=120)


if __name__ == "__main__":
    main()
