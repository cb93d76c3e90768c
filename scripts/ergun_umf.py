#!/usr/bin/env python3
"""The minimum fluidisation velocity the engine's own drag law gives a bed (MODEL.md 4:
Ergun below eps = 0.8), to judge the U_mf a ramp measures (MODEL.md 7.5) and the paper's.

At minimum fluidisation the gas carries the bed: Ergun's pressure gradient at U equals the
bed's weight per volume, (1 - eps)(rho_p - rho_g) g. Solved for U at the settled bed's
void fraction (its bulk, away from floor and surface) and at a range of looser ones, and
inverted for the void fraction each given U would need:

    /usr/bin/python3 scripts/ergun_umf.py runs/settle/settle.h5 cases/muller/wet_1e-5.toml \\
        --umf 0.63 0.585 0.513

The case gives the particles and the gas; the settled run file gives the positions (its
last snapshot).
"""
import argparse
import math
import tomllib

import h5py
import numpy as np


def ergun_umf(eps, d, rho_p, rho_g, mu, g):
    """U at which Ergun's pressure gradient equals the bed's weight per volume."""
    solid = 1.0 - eps
    e3 = eps ** 3
    a = 1.75 * rho_g * solid / (e3 * d)            # Pa/m per (m/s)^2
    b = 150.0 * solid * solid * mu / (e3 * d * d)  # Pa/m per m/s
    weight = solid * (rho_p - rho_g) * g
    return (-b + math.sqrt(b * b + 4.0 * a * weight)) / (2.0 * a)


def eps_for(u, *args):
    """The void fraction at which ergun_umf gives u (it rises with eps): bisection."""
    lo, hi = 0.2, 0.79
    for _ in range(100):
        mid = 0.5 * (lo + hi)
        if ergun_umf(mid, *args) < u:
            lo = mid
        else:
            hi = mid
    return 0.5 * (lo + hi)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("settled", help="run file of the settled bed (its last snapshot)")
    ap.add_argument("case", help="case file giving the particles and the gas")
    ap.add_argument("--umf", type=float, nargs="*", default=[], help="U_mf values to invert (m/s)")
    ap.add_argument("--bulk", type=float, nargs=2, default=[0.005, 0.025],
                    help="heights (m) between which the settled void fraction is taken")
    a = ap.parse_args()
    with open(a.case, "rb") as f:
        case = tomllib.load(f)
    d = case["particles"]["diameter"]
    rho_p = case["particles"]["density"]
    rho_g = case["gas"]["density"]
    mu = case["gas"]["viscosity"]
    g = -case["physics"]["gravity"][2]
    lx, ly = case["box"]["size"][0], case["box"]["size"][1]
    with h5py.File(a.settled, "r") as f:
        z = f["snapshots/position"][-1][:, 2]
    lo, hi = a.bulk
    n = int(((z >= lo) & (z < hi)).sum())
    eps0 = 1.0 - n * math.pi / 6.0 * d ** 3 / (lx * ly * (hi - lo))
    args = (d, rho_p, rho_g, mu, g)
    print(f"settled bed ({a.settled}): {n} centres in {lo * 1e3:g}-{hi * 1e3:g} mm, "
          f"void fraction {eps0:.3f}")
    print(f"Ergun U_mf at the settled void fraction: {ergun_umf(eps0, *args):.3f} m/s")
    print("void fraction  Ergun U_mf (m/s)")
    for e in np.arange(0.36, 0.505, 0.02):
        print(f"  {e:.2f}         {ergun_umf(e, *args):.3f}")
    for u in a.umf:
        print(f"U_mf {u:g} m/s needs a void fraction of {eps_for(u, *args):.3f}")


if __name__ == "__main__":
    main()
