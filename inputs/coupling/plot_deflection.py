#!/usr/bin/env python3
"""Deflection and contact force of a coupled part against time, from DIR/coupling.csv.

usage: plot_deflection.py DIR [DIR ...]   -> DIR/deflection.png for each DIR

Top: the deformation of the coupled surface at each window end [mm]: the largest distance of a
node from the surface's least-squares rigid motion (coupling.csv `max_deformation_m`: bending
without hub rotation or support motion), and, thin, max |u| of its nodes (`max_deflection_m`,
which includes those motions, e.g. a pre-tension stretch or the turning hub).
Bottom: the vertical window-averaged force of the particles on the surface [N] (`fem_force_z_N`,
negative = downwards) and the number of contacts on the surface per DEM step.
"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        raise SystemExit(f"{path}: no rows")
    col = lambda k: [float(r[k]) for r in rows]  # noqa: E731
    return (col("time_s"), col("max_deformation_m"), col("max_deflection_m"), col("fem_force_z_N"),
            col("contacts"))


def plot(directory):
    t, deformation, u, fz, contacts = read(f"{directory}/coupling.csv")
    fig, (a, b) = plt.subplots(2, 1, sharex=True, figsize=(7, 6))
    a.plot(t, [1e3 * x for x in deformation], color="tab:blue",
           label="deformation (distance from the best rigid motion)")
    a.set_ylabel("max deformation [mm]")
    a2 = a.twinx()
    a2.plot(t, [1e3 * x for x in u], color="0.6", lw=0.8, label="max |u| (with rigid motion)")
    a2.set_ylabel("max |u| [mm]", color="0.4")
    lines = a.get_lines() + a2.get_lines()
    a.legend(lines, [l.get_label() for l in lines], loc="upper left", fontsize=8)
    a.grid(alpha=0.3)
    a.set_title(f"{directory}: coupled part")
    b.plot(t, fz, color="tab:red", label="vertical force of the particles on the part")
    b.set_ylabel("F_z [N]")
    b.set_xlabel("time [s]")
    b.grid(alpha=0.3)
    c = b.twinx()
    c.plot(t, contacts, color="0.5", lw=0.8, label="contacts")
    c.set_ylabel("contacts per DEM step [-]", color="0.4")
    b.legend(loc="center right")
    fig.tight_layout()
    out = f"{directory}/deflection.png"
    fig.savefig(out, dpi=120)
    print(out)


if __name__ == "__main__":
    if len(sys.argv) < 2:
        raise SystemExit(__doc__)
    for d in sys.argv[1:]:
        plot(d)
