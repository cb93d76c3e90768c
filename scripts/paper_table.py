#!/usr/bin/env python3
"""Every figure the paper prints for its five cases (He et al., sections 3.1-3.3) beside
wetbed's, with its uncertainty and a verdict, as a Markdown table for docs/results.md:

    build/release/wetbed report --json runs/paper/*/*.h5 > docs/results/paper.json
    build/release/wetbed report --json runs/seeds/*/*.h5 > docs/results/seeds.json
    python3 scripts/paper_table.py docs/results/paper.json [--seeds docs/results/seeds.json]

A figure with an error (`<key>_err` in the report: a mean's autocorrelation-corrected
standard error, a std's from five blocks of the window, a frequency's from its halves) agrees when it lies within
two errors of the paper's; otherwise the row says by how much it differs and in how many
errors. Where --seeds has the same case the seed spread (|a - b| / sqrt 2, the spread of one run)
is the error of a figure the report gives without one (the mixing time, the profile
figures), and is added in quadrature to the error of one that has it; without either
the figure is compared by its difference alone. The orderings with V* compare the values
alone, over the runs that have the figure (a bed at rest has no fluctuation to order), and
name the runs left out. A run whose pressure drop does not fluctuate (a bed at rest)
differs in its std and profile shape as such, not by a count of errors. The runs are matched to the paper's
cases by their report names (the case files' names: wet_1e-4, dry_u0.9, ...). The paper's numbers carry no error of
their own. A case missing from the report leaves its rows as "not run".
"""
import argparse
import json
import math
import sys

# (figure, case, report key, the paper's value, where the paper says it, digits)
NUMBERS = [
    ("pressure-drop std (Pa)", "wet_1e-5", "pressure_drop_std", 31.1, "3.3, Fig. 14", 1),
    ("pressure-drop std (Pa)", "wet_1e-4", "pressure_drop_std", 38.4, "3.3, Fig. 14", 1),
    ("pressure-drop std (Pa)", "wet_1e-3", "pressure_drop_std", 44.3, "3.3, Fig. 14", 1),
    ("U_mf (m/s)", "wet_1e-5", "u_mf", 0.63, "3.3, Fig. 14", 3),
    ("U_mf (m/s)", "wet_1e-4", "u_mf", 0.585, "3.3, Fig. 14", 3),
    ("U_mf (m/s)", "wet_1e-3", "u_mf", 0.513, "3.3, Fig. 14", 3),
    ("defluidised at (s)", "wet_1e-5", "defluidisation_time", 18.0, "3.3, Fig. 14", 2),
    ("defluidised at (s)", "wet_1e-4", "defluidisation_time", 18.5, "3.3, Fig. 14", 2),
    ("defluidised at (s)", "wet_1e-3", "defluidisation_time", 19.3, "3.3, Fig. 14", 2),
    ("mixing time (s)", "dry_u0.9", "mixing_time", 2.5, "3.2, Fig. 13", 2),
    ("mixing time (s)", "wet_1e-4", "mixing_time", 3.3, "3.2, Fig. 13", 2),
    ("final M, the paper's sigma_r", "dry_u0.9", "mixing_final_paper", 0.91, "3.2, Fig. 13", 3),
    ("final M, the paper's sigma_r", "wet_1e-4", "mixing_final_paper", 0.91, "3.2, Fig. 13", 3),
    ("dominant frequency, 5 s segments (Hz)", "dry_u0.9", "dominant_frequency_long", 3.24, "3.2, Fig. 11", 2),
    ("dominant frequency, 5 s segments (Hz)", "wet_1e-4", "dominant_frequency_long", 4.80, "3.2, Fig. 11", 2),
]

# The profile shapes the paper describes (Fig. 7, 17; the maps of Fig. 16): symmetric with a central
# up-core for the dry bed and the two lower liquid contents, antisymmetric at 0.1 %.
SHAPES = [("dry_u0.9", "symmetric"), ("dry_u0.6", "symmetric"), ("wet_1e-5", "symmetric"),
          ("wet_1e-4", "symmetric"), ("wet_1e-3", "antisymmetric")]


def load(path):
    with open(path) as f:
        return {r["name"]: r for r in json.load(f)}


def number(r, key):
    v = r.get(key) if r else None
    return v if isinstance(v, (int, float)) and math.isfinite(v) else None


def at_rest(r):
    """Whether the run's pressure drop does not fluctuate over the window (its std within
    1e-9 of its mean, the report's rule for a dominant frequency: a bed at rest, such as a
    plug held at the lid). Its std, frequency and profiles are round-off then."""
    std, mean = number(r, "pressure_drop_std"), number(r, "pressure_drop_mean")
    return std is not None and mean is not None and (std == 0.0 or std <= 1e-9 * abs(mean))


REST = "differs: the bed is at rest over the window"


def error_of(case, key, runs, seeds):
    """The figure's error: its own (the report's), the seed spread, or both in quadrature
    (a window's error does not hold the spread between beds)."""
    e = number(runs.get(case), key + "_err")
    a, b = number(runs.get(case), key), number(seeds.get(case), key)
    spread = abs(a - b) / math.sqrt(2.0) if a is not None and b is not None else None
    if spread == 0.0:
        spread = None
    if e is not None and spread is not None:
        return math.hypot(e, spread), "with the seed spread"
    if e is not None:
        return e, ""
    if spread is not None:
        return spread, "seed spread"
    return None, ""


def verdict(ours, err, paper, digits):
    d = ours - paper
    rel = f"{100 * d / paper:+.0f} %" if paper else ""
    if err is None or err == 0:
        return f"differs by {d:+.{digits}f} ({rel}); no error to judge it by"
    k = abs(d) / err
    if k <= 2.0:
        return f"agrees ({d:+.{digits}f}, {k:.1f} errors)"
    return f"differs by {d:+.{digits}f} ({rel}, {k:.1f} errors)"


def table(runs, seeds):
    out = ["| figure | case | paper (section) | wetbed | verdict |", "|---|---|---|---|---|"]
    for label, case, key, paper, where, digits in NUMBERS:
        r = runs.get(case)
        if r is None:
            out.append(f"| {label} | {case} | {paper} ({where}) | not run | - |")
            continue
        v = number(r, key)
        if v is None:
            out.append(f"| {label} | {case} | {paper} ({where}) | none | the run gives none |")
            continue
        if key == "pressure_drop_std" and at_rest(r):
            out.append(f"| {label} | {case} | {paper} ({where}) | {v:.2g} (round-off) | {REST} |")
            continue
        e, kind = error_of(case, key, runs, seeds)
        shown = f"{v:.{digits}f}" + (f" +- {e:.{digits}f}" if e is not None else "") + (f" ({kind})" if kind else "")
        out.append(f"| {label} | {case} | {paper} ({where}) | {shown} | {verdict(v, e, paper, digits)} |")
    # theta_zz at 0.9 m/s against 0.6 m/s: "nearly doubles" (3.1, Fig. 8).
    hi, lo = number(runs.get("dry_u0.9"), "theta_zz_mean"), number(runs.get("dry_u0.6"), "theta_zz_mean")
    if hi is not None and lo is not None and lo > 0:
        out.append(f"| theta_zz, 0.9 over 0.6 m/s | dry | about 2 (3.1, Fig. 8) | {hi / lo:.2f} "
                   f"({hi:.3g} / {lo:.3g} m2/s2) | {'agrees' if 1.5 <= hi / lo <= 2.5 else 'differs'}"
                   " (within 1.5-2.5, the paper's 'nearly doubles') |")
    else:
        out.append("| theta_zz, 0.9 over 0.6 m/s | dry | about 2 (3.1, Fig. 8) | not run | - |")
    for case, shape in SHAPES:
        r = runs.get(case)
        s, core = number(r, "profile_symmetry"), number(r, "vz_centre_minus_wall")
        if r is not None and at_rest(r):
            out.append(f"| v_z profile shape | {case} | {shape} (Fig. 7, 17) | no motion | {REST} |")
            continue
        if s is None or core is None:
            out.append(f"| v_z profile shape | {case} | {shape} (Fig. 7, 17) | not run | - |")
            continue
        ours = "symmetric" if s > 0.5 else "antisymmetric" if s < -0.5 else "neither"
        shown = f"{ours} (mirror correlation {s:+.2f})"
        if shape == "symmetric":  # the paper's symmetric beds rise in the centre
            up = "a central up-core" if core > 0 else "no central up-core"
            shown += f", {up} (centre minus walls {1e3 * core:+.0f} mm/s)"
        agree = ours == shape and (shape != "symmetric" or core > 0)
        out.append(f"| v_z profile shape | {case} | {shape} (Fig. 7, 17) | {shown} | "
                   f"{'agrees' if agree else 'differs'} |")
    # Orderings the paper states: the pressure std rises and U_mf falls with the liquid.
    for label, key, rising in (("pressure-drop std rises with V*", "pressure_drop_std", True),
                               ("U_mf falls with V*", "u_mf", False)):
        cases = ("wet_1e-5", "wet_1e-4", "wet_1e-3")
        if any(c not in runs for c in cases):
            out.append(f"| {label} | wet | yes (3.3) | not all run | - |")
            continue
        # A bed at rest has no fluctuation to order, a run without the figure nothing: the
        # order is judged over the others, and the row says which were left out.
        still = [at_rest(runs[c]) and key == "pressure_drop_std" for c in cases]
        vals = [None if r else number(runs[c], key) for c, r in zip(cases, still)]
        shown = " / ".join("at rest" if r else "none" if v is None else f"{v:.3g}" for v, r in zip(vals, still))
        known = [v for v in vals if v is not None]
        left = [f"{c.replace('wet_', '')} {'at rest' if r else 'gives none'}"
                for c, v, r in zip(cases, vals, still) if v is None]
        if len(known) < 2:
            out.append(f"| {label} | wet | yes (3.3) | {shown} | - ({', '.join(left)}) |")
            continue
        ok = all((b > a) == rising for a, b in zip(known, known[1:]))
        word = "agrees" if ok else "differs"
        if left:
            word += f" over the others ({', '.join(left)})"
        out.append(f"| {label} | wet | yes (3.3) | {shown} | {word} |")
    return "\n".join(out)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("report", help="wetbed report --json of the study's runs")
    ap.add_argument("--seeds", help="wetbed report --json of the second-seed runs")
    a = ap.parse_args()
    try:
        runs = load(a.report)
        seeds = load(a.seeds) if a.seeds else {}
    except (OSError, ValueError, KeyError, TypeError) as e:
        sys.exit(f"paper_table.py: {e}")
    print(table(runs, seeds))


if __name__ == "__main__":
    main()
