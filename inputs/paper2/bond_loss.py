#!/usr/bin/python3
"""Where the bonds of an agglomerate break early in a separator run.

    /usr/bin/python3 inputs/paper2/bond_loss.py AGGLOMERATE.h5 RUN_CHECKPOINT.h5 [--bins N]

AGGLOMERATE.h5 is the state the run imported (tuberflow agglomerate, trough frame: floor z = 0),
RUN_CHECKPOINT.h5 the run's checkpoint a short time later (tuberflow separator with
Simulation/end time = t and Output/final checkpoint = true). A bond is a pair record whose bond
state (dem::bond_slot::state, the first of the last 12 history values) is 1 (intact); the script
lists the soil-soil and potato-soil bonds intact in the first file and says which of them are no
longer intact in the second, by the bond's position in the agglomerate at import (height above
the trough floor, x along it, distance from the nearest side face), with each sphere's
displacement relative to the bed's mean motion. Needs python3-h5py (Debian).
"""
import argparse
import sys

import h5py
import numpy as np

BOND_STATE_FROM_END = 12
BOND_INTACT = 1.0


def load(path):
    with h5py.File(path, "r") as f:
        d = {k: f[k][...] for k in ("id", "radius", "position", "clump")}
        for k in ("id", "radius", "clump"):
            d[k] = d[k].ravel()
        d["time"] = float(f.attrs["time"])
        data = f["pair_data"][...]
        d["owner"] = f["pair_owner"][...].ravel()
        d["key"] = f["pair_key"][...].ravel()
        d["state"] = data[:, data.shape[1] - BOND_STATE_FROM_END] if len(data) else np.zeros(0)
    return d


def intact_pairs(d):
    keep = (d["state"] == BOND_INTACT) & (d["owner"] < d["key"])
    return set(zip(d["owner"][keep].tolist(), d["key"][keep].tolist()))


def table(name, values, broken, edges, unit):
    counts, _ = np.histogram(values, bins=edges)
    lost, _ = np.histogram(values[broken], bins=edges)
    print("  %s:" % name)
    for k in range(len(counts)):
        if counts[k]:
            print("    %7.1f - %7.1f %s: %6d bonds, %5.1f %% broken" % (edges[k], edges[k + 1], unit, counts[k],
                                                                   100.0 * lost[k] / counts[k]))


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("start")
    ap.add_argument("end")
    ap.add_argument("--bins", type=int, default=8)
    args = ap.parse_args()
    a, b = load(args.start), load(args.end)
    bonds0, bonds1 = intact_pairs(a), intact_pairs(b)
    idx = {int(g): k for k, g in enumerate(a["id"])}
    idx_end = {int(g): k for k, g in enumerate(b["id"])}
    pairs = np.array(sorted(bonds0), dtype=np.int64)
    broken = np.array([(int(p), int(q)) not in bonds1 for p, q in pairs])
    i = np.array([idx[int(p)] for p in pairs[:, 0]])
    j = np.array([idx[int(q)] for q in pairs[:, 1]])
    potato = (a["clump"][i] != 0) | (a["clump"][j] != 0)
    soil = a["clump"] == 0
    x = a["position"]
    lo, hi = x[soil].min(axis=0), x[soil].max(axis=0)
    mid = 0.5 * (x[i] + x[j])
    print("%s (t = %.3f s) -> %s (t = %.3f s)" % (args.start, a["time"], args.end, b["time"]))
    for cls, sel in (("soil-soil", ~potato), ("potato-soil", potato)):
        print("%s: %d intact at the start, %d no longer intact (%.1f %%)" % (cls, sel.sum(), broken[sel].sum(),
                                                                            100.0 * broken[sel].mean()))
    sel = ~potato
    z = 1e3 * (mid[sel, 2] - lo[2])
    table("soil-soil by height above the bed's bottom", z, broken[sel],
          np.linspace(0, z.max() + 1e-9, args.bins + 1), "mm")
    xs = 1e3 * (mid[sel, 0] - lo[0])
    table("soil-soil by x along the bed", xs, broken[sel], np.linspace(0, xs.max() + 1e-9, args.bins + 1), "mm")
    side = 1e3 * np.minimum(mid[sel, 1] - lo[1], hi[1] - mid[sel, 1])
    table("soil-soil by distance from the nearest side face", side, broken[sel],
          np.linspace(0, side.max() + 1e-9, args.bins + 1), "mm")
    # displacement of the soil spheres still present, relative to the bed's mean motion
    common = [int(g) for g in a["id"][soil] if int(g) in idx_end]
    ka = np.array([idx[g] for g in common])
    kb = np.array([idx_end[g] for g in common])
    disp = b["position"][kb] - a["position"][ka]
    mean = disp.mean(axis=0)
    rel = disp - mean
    zs = a["position"][ka, 2] - lo[2]
    print("  mean soil displacement (device frame) %s mm; relative displacement rms %.3f mm"
          % (np.array2string(1e3 * mean, precision=2), 1e3 * np.sqrt((rel ** 2).sum(axis=1).mean())))
    edges = np.linspace(0, zs.max() + 1e-9, args.bins + 1)
    for k in range(args.bins):
        m = (zs >= edges[k]) & (zs < edges[k + 1])
        if m.any():
            print("    height %5.0f - %5.0f mm: mean relative displacement x %+.3f, z %+.3f mm"
                  % (1e3 * edges[k], 1e3 * edges[k + 1], 1e3 * rel[m, 0].mean(), 1e3 * rel[m, 2].mean()))
    return 0


if __name__ == "__main__":
    sys.exit(main())
