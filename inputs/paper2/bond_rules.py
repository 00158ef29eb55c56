#!/usr/bin/python3
"""Bond formation rules of the Paper 2 agglomerate, evaluated on saved bed states.

    /usr/bin/python3 inputs/paper2/bond_rules.py DIR [DIR ...] [--json OUT.json]

DIR holds the states of `tuberflow agglomerate CASE.prm --output DIR --stage-states`
(settled.h5, compressed.h5, released.h5, agglomerate.h5; dem checkpoints, dem/src/output.cc).
For every state it lists the pair surface gaps h = |x_b - x_a| - R_a - R_b [m] of soil-soil pairs
(free spheres) and potato-soil pairs (a clump member and a free sphere), and prints the bond
count each candidate rule would give in that state:

  gap < g                       one threshold g on the physical gap (g = 0: touching spheres)
  ratio k                       contact spheres k R overlap: d < k (R_a + R_b) (tuberflow's rule)
  soil-only contact radius      only the soil has a contact radius R_c = 5.5 mm (the potato's is
                                its physical radius): d < R_a^c + R_b^c, i.e. h_ss < 1 mm, h_ps < 0.5 mm
and the thresholds that would reproduce the paper's counts (5,771 soil-soil, 2,854 potato-soil for
12,732 soil spheres; scaled by soil count and potato count for the reduced and tiny beds).
In agglomerate.h5 it also counts the intact bonds stored with the pairs and their gaps.
Needs python3-h5py and python3-scipy (Debian).
"""
import argparse
import json
import os
import sys

import h5py
import numpy as np
from scipy.spatial import cKDTree

PAPER_SOIL, PAPER_POTATOES, PAPER_SS, PAPER_PS = 12732, 4, 5771, 2854
SOIL_CONTACT_EXCESS = 0.0005  # [m] contact radius 5.5 mm - physical radius 5 mm (Sec. 2.2.2)
BOND_STATE_FROM_END = 12      # dem::bond_slot::count: the bond state is the first of the last 12
BOND_INTACT = 1.0


def load(path):
    with h5py.File(path, "r") as f:
        s = {k: f[k][...] for k in ("id", "radius", "position", "clump", "material")}
        s["id"] = s["id"].ravel()
        s["radius"] = s["radius"].ravel()
        s["clump"] = s["clump"].ravel()
        s["material"] = s["material"].ravel()
        s["time"] = float(f.attrs["time"])
        if "pair_owner" in f and f["pair_owner"].shape[0] > 0:
            s["pair_owner"] = f["pair_owner"][...].ravel()
            s["pair_key"] = f["pair_key"][...].ravel()
            data = f["pair_data"][...]
            s["bond_state"] = data[:, data.shape[1] - BOND_STATE_FROM_END]
    return s


def pair_gaps(s):
    """Surface gaps [m] of all soil-soil and potato-soil pairs with gap < 5 mm (KD-tree)."""
    x, R, clump = s["position"], s["radius"], s["clump"]
    soil = np.where(clump == 0)[0]
    member = np.where(clump != 0)[0]
    Rs = R[soil].max()
    tree = cKDTree(x[soil])
    reach = 0.005
    ss = tree.query_pairs(2 * Rs + reach, output_type="ndarray")
    i, j = soil[ss[:, 0]], soil[ss[:, 1]]
    g_ss = np.linalg.norm(x[j] - x[i], axis=1) - R[i] - R[j]
    ps_gaps, ps_pairs = [], []
    for m in member:
        near = tree.query_ball_point(x[m], R[m] + Rs + reach)
        if near:
            k = soil[np.array(near)]
            g = np.linalg.norm(x[k] - x[m], axis=1) - R[k] - R[m]
            ps_gaps.append(g)
            ps_pairs.append(np.column_stack([np.full(len(k), m), k]))
    g_ps = np.concatenate(ps_gaps) if ps_gaps else np.zeros(0)
    return {"soil": len(soil), "potatoes": len(np.unique(clump[member])), "g_ss": g_ss,
            "ss_pairs": np.column_stack([i, j]), "g_ps": g_ps,
            "ps_pairs": np.concatenate(ps_pairs) if ps_pairs else np.zeros((0, 2), int),
            "R_member": R[member], "member": member}


def threshold_for(gaps, target):
    """Gap threshold g at which the count of gaps < g equals target [m]."""
    if target <= 0 or len(gaps) == 0:
        return float("nan")
    g = np.sort(gaps)
    return float(g[min(int(target), len(g)) - 1])


def analyse(path):
    s = load(path)
    p = pair_gaps(s)
    R_soil = float(s["radius"][s["clump"] == 0].max())
    R_pair_member = s["radius"][p["ps_pairs"][:, 0]] if len(p["ps_pairs"]) else np.zeros(0)
    scale_ss = p["soil"] / PAPER_SOIL
    scale_ps = p["potatoes"] / PAPER_POTATOES
    target_ss, target_ps = PAPER_SS * scale_ss, PAPER_PS * scale_ps
    res = {"file": path, "time_s": s["time"], "soil": p["soil"], "potatoes": p["potatoes"],
           "paper_scaled": {"soil_soil": target_ss, "potato_soil": target_ps}, "rules": {}}
    for g in (-1e-3, -5e-4, -2e-4, -1e-4, 0.0, 1e-4, 2e-4, 5e-4, 1e-3):
        res["rules"]["gap < %+.1f mm" % (1e3 * g)] = [int((p["g_ss"] < g).sum()), int((p["g_ps"] < g).sum())]
    for k in (1.05, 1.1):
        res["rules"]["ratio %.2f" % k] = [int((p["g_ss"] < (k - 1) * 2 * R_soil).sum()),
                                          int((p["g_ps"] < (k - 1) * (R_pair_member + R_soil)).sum())]
    res["rules"]["soil-only contact radius"] = [int((p["g_ss"] < 2 * SOIL_CONTACT_EXCESS).sum()),
                                                int((p["g_ps"] < SOIL_CONTACT_EXCESS).sum())]
    res["threshold_for_paper_mm"] = {"soil_soil": 1e3 * threshold_for(p["g_ss"], target_ss),
                                     "potato_soil": 1e3 * threshold_for(p["g_ps"], target_ps)}
    # per-sphere coordination of the touching pairs (gap < 0)
    n = len(s["radius"])
    z = np.bincount(p["ss_pairs"][p["g_ss"] < 0].ravel(), minlength=n)[s["clump"] == 0]
    res["touching_soil_coordination_mean"] = float(z.mean())
    res["gap_quantiles_soil_soil_mm"] = {q: 1e3 * float(np.quantile(p["g_ss"], q))
                                         for q in (0.01, 0.05, 0.1, 0.25, 0.5)}
    hist, edges = np.histogram(1e3 * p["g_ss"], bins=np.arange(-3.0, 5.01, 0.1))
    res["gap_histogram_soil_soil"] = {"edges_mm": [round(e, 2) for e in edges.tolist()], "counts": hist.tolist()}
    if "bond_state" in s:
        intact = s["bond_state"] == BOND_INTACT
        # records are stored once per owner (both members): count pairs with owner < key
        lo = s["pair_owner"] < s["pair_key"]
        ids = s["id"]
        index = {int(g): k for k, g in enumerate(ids)}
        a = np.array([index[int(o)] for o in s["pair_owner"][intact & lo]], dtype=int)
        b = np.array([index[int(o)] for o in s["pair_key"][intact & lo]], dtype=int)
        if len(a):
            ca, cb = s["clump"][a] != 0, s["clump"][b] != 0
            gap = np.linalg.norm(s["position"][b] - s["position"][a], axis=1) - s["radius"][a] - s["radius"][b]
            res["intact_bonds"] = {"soil_soil": int((~ca & ~cb).sum()), "potato_soil": int((ca ^ cb).sum()),
                                   "soil_soil_gap_quantiles_mm": {q: 1e3 * float(np.quantile(gap[~ca & ~cb], q))
                                                                  for q in (0.05, 0.5, 0.95)}}
    return res


def memory_rule(compressed_path, released_path):
    """Pairs pressed together under the load and still in contact reach after the release:
    for each class, the counts of pairs with released gap below the contact threshold (ratio 1.1:
    soil-soil 1 mm, potato-soil 0.1 (R_m + R_s); or the physical 0.5 mm) whose gap in the
    compressed bed was below -delta, and the delta that gives the paper's count."""
    sc, sr = load(compressed_path), load(released_path)
    pr = pair_gaps(sr)
    # gaps of the same pairs (by global id) in the compressed state
    index_c = {int(g): k for k, g in enumerate(sc["id"])}
    xc, Rc = sc["position"], sc["radius"]
    out = {}
    R_soil = float(sr["radius"][sr["clump"] == 0].max())
    for cls, pairs, gaps in (("soil_soil", pr["ss_pairs"], pr["g_ss"]), ("potato_soil", pr["ps_pairs"], pr["g_ps"])):
        ia = np.array([index_c[int(g)] for g in sr["id"][pairs[:, 0]]], dtype=int)
        ib = np.array([index_c[int(g)] for g in sr["id"][pairs[:, 1]]], dtype=int)
        g_c = np.linalg.norm(xc[ib] - xc[ia], axis=1) - Rc[ia] - Rc[ib]
        Rsum = sr["radius"][pairs[:, 0]] + sr["radius"][pairs[:, 1]]
        target = (PAPER_SS * pr["soil"] / PAPER_SOIL if cls == "soil_soil"
                  else PAPER_PS * pr["potatoes"] / PAPER_POTATOES)
        res = {}
        for name, reach in (("ratio 1.1", 0.1 * Rsum), ("gap 0.5 mm", np.full(len(gaps), SOIL_CONTACT_EXCESS)),
                            ("touching", np.zeros(len(gaps)))):
            within = gaps < reach
            res[name] = {"released_within": int(within.sum()),
                         "compressed_overlap_threshold_mm_for_paper": -1e3 * threshold_for(g_c[within], target)}
            for delta in (0.5e-3, 1e-3, 1.5e-3, 2e-3, 2.5e-3, 3e-3):
                res[name]["compressed overlap > %.1f mm" % (1e3 * delta)] = int((within & (g_c < -delta)).sum())
        out[cls] = res
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("dirs", nargs="+")
    ap.add_argument("--json")
    args = ap.parse_args()
    all_res = []
    for d in args.dirs:
        for name in ("settled.h5", "compressed.h5", "released.h5", "agglomerate.h5"):
            path = os.path.join(d, name)
            if not os.path.exists(path):
                continue
            r = analyse(path)
            all_res.append(r)
            print("%s  t = %.4f s  soil %d  potatoes %d  (paper scaled: soil-soil %.0f, potato-soil %.0f)"
                  % (path, r["time_s"], r["soil"], r["potatoes"], r["paper_scaled"]["soil_soil"],
                     r["paper_scaled"]["potato_soil"]))
            print("  touching soil coordination %.2f; soil-soil gap quantiles [mm] %s"
                  % (r["touching_soil_coordination_mean"],
                     ", ".join("%g: %.3f" % (q, v) for q, v in r["gap_quantiles_soil_soil_mm"].items())))
            for k, (ss, ps) in r["rules"].items():
                print("  %-26s soil-soil %7d (%.2fx paper)  potato-soil %6d (%.2fx)"
                      % (k, ss, ss / r["paper_scaled"]["soil_soil"], ps, ps / r["paper_scaled"]["potato_soil"]))
            print("  threshold for the paper's counts: soil-soil gap < %.3f mm, potato-soil gap < %.3f mm"
                  % (r["threshold_for_paper_mm"]["soil_soil"], r["threshold_for_paper_mm"]["potato_soil"]))
            if "intact_bonds" in r:
                print("  intact bonds stored: %s" % r["intact_bonds"])
    for d in args.dirs:
        c, r = os.path.join(d, "compressed.h5"), os.path.join(d, "released.h5")
        if os.path.exists(c) and os.path.exists(r):
            m = memory_rule(c, r)
            all_res.append({"memory_rule": m, "dir": d})
            print("%s: pairs within reach after the release that were pressed under the load" % d)
            for cls, res in m.items():
                for name, v in res.items():
                    print("  %-11s released %-10s %s" % (cls, name, v))
    if args.json:
        with open(args.json, "w") as f:
            json.dump(all_res, f, indent=1)
    return 0


if __name__ == "__main__":
    sys.exit(main())
