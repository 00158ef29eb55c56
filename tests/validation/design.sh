#!/usr/bin/env bash
# usage: design.sh "MPIEXEC ARGS" VALIDATE_EXE DATA_DIR WORK
# `validate design` proposes the settings that tell two ambiguous candidates apart
# (apps/validate/README.md, "Which settings to measure next"):
#  1. data with a hidden belt compliance (0.15) at five settings where compliance and crowding
#     change the throughput alike (data/design_settings.csv): diagnose says `ambiguous`;
#  2. design on data/design_grid.csv proposes 2 settings; the expected BIC difference in the true
#     candidate's favour must exceed the significance threshold (10) whichever is true;
#  3. the same synthetic measurement at the five settings plus the proposed two: diagnose finds
#     belt compliance (not ambiguous), within 20 % of the hidden value, and the BIC difference
#     it shows agrees with the prediction within 3 standard deviations (the difference of the
#     rival's and the truth's chi^2 at non-centrality g has a standard deviation of 2 sqrt(g));
#  4. control: two more settings like the first five instead leave it ambiguous;
#  5. the design on 2 ranks in 2 groups and on 3 ranks is the design of 1 rank (same report).
set -u
mpi=$1 exe=$2 data=$3 work=$4
hidden=0.15
rm -rf "$work" && mkdir -p "$work"
prm=$data/analytic.prm
common=(--catalogue "$data/design_catalogue.prm" --no-plots --sample-error 0.05)
synth() { $exe synth "$prm" --settings "$1" --output "$2" --seed 5 \
            --hidden "Walls/belt/compliance=$hidden" --realisation "Analytic model/seed=1001" > /dev/null || exit 1; }
synth "$data/design_settings.csv" "$work/m.csv"
$exe diagnose "$prm" --data "$work/m.csv" "${common[@]}" --output "$work/before" > "$work/before.txt"
tail -1 "$work/before.txt"
grep -q '^ambiguous' "$work/before.txt" || { echo "FAIL: the five settings should be ambiguous"; exit 1; }

$exe design "$prm" --data "$work/m.csv" "${common[@]}" --grid "$data/design_grid.csv" \
  --proposals 2 --output "$work/design" > "$work/design.txt" || { echo "FAIL: design exit code"; exit 1; }
tail -4 "$work/design.txt"
# the five settings plus the proposed ones (the grid's columns are those of the settings file)
{ grep -v '^#' "$data/design_settings.csv"; grep -v '^#' "$work/design/proposed_settings.csv" | tail -n +2; } > "$work/augmented.csv"
{ grep -v '^#' "$data/design_settings.csv"; printf '60,18,1050,160,145,5\n60,21,1050,160,145,5\n'; } > "$work/control.csv"
for x in augmented control; do
  synth "$work/$x.csv" "$work/m_$x.csv"
  $exe diagnose "$prm" --data "$work/m_$x.csv" "${common[@]}" --output "$work/$x" > "$work/$x.txt"
  echo "$x: $(tail -1 "$work/$x.txt")"
done

for np in 2 3; do
  $mpi -np $np $exe design "$prm" --data "$work/m.csv" "${common[@]}" --grid "$data/design_grid.csv" \
    --proposals 2 --groups $((np == 2 ? 2 : 1)) --output "$work/design_np$np" > /dev/null || { echo "FAIL: design on $np ranks"; exit 1; }
  diff <(grep -v -E '"(ranks|groups)"' "$work/design/report.json") \
       <(grep -v -E '"(ranks|groups)"' "$work/design_np$np/report.json" | sed "s|design_np$np|design|g") > "$work/np$np.diff" \
    || { echo "FAIL: the design on $np ranks differs from 1 rank ($work/np$np.diff)"; exit 1; }
done

/usr/bin/python3 - "$work" "$hidden" <<'PY' || exit 1
import json, math, sys
work, hidden = sys.argv[1], float(sys.argv[2])
fail = []
d = json.load(open(work + "/design/report.json"))["design"]
last = d["proposed"][-1]["cumulative_gain"]
crit = {h["effect"]: h["criterion"] for h in d["hypotheses"]}
predicted = {}
for g in last:
    predicted[g["truth"]] = crit[g["rival"]] - crit[g["truth"]] + g["gain"]
    print("predicted BIC difference if %s is true: %.1f (gain %.1f)" % (g["truth"], predicted[g["truth"]], g["gain"]))
    if predicted[g["truth"]] < 10: fail.append("prediction below 10 if %s is true" % g["truth"])
a = json.load(open(work + "/augmented/report.json"))
c = {x["name"]: x for x in a["diagnosis"]["candidates"]}
if a["verdict"] != "effect_found": fail.append("augmented: verdict " + a["verdict"])
if a["diagnosis"]["candidates"][0]["name"] != "belt_compliance": fail.append("augmented: compliance not first")
value = c["belt_compliance"]["parameters"][0]["confirmed_value"]
shown = c["crowding"]["delta_bic"] - c["belt_compliance"]["delta_bic"]
g = [x for x in last if x["truth"] == "belt_compliance"][0]["gain"]
band = 3 * 2 * math.sqrt(g)
print("augmented: compliance %.4g (hidden %g); BIC difference %.1f, predicted %.1f +- %.1f (3 sd)"
      % (value, hidden, shown, predicted["belt_compliance"], band))
if abs(value - hidden) > 0.2 * hidden: fail.append("compliance not within 20 %")
if abs(shown - predicted["belt_compliance"]) > band: fail.append("BIC difference outside 3 sd of the prediction")
k = json.load(open(work + "/control/report.json"))
if k["verdict"] != "ambiguous": fail.append("control: verdict " + k["verdict"] + ", expected ambiguous")
if fail: print("FAIL: " + "; ".join(fail)); sys.exit(1)
PY
echo PASS
