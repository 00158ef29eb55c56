#!/usr/bin/env python3
"""usage: check_sweep.py DIR CASE... -- DIR/sweep.csv has the required columns and one row per case
in the given order, and each row's results equal DIR/<case>/summary.json."""
import csv
import json
import sys

d, cases = sys.argv[1], sys.argv[2:]
required = ["belt_speed_m_per_min", "head_angle_deg", "base_height_mm", "potato_set",
            "relative_throughput", "omega_mean", "omega_std"]
rows = list(csv.DictReader(open(d + "/sweep.csv")))
ok = True
def check(cond, what):
    global ok
    print(("ok  " if cond else "FAIL") + "  " + what)
    ok = ok and cond
check(all(c in rows[0] for c in required), "columns " + ", ".join(required))
check([r["case"] for r in rows] == cases, "one row per case, in order: %s" % [r["case"] for r in rows])
for r in rows:
    s = json.load(open("%s/%s/summary.json" % (d, r["case"])))
    check(abs(float(r["relative_throughput"]) - s["relative_throughput"]) <= 1e-6 * max(1, s["relative_throughput"]),
          "%s: relative_throughput %s = summary %g" % (r["case"], r["relative_throughput"], s["relative_throughput"]))
    check(abs(float(r["omega_mean"]) - s["omega_after_impact"]["mean"]) <= 1e-6 * max(1, abs(s["omega_after_impact"]["mean"])),
          "%s: omega_mean = summary" % r["case"])
    check(float(r["head_angle_deg"]) == s["rig"]["head_angle_deg"], "%s: head angle" % r["case"])
sys.exit(0 if ok else 1)
