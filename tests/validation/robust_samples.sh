#!/usr/bin/env bash
# usage: robust_samples.sh VALIDATE_EXE DATA_DIR WORK
# Gross errors among the filmed samples (apps/validate/README.md, "Measurement bias"): 5 % of
# the omega samples doubled (synth --outliers 0.05,2: a half turn counted as a whole one).
#  1. data of the baseline model with the outliers: compared by mean and std the baseline fails
#     and the loop names no effect; with --robust-samples (median and MAD scale) nothing is
#     missing - the outliers are not mistaken for physics;
#  2. the outliers on top of a hidden rolling resistance 0.055: with --robust-samples the loop
#     finds it, recovered within 20 %, chi^2/dof <= 1.5; the report's sample terms are the
#     median and the spread.
set -u
exe=$1 data=$2 work=$3
rm -rf "$work" && mkdir -p "$work"
prm=$data/analytic.prm
synth() { $exe synth "$prm" --settings "$data/paper1_settings.csv" --realisation "Analytic model/seed=1001" --outliers 0.05,2 "$@" > /dev/null || exit 1; }
synth --output "$work/null.csv" --seed 51
synth --output "$work/rolling.csv" --seed 52 --hidden "Interactions/potato-steel/rolling friction=0.055"
run() { name=$1; shift; $exe loop "$prm" --output "$work/$name" --no-plots --sample-error 0.05 "$@" > "$work/$name.txt"; tail -1 "$work/$name.txt"; }
run null_moments --data "$work/null.csv"
run null_robust --data "$work/null.csv" --robust-samples
run rolling_robust --data "$work/rolling.csv" --robust-samples
/usr/bin/python3 - "$work" <<'PY' || exit 1
import json, sys
w = sys.argv[1]
rep = lambda d: json.load(open("%s/%s/report.json" % (w, d)))
fail = []
m, r = rep("null_moments"), rep("null_robust")
pm, pr = (x["stages"][0]["comparison"]["p_value"] for x in (m, r))
print("null: by mean and std p = %.3g (%s), robust p = %.3g (%s)" % (pm, m["verdict"], pr, r["verdict"]))
if not pm < 0.01: fail.append("the outliers do not fail the moment comparison (the test shows nothing)")
if m["verdict"] == "effect_found": fail.append("moments: an effect is named for outliers")
if r["verdict"] != "nothing_missing": fail.append("robust: verdict " + r["verdict"])
stats = {t["statistic"] for t in r["stages"][0]["comparison"]["residuals"]}
if not {"median", "spread"} <= stats or stats & {"mean", "std"}: fail.append("robust terms are %s" % sorted(stats))
k = rep("rolling_robust")
cal = k["calibration"]; p = cal["parameters"][0]
print("rolling + outliers, robust: %s, %s = %.4g +- %.2g (hidden 0.055, %.1f %% off), chi2/dof %.3g" % (
    k["verdict"], k["accepted_effects"], p["value"], p["standard_error"], 100 * abs(p["value"] - 0.055) / 0.055, cal["chi2_per_dof"]))
if k["verdict"] != "effect_found" or k["accepted_effects"] != ["rolling_resistance"]: fail.append("rolling not found alone")
if not abs(p["value"] - 0.055) <= 0.2 * 0.055: fail.append("rolling not within 20 %")
if not cal["chi2_per_dof"] <= 1.5: fail.append("chi2/dof > 1.5")
if fail: print("FAIL: " + "; ".join(fail)); sys.exit(1)
PY
echo PASS
