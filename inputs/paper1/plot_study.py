#!/usr/bin/env python3
"""Plots a Paper 1 study made by `tuberflow sweep inputs/paper1/v*.prm --output DIR`.

usage: /usr/bin/python3 plot_study.py DIR [OUTDIR]    (needs python3-matplotlib)
Writes OUTDIR (default DIR) / study_throughput.png (T_rel per setting, cf. the paper's Figure 7),
study_omega.png (angular velocity after impact, mean +- std per setting, cf. Figure 9),
study_omega_histograms.png (distributions for the settings of Figure 8) and study_table.md.
"""
import csv
import os
import sys
from collections import defaultdict

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt

d = sys.argv[1]
out = sys.argv[2] if len(sys.argv) > 2 else d
os.makedirs(out, exist_ok=True)
rows = list(csv.DictReader(open(os.path.join(d, "sweep.csv"))))
for r in rows:
    for k in ("belt_speed_m_per_min", "head_angle_deg", "base_height_mm", "relative_throughput",
              "relative_throughput_count", "omega_mean", "omega_std", "wall_time_s"):
        r[k] = float(r[k])
    r["omega_samples"] = int(r["omega_samples"])

def setting(r):
    return (r["belt_speed_m_per_min"], r["head_angle_deg"])

# --- T_rel per (belt speed, head angle), every potato set and both base heights -------------
fig, ax = plt.subplots(figsize=(7, 4.2))
groups = defaultdict(list)
for r in rows:
    groups[setting(r)].append(r)
keys = sorted(groups)
colours = {20.0: "tab:blue", 60.0: "tab:red"}
for i, k in enumerate(keys):
    g = groups[k]
    for r in g:
        ax.plot(i, r["relative_throughput"], "o" if r["base_height_mm"] < 1100 else "^",
                color=colours.get(k[0], "k"), alpha=0.6, ms=6)
    mean = sum(r["relative_throughput"] for r in g) / len(g)
    ax.plot([i - 0.3, i + 0.3], [mean, mean], color=colours.get(k[0], "k"), lw=2.5)
ax.set_xticks(range(len(keys)))
ax.set_xticklabels(["%g m/min\n%g deg" % k for k in keys])
ax.set_ylabel("relative throughput $T_{rel}$ (Eq. 2) [%]")
ax.set_ylim(0, 100)
ax.set_title("Simulated relative throughput per setting (bar: mean over the potato sets)")
ax.plot([], [], "ko", label="base height L = 1050 mm")
ax.plot([], [], "k^", label="base height H = 1170 mm")
ax.legend(loc="upper right", fontsize=8)
ax.grid(alpha=0.3)
fig.tight_layout()
fig.savefig(os.path.join(out, "study_throughput.png"), dpi=110)

# --- angular velocity after impact: mean +- std per setting and base height ------------------
fig, ax = plt.subplots(figsize=(7, 4.2))
for i, k in enumerate(keys):
    for h, dx, m in ((1050.0, -0.12, "o"), (1170.0, 0.12, "^")):
        g = [r for r in groups[k] if abs(r["base_height_mm"] - h) < 1 and r["omega_samples"] > 0]
        if not g:
            continue
        n = sum(r["omega_samples"] for r in g)
        mean = sum(r["omega_mean"] * r["omega_samples"] for r in g) / n
        # pooled spread: within-set variances plus the spread of the set means
        var = sum((r["omega_samples"] - 1) * r["omega_std"] ** 2 + r["omega_samples"] * (r["omega_mean"] - mean) ** 2
                  for r in g) / max(1, n - 1)
        ax.errorbar(i + dx, mean, yerr=var ** 0.5, fmt=m, color=colours.get(k[0], "k"), capsize=4)
        ax.annotate("%d" % n, (i + dx, mean), textcoords="offset points", xytext=(6, -3), fontsize=7)
ax.set_xticks(range(len(keys)))
ax.set_xticklabels(["%g m/min\n%g deg" % k for k in keys])
ax.set_ylabel("angular velocity after impact $\\omega_y$ [rad/s]")
ax.set_title("Angular velocity after the first plate impact (mean $\\pm$ std; n tubers)")
ax.plot([], [], "ko", label="L = 1050 mm")
ax.plot([], [], "k^", label="H = 1170 mm")
ax.legend(fontsize=8)
ax.grid(alpha=0.3)
fig.tight_layout()
fig.savefig(os.path.join(out, "study_omega.png"), dpi=110)

# --- histograms for the settings of the paper's Figure 8 -------------------------------------
panels = [((20.0, 20.0, 1050.0), "20 m/min, 20 deg, L"), ((20.0, 20.0, 1170.0), "20 m/min, 20 deg, H"),
          ((60.0, 20.0, 1050.0), "60 m/min, 20 deg, L"), ((60.0, 20.0, 1170.0), "60 m/min, 20 deg, H")]
fig, axs = plt.subplots(1, len(panels), figsize=(13, 3.4), sharey=True)
for ax, (key, title) in zip(axs, panels):
    w = []
    for r in rows:
        if (r["belt_speed_m_per_min"], r["head_angle_deg"], r["base_height_mm"]) == key:
            f = os.path.join(d, r["case"], "omega_samples.csv")
            if os.path.exists(f):
                w += [float(x["omega_rad_per_s"]) for x in csv.DictReader(open(f))]
    if w:
        ax.hist(w, bins=range(-60, 141, 10), color="tab:green", alpha=0.75, edgecolor="k")
        ax.set_title("%s (n = %d)" % (title, len(w)), fontsize=9)
    ax.set_xlabel("$\\omega_y$ after impact [rad/s]")
axs[0].set_ylabel("tubers")
fig.tight_layout()
fig.savefig(os.path.join(out, "study_omega_histograms.png"), dpi=110)

# --- table ------------------------------------------------------------------------------------
with open(os.path.join(out, "study_table.md"), "w") as t:
    t.write("| setting | base | set | tubers | mean mass g | T_rel % (mass) | T_rel % (count) | omega mean rad/s | omega std rad/s | samples | belt empty | wall s |\n")
    t.write("|---|---|---|---|---|---|---|---|---|---|---|---|\n")
    for r in rows:
        t.write("| %g m/min, %g deg | %s | %s | %s | %.1f | %.1f | %.1f | %.1f | %.1f | %d | %s | %.1f |\n" % (
            r["belt_speed_m_per_min"], r["head_angle_deg"], "L" if r["base_height_mm"] < 1100 else "H",
            r["potato_set"], r["tuber_count"], float(r["mean_tuber_mass_g"]), r["relative_throughput"],
            r["relative_throughput_count"], r["omega_mean"], r["omega_std"], r["omega_samples"],
            r["belt_empty"], r["wall_time_s"]))
print("wrote", ", ".join(os.path.join(out, f) for f in ("study_throughput.png", "study_omega.png",
                                                        "study_omega_histograms.png", "study_table.md")))
