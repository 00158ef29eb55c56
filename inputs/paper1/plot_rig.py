#!/usr/bin/env python3
"""Side view of a Paper 1 rig run (cf. the paper's Figure 6): tubers coloured by their angular
velocity about the plate axis, with the belt, plate and box of rig.prm's default geometry.

usage: /usr/bin/python3 plot_rig.py RUN_DIR HEAD_ANGLE_DEG BASE_HEIGHT_M FRAME[,FRAME...] OUT.png
(RUN_DIR from `tuberflow run ... --set "Output/snapshot interval=0.1"`; needs h5py, matplotlib)
"""
import math
import sys

import h5py
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
from matplotlib.collections import PatchCollection
from matplotlib.patches import Circle

run, alpha, base, frames, out = sys.argv[1], float(sys.argv[2]), float(sys.argv[3]), sys.argv[4], sys.argv[5]
# rig.prm defaults (A3, A5, A6)
L, Rs, rod, side = 1.8, 0.06, 0.011, 0.25
plate_top, plate_len, box_len, box_h, box_floor, overhang = 0.75, 0.8, 0.8, 0.3, 0.02, 0.15
a = math.radians(alpha)
head = (0.0, base)
tail = (-L * math.cos(a), base - L * math.sin(a))
frames = [int(f) for f in frames.split(",")]
cols = min(2, len(frames))
rows = (len(frames) + cols - 1) // cols
fig, axs = plt.subplots(rows, cols, figsize=(6.2 * cols, 3.2 * rows), squeeze=False)
axs = list(axs.flat)
for ax, f in zip(axs, frames):
    h = h5py.File("%s/snapshots/particles_%06d.h5" % (run, f), "r")
    x, r, w = h["position"][:], h["radius"][:, 0], h["angular_velocity"][:, 1]
    pc = PatchCollection([Circle((xi[0], xi[2]), ri) for xi, ri in zip(x, r)], cmap="coolwarm", alpha=0.8)
    pc.set_array(w)
    pc.set_clim(-80, 80)
    ax.add_collection(pc)
    up = (-math.sin(a), math.cos(a))
    for s in (Rs, -Rs):  # strands of the rod chain
        ax.plot([tail[0] + s * up[0], head[0] + s * up[0]], [tail[1] + s * up[1], head[1] + s * up[1]], "k-", lw=1)
    for c in (tail, head):
        ax.add_patch(Circle(c, Rs, fill=False, lw=1))
    ax.plot([0, plate_len * math.cos(math.pi / 4)], [plate_top, plate_top - plate_len * math.sin(math.pi / 4)],
            color="dimgray", lw=3)
    x_low = plate_len * math.cos(math.pi / 4)
    x0 = x_low - overhang
    ax.plot([x0, x0 + box_len, x0 + box_len], [box_floor, box_floor, box_floor + box_h], color="saddlebrown", lw=2)
    ax.set_xlim(tail[0] - 0.3, x0 + box_len + 0.1)
    ax.set_ylim(0, base + 0.5)
    ax.set_aspect("equal")
    ax.set_title("t = %.1f s" % h.attrs.get("time", f * 0.1) if "time" in h.attrs else "frame %d" % f, fontsize=9)
    ax.set_xlabel("x [m]")
for ax in axs:
    ax.set_ylabel("z [m]")
fig.colorbar(pc, ax=axs, label="$\\omega_y$ [rad/s]", shrink=0.8)
fig.savefig(out, dpi=100)
print("wrote", out)
