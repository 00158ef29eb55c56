#!/usr/bin/env python3
"""Sag of the Paper 1 rig's compliant belt under its own weight at t = 0 against beam-string theory.

usage: compliant_sag.py PART.prm HEAD_ANGLE_DEG SERIES_COARSE.csv SERIES_FINE.csv [E_PA]

E_PA: the Young's modulus the runs gave the strap (Coupling/part Young's modulus) instead of the
part file's. The stretch is the part file's, so the tension scales with E and the sag with 1/E.

The strap (inputs/paper1/belt_strap.prm) is a tensioned strip clamped at both sprockets' tangent
points, pre-stretched from L0 to L and loaded by its weight normal to the strand, q = rho A0 g
cos(alpha) L0 / L per current length. Tension from the part's compressible neo-Hookean law,
W = mu/2 (I1 - 3) - mu ln J + lambda/2 (ln J)^2, in uniaxial stretch l1 = (L / L0)(1 + 8/3 (d/L)^2)
(the sag's own elongation), lateral stretch t from tau_2 = mu (t^2 - 1) + lambda ln J = 0:
T = A0 tau_1 / l1. Mid-span deflection of a tensioned clamped-clamped beam (bending stiffness
E I, k = sqrt(T / E I)): d = q L^2 / (8 T) - q L / (2 T k) tanh(k L / 4) (Timoshenko & Gere,
beam-columns under transverse load). The rods' sag (timeseries.csv, first row, the rod nearest
mid-span; within pitch/2 of it the sag differs by < 3e-4 relative) from two FEM meshes h and h/2
(the clamps' boundary layer, 1/k = 16 mm, is not resolved by the coarse cells: first order),
Richardson-extrapolated with the observed order, must agree with d within 1.5 %.
"""
import csv
import math
import re
import sys


def key(text, name):
    m = re.search(r"^\s*set\s+" + re.escape(name) + r"\s*=\s*([^#\n]+)", text, re.M)
    if not m:
        sys.exit("compliant_sag: no key '%s' in the part file" % name)
    return m.group(1).strip()


def first_sag(path):
    with open(path) as f:
        row = next(csv.DictReader(f))
    return float(row["belt_sag_m"])


def main():
    part, alpha_deg, coarse, fine = sys.argv[1], float(sys.argv[2]), sys.argv[3], sys.argv[4]
    text = open(part).read()
    E = float(sys.argv[5]) if len(sys.argv) > 5 else float(key(text, "Young's modulus"))
    nu = float(key(text, "Poisson's ratio"))
    rho = float(key(text, "Density"))
    L0 = float(key(text, "Length"))
    b = float(key(text, "Width"))
    h = float(key(text, "Height"))
    L = L0 + float(key(text, "Prescribed displacement").split(",")[0])
    g, alpha = 9.81, math.radians(alpha_deg)
    mu = E / (2 * (1 + nu))
    lam = E * nu / ((1 + nu) * (1 - 2 * nu))
    A0 = b * h
    q = rho * A0 * g * math.cos(alpha) * L0 / L

    def tension(l1):
        lo, hi = 0.5, 1.0
        for _ in range(200):  # bisection for the lateral stretch
            t = 0.5 * (lo + hi)
            if mu * (t * t - 1) + lam * math.log(l1 * t * t) > 0:
                hi = t
            else:
                lo = t
        tau1 = mu * (l1 * l1 - 1) + lam * math.log(l1 * t * t)
        return A0 * tau1 / l1, t

    d = 0.0
    for _ in range(100):  # fixed point: the sag lengthens the strap and raises T
        T, t = tension((L / L0) * (1 + 8.0 / 3.0 * (d / L) ** 2))
        EI = E * (b * t) * (h * t) ** 3 / 12
        k = math.sqrt(T / EI)
        d = q * L * L / (8 * T) - q * L / (2 * T * k) * math.tanh(k * L / 4)
    s_h, s_h2 = first_sag(coarse), first_sag(fine)
    ok = True
    # First order (18, 36, 72 cells gave 19.417, 19.912, 20.157 mm: the changes halve), so the
    # extrapolation is s(h/2) + (s(h/2) - s(h)); refining must move the sag towards theory.
    extrapolated = 2 * s_h2 - s_h
    err = (extrapolated - d) / d
    print("compliant_sag: E = %.4g Pa, T = %.1f N, k L = %.1f, theory d = %.4f mm; FEM %.4f (h), %.4f (h/2) mm, "
          "extrapolated %.4f mm: %+.2f %% (allowed 1.5 %%)"
          % (E, T, k * L, 1e3 * d, 1e3 * s_h, 1e3 * s_h2, 1e3 * extrapolated, 100 * err))
    if not (s_h < s_h2 < d * 1.015):
        print("compliant_sag: refining the strap must increase its sag towards theory")
        ok = False
    if abs(err) > 0.015:
        ok = False
    sys.exit(0 if ok else 1)


if __name__ == "__main__":
    main()
