#!/usr/bin/env bash
# usage: nuisance.sh VALIDATE_EXE DATA_DIR WORK
# A systematic measurement error is not a physical effect (apps/validate/README.md, "Measurement
# bias"): data of the analytic model with the filmed angular velocities 5 % too high (a video
# scale bias, Nuisance/omega_after_impact/scale bias = 0.05).
#  1. bias alone, loop with --nuisance: nothing (physical) is missing, the bias is named as the
#     measurement's and recovered within 20 %.
#  2. bias plus a hidden rolling resistance 0.055, loop with --nuisance: rolling resistance is the
#     one effect found, recovered within 20 %, and the bias within 20 %.
# (Without --nuisance case 2 still finds rolling resistance but its estimate absorbs the bias; the
# script prints that value for comparison.)
set -u
exe=$1 data=$2 work=$3
rm -rf "$work" && mkdir -p "$work"
prm=$data/analytic.prm
bias="Nuisance/omega_after_impact/scale bias"
nuisance="video_scale,$bias,-0.2,0.2,0.05"
common=(--settings "$data/paper1_settings.csv" --realisation "Analytic model/seed=1001")
$exe synth "$prm" "${common[@]}" --seed 41 --hidden "$bias=0.05" --output "$work/bias.csv" || exit 1
$exe synth "$prm" "${common[@]}" --seed 42 --hidden "$bias=0.05" \
  --hidden "Interactions/potato-steel/rolling friction=0.055" --output "$work/both.csv" || exit 1
for c in bias both; do
  $exe loop "$prm" --data "$work/$c.csv" --output "$work/$c" --no-plots --sample-error 0.05 \
    --nuisance "$nuisance" > "$work/$c.txt" || { cat "$work/$c.txt"; echo "FAIL: $c exit code"; exit 1; }
  tail -1 "$work/$c.txt"
done
$exe loop "$prm" --data "$work/both.csv" --output "$work/plain" --no-plots --sample-error 0.05 > "$work/plain.txt"
echo "without --nuisance: $(tail -1 "$work/plain.txt")"
/usr/bin/python3 - "$work" <<'PY' || exit 1
import json, sys
w = sys.argv[1]; key = "Nuisance/omega_after_impact/scale bias"
fail = []
r = json.load(open(w + "/bias/report.json"))
if r["verdict"] != "nothing_missing": fail.append("bias alone: verdict " + r["verdict"])
if "not a physical effect" not in r["summary"]: fail.append("bias alone: the bias is not named")
stage = r["stages"][1]
b = {o["key"]: o["value"] for o in stage["overrides"]}.get(key)
print("bias alone: stage '%s', bias %s (hidden 0.05)" % (stage["name"], b))
if b is None or not abs(b - 0.05) <= 0.2 * 0.05: fail.append("bias alone: bias %s not within 20 %% of 0.05" % b)
r = json.load(open(w + "/both/report.json"))
if r["verdict"] != "effect_found": fail.append("bias + rolling: verdict " + r["verdict"])
if r["accepted_effects"] != ["rolling_resistance"]: fail.append("accepted %s" % r["accepted_effects"])
hidden = {"Interactions/potato-steel/rolling friction": 0.055, key: 0.05}
for p in r["calibration"]["parameters"]:
    h = hidden[p["key"]]
    print("bias + rolling: %s = %.4g +- %.2g (hidden %g, %.1f %% off)" % (p["key"], p["value"], p["standard_error"], h, 100 * abs(p["value"] - h) / h))
    if not abs(p["value"] - h) <= 0.2 * h: fail.append(p["key"] + " not within 20 %")
if fail: print("FAIL: " + "; ".join(fail)); sys.exit(1)
PY
echo PASS
