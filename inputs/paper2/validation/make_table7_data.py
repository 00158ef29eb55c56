#!/usr/bin/env python3
"""Table 7 of Paper 2 (../table7.csv) in the measurement format of `tuberflow validate`
(apps/validate/README.md, "Data format"): one `mean` row per setting and response.

Table 7 is itself the paper's DEM study: 17 runs, the centre setting (45 deg, 0.6 m/s,
0.302 m/s) five times. Its only statement of scatter is the spread of those five runs, so:
  - the centre setting is one setting: the mean of its five runs, standard error s / sqrt(5),
    n = 5;
  - each of the 12 other runs: its value, standard error s (one run), n = 1;
where s is the sample standard deviation of the five centre runs of that response. That is the
paper's replicate scatter at one setting, taken as the same at every setting (stated in the file).

    /usr/bin/python3 make_table7_data.py [../table7.csv] [table7_measurements.csv]
"""
import csv
import statistics
import sys

RESPONSES = ["debris_removal_rate", "bond_breakage_potato_soil", "bond_breakage_soil_soil"]
FACTORS = ["tilt_angle_deg", "blade_speed_m_s", "chain_speed_m_s"]


def main():
    src = sys.argv[1] if len(sys.argv) > 1 else "../table7.csv"
    dst = sys.argv[2] if len(sys.argv) > 2 else "table7_measurements.csv"
    with open(src) as f:
        rows = list(csv.DictReader(line for line in f if not line.startswith("#")))
    settings = {}
    for r in rows:
        settings.setdefault(tuple(r[k] for k in FACTORS), []).append(r)
    centre = [v for v in settings.values() if len(v) > 1]
    if len(centre) != 1 or len(centre[0]) != 5:
        sys.exit("expected one setting repeated five times (the centre runs)")
    sd = {q: statistics.stdev(float(r[q]) for r in centre[0]) for q in RESPONSES}
    with open(dst + ".tmp", "w") as f:
        f.write("# Paper 2, Table 7 (the 17 Box-Behnken runs, triangular rack), written by\n"
                "# make_table7_data.py from ../table7.csv. Uncertainty: the sample standard deviation s\n"
                "# of the five centre runs per response (%s), the same at every\n"
                "# setting; the centre setting is the mean of its five runs (s / sqrt 5, n 5).\n"
                % ", ".join("%s %.3f" % (q, sd[q]) for q in RESPONSES))
        w = csv.writer(f, lineterminator="\n")
        w.writerow(FACTORS + ["observable", "value", "uncertainty", "n", "kind"])
        for key, runs in settings.items():
            n = len(runs)
            for q in RESPONSES:
                value = statistics.fmean(float(r[q]) for r in runs)
                w.writerow(list(key) + [q, "%.4g" % value, "%.3g" % (sd[q] / n ** 0.5), n, "mean"])
    import os
    os.replace(dst + ".tmp", dst)


if __name__ == "__main__":
    main()
