#!/usr/bin/env python3
"""Checks a coupled part carried by a wall motion (tests/data/coupled_moving_blade.prm).

The blade turns by theta about the y axis through the origin, then translates by d along x, with
nothing touching it, no gravity and a quasi-static part. Theory: an unloaded body whose clamp
moves rigidly moves rigidly (the neo-Hookean law is frame-indifferent). So at the end every
surface node X of the wall's STL sits at R_y(theta) X + d, and the run's largest surface
displacement (coupling.csv, max_deflection_m, last row) is max_k |R X_k + d - X_k|, computed here
from the STL alone, to 1e-6 of it (the STL's 7 digits); a wrong frame (the motion about the wrong
point, in the wrong sense, or rotation and translation composed in the wrong order) is off by
millimetres. The deformation left after the best rigid fit (max_deformation_m) must stay below
1e-9 m all along (Newton tolerance 1e-8 of the motion's size).
Usage: coupled_moving_wall.py RUN_DIR STL THETA_RAD D_X_M
"""
import csv
import math
import sys

run, stl, theta, dx = sys.argv[1], sys.argv[2], float(sys.argv[3]), float(sys.argv[4])
points = set()
with open(stl) as f:
    for line in f:
        w = line.split()
        if w and w[0] == "vertex":
            points.add(tuple(float(v) for v in w[1:4]))
c, s = math.cos(theta), math.sin(theta)


def moved(p):
    # Right-handed rotation about +y: x' = c x + s z, z' = -s x + c z; then + d along x.
    x, y, z = p
    return (c * x + s * z + dx, y, -s * x + c * z)


expected = max(math.dist(moved(p), p) for p in points)
rows = list(csv.DictReader(open(run + "/coupling.csv")))
got = float(rows[-1]["max_deflection_m"])
worst_deformation = max(float(r["max_deformation_m"]) for r in rows)
ok = abs(got - expected) <= 1e-6 * expected and worst_deformation <= 1e-9
print(f"{len(points)} STL vertices: max |R X + d - X| = {expected:.9g} m, run {got:.9g} m "
      f"(relative difference {abs(got - expected) / expected:.2e}, tolerance 1e-6); "
      f"largest deformation {worst_deformation:.3g} m (tolerance 1e-9 m)")
sys.exit(0 if ok else 1)
