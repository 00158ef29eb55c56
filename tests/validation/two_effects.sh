#!/usr/bin/env bash
# usage: two_effects.sh VALIDATE_EXE DATA_DIR WORK
# Two hidden effects at once (rolling resistance 0.055 and a relative mass spread of 0.25, both
# Paper 1, Table 1) in data of the analytic model. `validate loop` accepts the first, diagnoses
# again against the calibrated model, accepts the second and calibrates both jointly. Asserts:
# both found, each recovered within 20 % of its hidden value, calibrated chi^2/dof <= 1.5, and the
# report has the joint correlation matrix. With --max-effects 1 the loop stops after one and says
# that its budget is spent.
set -u
exe=$1 data=$2 work=$3
rm -rf "$work" && mkdir -p "$work"
prm=$data/analytic.prm
$exe synth "$prm" --settings "$data/paper1_settings.csv" --output "$work/m.csv" --seed 21 \
  --hidden "Interactions/potato-steel/rolling friction=0.055" --hidden "Materials/potato/mass spread=0.25" \
  --realisation "Analytic model/seed=1001" || exit 1
$exe loop "$prm" --data "$work/m.csv" --output "$work/two" --no-plots --sample-error 0.05 > "$work/two.txt" \
  || { cat "$work/two.txt"; echo "FAIL: exit code"; exit 1; }
tail -1 "$work/two.txt"
/usr/bin/python3 - "$work/two/report.json" <<'PY' || exit 1
import json, sys
r = json.load(open(sys.argv[1]))
hidden = {"Interactions/potato-steel/rolling friction": 0.055, "Materials/potato/mass spread": 0.25}
fail = []
acc = r["accepted_effects"]
print("accepted:", acc)
if sorted(acc) != ["mass_spread", "rolling_resistance"]: fail.append("accepted %s" % acc)
cal = r["calibration"]
print("calibrated chi2/dof %.3g (p %.3g)" % (cal["chi2_per_dof"], cal["p_value"]))
if not cal["chi2_per_dof"] <= 1.5: fail.append("calibrated chi2/dof %.3g > 1.5" % cal["chi2_per_dof"])
for p in cal["parameters"]:
    h = hidden[p["key"]]
    print("%s: %.4g +- %.2g (hidden %g, %.1f %% off)" % (p["key"], p["value"], p["standard_error"], h, 100 * abs(p["value"] - h) / h))
    if not abs(p["value"] - h) <= 0.2 * h: fail.append(p["key"] + " not within 20 %")
corr = cal["correlation"]
if len(corr) != 2 or abs(corr[0][1] - corr[1][0]) > 1e-12 or abs(corr[0][0] - 1) > 1e-12:
    fail.append("correlation matrix %s" % corr)
else:
    print("correlation of the estimates %.3f" % corr[0][1])
if len(r["further_diagnoses"]) < 1: fail.append("no second diagnosis in the report")
if fail: print("FAIL: " + "; ".join(fail)); sys.exit(1)
PY
$exe loop "$prm" --data "$work/m.csv" --output "$work/one" --no-plots --sample-error 0.05 --max-effects 1 > "$work/one.txt"
tail -1 "$work/one.txt"
grep -q "the budget of 1 effect (--max-effects) is spent" "$work/one.txt" || { echo "FAIL: budget not stated"; exit 1; }
echo PASS
