#!/bin/bash
# validation_rig_rolling_resistance: the workflow on the DEM rig itself (the reduced rig of
# inputs/validation/base.prm). Synthetic data from 4 settings with a hidden rolling resistance
# (an independent realisation: another placement seed), then `validate loop` on the baseline
# without it. Asserts: the baseline fails, rolling_resistance ranks first and is found, the
# calibrated chi^2/dof <= 1.5, and the recovered coefficient is within 20 % of the hidden one and
# within 2 of its standard errors.
#   rig_rolling_resistance.sh "MPIEXEC" TUBERFLOW INPUTS_VALIDATION_DIR WORK_DIR
set -euo pipefail
mpiexec=$1; exe=$2; inputs=$3; work=$4
hidden=0.06
rm -rf "$work"; mkdir -p "$work"
cat > "$work/settings.csv" <<'CSV'
belt_speed_m_per_min,head_angle_deg,base_height_mm,tuber_count,mean_tuber_mass_g,repetitions
60,17.5,1050,40,140,5
60,19,1050,40,155,5
60,20,1170,40,150,5
60,21,1050,40,135,5
CSV
$mpiexec -np 2 "$exe" validate synth "$inputs/base.prm" --settings "$work/settings.csv" \
    --hidden "Interactions/potato-steel/rolling friction=$hidden" --realisation "Paper1 rig/seed=7" \
    --seed 99 --groups 2 --output "$work/m.csv"
set +e
$mpiexec -np 2 "$exe" validate loop "$inputs/base.prm" --data "$work/m.csv" --output "$work/report" \
    --catalogue "$inputs/catalogue.prm" --groups 2 --no-plots --forward-differences
code=$?
set -e
echo "loop exit code $code"
/usr/bin/python3 - "$work/report/report.json" "$hidden" <<'PY'
import json, sys
r = json.load(open(sys.argv[1])); hidden = float(sys.argv[2])
fail = []
stages = r["stages"]
base = stages[0]["comparison"]
print("baseline chi2/dof %.3g p %.3g" % (base["chi2"] / base["dof"], base["p_value"]))
if not base["p_value"] < 0.01: fail.append("the baseline does not fail")
cands = r["diagnosis"]["candidates"]
print("ranking:", [c["name"] for c in cands])
if cands[0]["name"] != "rolling_resistance": fail.append("rolling_resistance does not rank first")
if r["verdict"] != "effect_found": fail.append("verdict " + r["verdict"])
final = stages[-1]["comparison"]
cpd = final["chi2"] / final["dof"]
print("calibrated chi2/dof %.3g" % cpd)
if not cpd <= 1.5: fail.append("calibrated chi2/dof %.3g > 1.5" % cpd)
p = r["calibration"]["parameters"][0]
v, se = p["value"], p["standard_error"]
print("rolling friction %.4g +- %.2g (hidden %g)" % (v, se, hidden))
if not abs(v - hidden) <= 0.2 * hidden: fail.append("not within 20 %")
if not abs(v - hidden) <= 2 * se: fail.append("not within 2 standard errors")
print("summary:", r.get("summary"))
if fail:
    print("FAILED: " + "; ".join(fail)); sys.exit(1)
print("PASSED")
PY
