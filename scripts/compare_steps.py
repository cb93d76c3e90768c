#!/usr/bin/env python3
"""The same study at several particle steps, figure by figure, as a Markdown table for
docs/accuracy.md: each case's headline figures (5-15 s) from each study's report, and how
far the last study lies from each of the others.

    python3 scripts/compare_steps.py t_c/20=docs/results/paper_tc20.json \\
        t_c/10.5=docs/results/paper_tc10.5.json t_c/9=docs/results/paper.json

Each argument is LABEL=REPORT (`wetbed report --json` of one study's runs). A figure with an
error (`<key>_err`) gets, against each other study, the difference over the two errors in
quadrature ("sigma"); a difference beyond 2 sigma is marked **>**. Figures without an error
(the mixing time, the profile figures) print their values only. A bed at rest over the
window (the plug at the lid: its pressure drop's std within 1e-9 of its mean) has no
fluctuation figures and errors of round-off size; its pressure drop, height and final M are
compared by their differences.
"""
import argparse
import json
import math
import sys

from paper_table import at_rest, number  # the same reading of a report and the same rest rule

# (label, report key, digits)
FIGURES = [
    ("pressure drop (Pa)", "pressure_drop_mean", 1),
    ("pressure drop std (Pa)", "pressure_drop_std", 1),
    ("bed height (mm)", "bed_height_mean", 2),
    ("bed height std (mm)", "bed_height_std", 2),
    ("dominant frequency, 5 s segments (Hz)", "dominant_frequency_long", 1),
    ("final M (sigma_r)", "mixing_final_paper", 4),
    ("mixing time (s)", "mixing_time", 2),
    ("v_z centre - walls (m/s)", "vz_centre_minus_wall", 3),
    ("profile symmetry", "profile_symmetry", 2),
    ("theta_zz (m2/s2)", "theta_zz_mean", 4),
    ("U_mf (m/s)", "u_mf", 3),
    ("defluidised at (s)", "defluidisation_time", 2),
]
AT_REST = {"pressure_drop_mean", "bed_height_mean", "mixing_final_paper"}


def sigma(a, b, key):
    x, y = number(a, key), number(b, key)
    ex, ey = number(a, key + "_err"), number(b, key + "_err")
    if None in (x, y, ex, ey) or math.hypot(ex, ey) == 0.0:
        return None
    return (x - y) / math.hypot(ex, ey)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("studies", nargs="+", help="LABEL=REPORT, the study compared last")
    args = ap.parse_args()
    if len(args.studies) < 2:
        sys.exit("compare_steps.py: give at least two studies (LABEL=REPORT)")
    labels, studies = [], []
    for s in args.studies:
        label, sep, path = s.partition("=")
        if not sep:
            sys.exit(f"compare_steps.py: {s}: expected LABEL=REPORT")
        try:
            with open(path) as f:
                studies.append({r["name"]: r for r in json.load(f)})
        except (OSError, ValueError, KeyError, TypeError) as e:
            sys.exit(f"compare_steps.py: {path}: {e}")
        labels.append(label)
    last, others = studies[-1], list(zip(labels[:-1], studies[:-1]))
    head = ["case", "figure"] + labels + [f"{labels[-1]} - {l} (sigma)" for l, _ in others]
    print("| " + " | ".join(head) + " |")
    print("|" + "---|" * len(head))
    beyond = compared = 0
    for case in sorted(last):
        runs = [s.get(case) for s in studies]
        rest = at_rest(last[case])
        for label, key, digits in FIGURES:
            if rest and key not in AT_REST:
                continue
            values = [number(r, key) for r in runs]
            if values[-1] is None:
                continue
            cells = ["-" if v is None else f"{v:.{digits}f}" for v in values]
            for _, s in others:
                if rest:  # a bed at rest: its errors are round-off, the difference says it
                    o = number(s.get(case), key)
                    cells.append("-" if o is None else f"difference {values[-1] - o:+.{digits + 1}f}")
                    continue
                k = sigma(last[case], s.get(case), key)
                if k is None:
                    cells.append("-")
                    continue
                compared += 1
                far = abs(k) > 2.0
                beyond += far
                cells.append(f"{k:+.1f}" + (" **>**" if far else ""))
            name = case + (" (at rest)" if rest else "")
            print("| " + " | ".join([name, label] + cells) + " |")
    print(f"\n{beyond} of {compared} differences with an error beyond 2 sigma.")


if __name__ == "__main__":
    main()
