#!/usr/bin/env bash
# usage: day_offsets.sh VALIDATE_EXE DATA_DIR WORK
# A per-day offset of the throughput measurement (8 % sd between 4 test days, synth --day-offset)
# is not named a physical effect, and does not hide one (apps/validate/README.md, "Measurement
# bias: nuisance parameters"):
#  1. offsets alone: without nuisances no effect is found; with one bias per day
#     (--nuisance ...,Nuisance/relative_throughput/scale bias on day D,...) nothing is missing and
#     every fitted bias lies within 3 of its standard errors of the offset drawn for that day
#     (the data file's header records them);
#  2. offsets plus a hidden rolling resistance 0.055: with the per-day biases rolling resistance
#     is found, within 20 % of the hidden value, and the biases again match the drawn offsets.
set -u
exe=$1 data=$2 work=$3
rm -rf "$work" && mkdir -p "$work"
prm=$data/analytic.prm
# the Paper 1 sets, each on one of 4 days
awk -F, 'BEGIN{OFS=","} /^#/{next} !h {print $0",day"; h=1; next} {n++; print $0","(1+(n%4))}' \
  "$data/paper1_settings.csv" > "$work/settings.csv"
nuisances=()
for d in 1 2 3 4; do
  nuisances+=(--nuisance "day$d,Nuisance/relative_throughput/scale bias on day $d,-0.3,0.3,0.05")
done
synth() { $exe synth "$prm" --settings "$work/settings.csv" --output "$1" --seed 21 \
            --realisation "Analytic model/seed=1001" --day-offset relative_throughput,0.08 "${@:2}" > /dev/null || exit 1; }
synth "$work/offsets.csv"
synth "$work/rolling.csv" --hidden "Interactions/potato-steel/rolling friction=0.055"
for d in offsets rolling; do
  $exe loop "$prm" --data "$work/$d.csv" --no-plots --sample-error 0.05 --output "$work/${d}_plain" > "$work/${d}_plain.txt"
  $exe loop "$prm" --data "$work/$d.csv" --no-plots --sample-error 0.05 --output "$work/${d}_days" "${nuisances[@]}" > "$work/${d}_days.txt"
  echo "$d, no nuisance: $(tail -1 "$work/${d}_plain.txt")"
  echo "$d, a bias per day: $(tail -1 "$work/${d}_days.txt")"
done
/usr/bin/python3 - "$work" <<'PY' || exit 1
import json, re, sys
work = sys.argv[1]
fail = []
def drawn(path):
    for line in open(path):
        if line.startswith("# day offsets"):
            return {float(d): float(v) for d, v in re.findall(r"on day ([0-9.]+): ([-0-9.e]+)", line)}
    return {}
def biases(params):
    out = {}
    for p in params:
        m = re.search(r"scale bias on day ([0-9.]+)$", p["key"])
        if m: out[float(m.group(1))] = (p["value"], p["standard_error"])
    return out
truth = drawn(work + "/offsets.csv")
if len(truth) != 4: fail.append("the header does not record 4 day offsets")
def check_biases(name, fitted):
    for day, (v, se) in sorted(fitted.items()):
        print("  %s day %g: bias %.4f +- %.4f, drawn %.4f" % (name, day, v, se, truth[day]))
        if abs(v - truth[day]) > 3 * se: fail.append("%s: day %g bias off by more than 3 se" % (name, day))
    if len(fitted) != 4: fail.append(name + ": not 4 fitted biases")
# 1. offsets alone
plain = json.load(open(work + "/offsets_plain/report.json"))
if plain["verdict"] == "effect_found": fail.append("offsets alone, no nuisance: a physical effect was named")
days = json.load(open(work + "/offsets_days/report.json"))
if days["verdict"] != "nothing_missing": fail.append("offsets alone with the day biases: verdict " + days["verdict"])
# the fitted biases, as the verdict states them ("KEY = V +- SE")
check_biases("offsets", biases([{"key": k, "value": float(v), "standard_error": float(se)} for k, v, se in
                                re.findall(r"(Nuisance/relative_throughput/scale bias on day [0-9.]+) = ([-0-9.e]+) \+- ([0-9.e-]+[0-9])",
                                           days["summary"])]))
# 2. offsets with rolling resistance
r = json.load(open(work + "/rolling_days/report.json"))
if r["verdict"] != "effect_found": fail.append("rolling with day biases: verdict " + r["verdict"])
if r["accepted_effects"] != ["rolling_resistance"]: fail.append("accepted %s" % r["accepted_effects"])
params = r["calibration"]["parameters"]
roll = [p for p in params if p["key"] == "Interactions/potato-steel/rolling friction"][0]
print("  rolling resistance %.4g +- %.2g (hidden 0.055)" % (roll["value"], roll["standard_error"]))
if abs(roll["value"] - 0.055) > 0.2 * 0.055: fail.append("rolling resistance not within 20 %")
check_biases("rolling", biases(params))
if fail: print("FAIL: " + "; ".join(fail)); sys.exit(1)
PY
echo PASS
