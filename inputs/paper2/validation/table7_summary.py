#!/usr/bin/env python3
"""The separator against Table 7 from `tuberflow validate` reports (compare, diagnose, loop):
per setting the paper's value and the model's (every comparison of each report: e.g. a
diagnosis's baseline and its run at the best candidate's values, or a compare run with a
candidate's values set), the rms distance per
response, and the main effects of the three factors (mean of the +1 level minus mean of the -1
level over the Box-Behnken edge settings).

    /usr/bin/python3 table7_summary.py BASELINE/report.json [OTHER/report.json ...]
"""
import json
import math
import sys

RESPONSES = ["debris_removal_rate", "bond_breakage_potato_soil", "bond_breakage_soil_soil"]
SHORT = {"debris_removal_rate": "removal", "bond_breakage_potato_soil": "potato-soil",
         "bond_breakage_soil_soil": "soil-soil"}
FACTORS = [("tilt_angle_deg", 30, 60), ("blade_speed_m_s", 0.4, 0.8), ("chain_speed_m_s", 0.151, 0.453)]


def values(comparison):
    """{(setting, observable): (measured, simulated)} of the value statistic."""
    return {(t["setting"], t["observable"]): (t["measured"], t["simulated"])
            for t in comparison["residuals"] if t["statistic"] == "value"}


def main_effects(settings, v, which):
    out = {}
    for q in RESPONSES:
        row = []
        for name, lo, hi in FACTORS:
            hi_vals = [v[(i, q)][which] for i, s in enumerate(settings) if math.isclose(s[name], hi)]
            lo_vals = [v[(i, q)][which] for i, s in enumerate(settings) if math.isclose(s[name], lo)]
            row.append(sum(hi_vals) / len(hi_vals) - sum(lo_vals) / len(lo_vals))
        out[q] = row
    return out


def main():
    runs = []
    for k, path in enumerate(sys.argv[1:]):
        r = json.load(open(path))
        if k == 0:
            settings = [s["values"] for s in r["settings"]]
        fixed = r.get("fixed_overrides") or []
        label = "run%d" % k if fixed else "baseline"
        print("%s: %s %s" % (label, path, ", ".join("%s = %s" % (o["key"], o["value"]) for o in fixed)))
        runs.append((label, r["stages"][0]["comparison"]))
        for stage in r["stages"][1:]:  # e.g. a diagnosis's run at its best candidate's values
            if stage.get("comparison"):
                print("  %s: %s" % (stage["name"], ", ".join(
                    "%s = %s" % (o["key"], o["value"]) for o in stage.get("overrides") or [])))
                runs.append((stage["name"].lstrip("+").split(" ")[0], stage["comparison"]))
    print()
    vals = [(label, values(c)) for label, c in runs]
    head = "| tilt / blade / chain | " + " | ".join(
        "%s: paper / %s" % (SHORT[q], " / ".join(l.split(" ")[0] for l, _ in vals)) for q in RESPONSES) + " |"
    print(head)
    print("|---" * (1 + len(RESPONSES)) + "|")
    for i, s in enumerate(settings):
        cells = []
        for q in RESPONSES:
            m = vals[0][1][(i, q)][0]
            cells.append("%.1f / %s" % (m, " / ".join("%.1f" % v[(i, q)][1] for _, v in vals)))
        print("| %g / %g / %g | %s |" % (s["tilt_angle_deg"], s["blade_speed_m_s"], s["chain_speed_m_s"], " | ".join(cells)))
    print()
    for label, v in vals:
        d = {q: [v[(i, q)][1] - v[(i, q)][0] for i in range(len(settings))] for q in RESPONSES}
        print("%s: model - paper over %d settings: %s" % (label, len(settings), "; ".join(
            "%s mean %+.1f rms %.1f" % (SHORT[q], sum(d[q]) / len(d[q]), math.sqrt(sum(x * x for x in d[q]) / len(d[q])))
            for q in RESPONSES)))
    print()
    paper = main_effects(settings, vals[0][1], 0)
    print("main effects (+1 minus -1 level, edge settings) tilt / blade / chain:")
    for q in RESPONSES:
        line = "  %-12s paper %s" % (SHORT[q], " / ".join("%+.2f" % x for x in paper[q]))
        for label, v in vals:
            e = main_effects(settings, v, 1)[q]
            signs = sum((a > 0) == (b > 0) for a, b in zip(e, paper[q]))
            line += " | %s %s (%d of 3 signs)" % (label.split(" ")[0], " / ".join("%+.2f" % x for x in e), signs)
        print(line)


if __name__ == "__main__":
    main()
