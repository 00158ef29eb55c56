#!/usr/bin/env python3
"""Rigid against compliant belt on the 23 Table 2 settings (issue 13).

usage: /usr/bin/python3 plot_compliant.py RIGID_SWEEP_DIR COMPLIANT_SWEEP_DIR [OUTDIR]
RIGID_SWEEP_DIR: a `tuberflow sweep inputs/paper1/v*.prm` (its sweep.csv; inputs/paper1/study
holds one); COMPLIANT_SWEEP_DIR: compliant_study.sh's OUT/sweep (sweep.csv and one directory per
setting with timeseries.csv). Writes OUTDIR (default COMPLIANT_SWEEP_DIR) / compliant_throughput.png
(T_rel per setting, both belts), compliant_omega.png (angular velocity after impact, mean +- std),
compliant_sag.png (the rods' largest sag over time, a few settings) and compliant_table.md.
"""
import csv
import os
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt

rigid_dir, compliant_dir = sys.argv[1], sys.argv[2]
out = sys.argv[3] if len(sys.argv) > 3 else compliant_dir
os.makedirs(out, exist_ok=True)


def load(d):
    rows = {r["case"]: r for r in csv.DictReader(open(os.path.join(d, "sweep.csv")))}
    for r in rows.values():
        for k in ("relative_throughput", "omega_mean", "omega_std", "wall_time_s"):
            r[k] = float(r[k]) if r.get(k, "") not in ("", "nan") else float("nan")
        r["omega_samples"] = int(r["omega_samples"])
    return rows


rigid, compliant = load(rigid_dir), load(compliant_dir)
cases = sorted(set(rigid) & set(compliant))
if not cases:
    sys.exit("plot_compliant: no setting in both sweeps")
x = range(len(cases))


def per_setting(draw, ylabel, title, name):
    """One figure with a value per setting along x: draw(ax) plots, the rest is shared."""
    fig, ax = plt.subplots(figsize=(12, 4.5))
    draw(ax)
    ax.set_xticks(list(x))
    ax.set_xticklabels(cases, rotation=70, fontsize=8)
    ax.set_ylabel(ylabel)
    ax.set_title(title)
    ax.legend()
    fig.tight_layout()
    fig.savefig(os.path.join(out, name), dpi=110)


def throughput(ax):
    ax.bar([i - 0.2 for i in x], [rigid[c]["relative_throughput"] for c in cases], 0.4,
           label="rigid belt")
    ax.bar([i + 0.2 for i in x], [compliant[c]["relative_throughput"] for c in cases], 0.4,
           label="compliant belt (C1-C5)")


def omega(ax):
    for rows, dx, label in ((rigid, -0.15, "rigid belt"), (compliant, 0.15, "compliant belt")):
        shown = [(i, c) for i, c in enumerate(cases) if rows[c]["omega_samples"] >= 2]
        ax.errorbar([i + dx for i, _ in shown], [rows[c]["omega_mean"] for _, c in shown],
                    yerr=[rows[c]["omega_std"] for _, c in shown], fmt="o", capsize=3, label=label)


per_setting(throughput, "T_rel by mass [%]", "Paper 1 rig: relative throughput, rigid and compliant belt",
            "compliant_throughput.png")
per_setting(omega, "omega after impact [rad/s]",
            "Angular velocity after the plate impact (mean +- std, settings with >= 2 tubers)",
            "compliant_omega.png")

fig, ax = plt.subplots(figsize=(9, 4.5))
max_sag = {}
for c in cases:
    path = os.path.join(compliant_dir, c, "timeseries.csv")
    if not os.path.exists(path):
        continue
    rows = list(csv.DictReader(open(path)))
    t = [float(r["time_s"]) for r in rows]
    s = [1e3 * float(r["belt_sag_m"]) for r in rows]
    max_sag[c] = max(s)
    if c in ("v20_a20.0_H_set5", "v60_a20.0_L_set1", "v60_a27.5_H_set1"):
        ax.plot(t, s, label=c)
ax.set_xlabel("t [s]")
ax.set_ylabel("largest rod sag below the rigid line [mm]")
ax.set_title("Belt sag over time (the strap's own weight: ~19 mm at t = 0)")
ax.legend()
fig.tight_layout()
fig.savefig(os.path.join(out, "compliant_sag.png"), dpi=110)

with open(os.path.join(out, "compliant_table.md"), "w") as f:
    f.write("| setting | T_rel rigid [%] | T_rel compliant [%] | difference [points] | omega rigid "
            "[rad/s] | omega compliant [rad/s] | max sag [mm] | wall rigid [s] | wall compliant [s] |\n")
    f.write("|---|---|---|---|---|---|---|---|---|\n")
    for c in cases:
        r, k = rigid[c], compliant[c]
        om = lambda q: ("%.1f +- %.1f (%d)" % (q["omega_mean"], q["omega_std"], q["omega_samples"])
                        if q["omega_samples"] else "-")
        f.write("| %s | %.1f | %.1f | %+.1f | %s | %s | %s | %.1f | %.1f |\n"
                % (c, r["relative_throughput"], k["relative_throughput"],
                   k["relative_throughput"] - r["relative_throughput"], om(r), om(k),
                   "%.1f" % max_sag[c] if c in max_sag else "-", r["wall_time_s"], k["wall_time_s"]))
    d = [compliant[c]["relative_throughput"] - rigid[c]["relative_throughput"] for c in cases]
    f.write("\nMean difference %+.2f points over %d settings (rms %.2f).\n"
            % (sum(d) / len(d), len(d), (sum(v * v for v in d) / len(d)) ** 0.5))
print("plot_compliant: %d settings -> %s" % (len(cases), out))
