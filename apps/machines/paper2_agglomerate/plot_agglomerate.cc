#include "machines/paper2_agglomerate/plot_agglomerate.h"

#include "util/process.h"

#include <fstream>
#include <iostream>

namespace tuberflow::apps
{
namespace
{
const char* plot_script =
    R"PY(# Plots the stages of `tuberflow agglomerate` from DIR/timeseries.csv -> DIR/stages.png
import csv, json, os, sys
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
d = sys.argv[1]
rows = list(csv.DictReader(open(os.path.join(d, "timeseries.csv"))))
s = json.load(open(os.path.join(d, "summary.json")))
t = [float(r["time_s"]) for r in rows]
col = lambda k: [float(r[k]) for r in rows]
fig, ax = plt.subplots(3, 1, figsize=(8, 9), sharex=True)
ax[0].plot(t, [f / 1e3 for f in col("plane_force_N")], label="load plane", lw=0.6)
ax[0].plot(t, [f / 1e3 for f in col("plane_force_filtered_N")], label="load plane, filtered (servo input)")
ax[0].plot(t, [f / 1e3 for f in col("trough_reaction_N")], label="trough reaction (floor + walls)", lw=0.8)
ax[0].axhline(s["load"]["target_N"] / 1e3, color="k", ls="--", lw=0.8, label="target")
ax[0].set_ylabel("force [kN]"); ax[0].legend(loc="upper left", fontsize=8)
ax[1].plot(t, [1e3 * z for z in col("plane_z_m")], color="C2")
ax[1].set_ylabel("plane height [mm]")
ax[2].plot(t, col("bonds_soil_soil_intact"), label="soil-soil intact")
ax[2].plot(t, col("bonds_potato_soil_intact"), label="potato-soil intact")
ax[2].axhline(s["paper"]["soil_soil_bonds"], color="C0", ls=":", lw=0.8, label="paper soil-soil")
ax[2].axhline(s["paper"]["potato_soil_bonds"], color="C1", ls=":", lw=0.8, label="paper potato-soil")
ax[2].set_ylabel("bonds"); ax[2].set_xlabel("time [s]"); ax[2].legend(loc="upper left", fontsize=8)
st = s["stages"]
for a in ax:
    for k in ("compress_start_s", "compress_end_s", "release_end_s", "bond_time_s"):
        a.axvline(st[k], color="gray", lw=0.6)
ax[0].set_title("%s: settle | compress + hold | release + relax; bonds %s (lines: stage ends, bonding)"
                % (s["case"], st["bond_moment"]), fontsize=9)
fig.tight_layout()
fig.savefig(os.path.join(d, "stages.png.part.png"), dpi=110)
os.replace(os.path.join(d, "stages.png.part.png"), os.path.join(d, "stages.png"))
)PY";
} // namespace

void plot_agglomerate(const std::string& python, const std::string& dir)
{
  const std::string script = dir + "/plot_agglomerate.py";
  std::ofstream(script) << plot_script;
  const int status = util::run_process({python, script, dir});
  if (status != 0)
    std::cout << "warning: plotting failed (" << python << " " << script << " exited with "
              << status << "); it needs matplotlib; stages.png not written" << std::endl;
}
} // namespace tuberflow::apps
