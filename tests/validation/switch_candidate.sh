#!/usr/bin/env bash
# usage: switch_candidate.sh VALIDATE_EXE DATA_DIR WORK
# A selection key as a candidate effect (a switch; apps/validate/README.md, "Adding an effect"):
# the analytic model's `tuber shape` (clump | sphere) is hidden in the data as sphere.
#  1. the built-in catalogue (numeric effects only) cannot explain it: no effect_found;
#  2. with the switch declared (--candidate NAME,KEY,CHOICE) the loop finds it, ranked first, the
#     calibrated fragment sets the option by name, chi^2/dof <= 1.5;
#  3. sphere and a mass spread of 0.25 hidden together, the switch declared in a catalogue file
#     beside the built-ins: both found, the spread recovered within 20 % with the choice held,
#     chi^2/dof <= 1.5;
#  4. data of the baseline model: nothing missing, and the power statement says the switch would
#     have been detected.
set -u
exe=$1 data=$2 work=$3
rm -rf "$work" && mkdir -p "$work"
prm=$data/analytic.prm
switch="spherical_tubers,Analytic model/tuber shape,sphere"
synth() { $exe synth "$prm" --settings "$data/paper1_settings.csv" --realisation "Analytic model/seed=1001" "$@" > /dev/null || exit 1; }
synth --output "$work/sphere.csv" --seed 31 --hidden "Analytic model/tuber shape=sphere"
synth --output "$work/both.csv" --seed 33 --hidden "Analytic model/tuber shape=sphere" --hidden "Materials/potato/mass spread=0.25"
synth --output "$work/none.csv" --seed 34

$exe loop "$prm" --data "$work/sphere.csv" --output "$work/builtin" --no-plots --sample-error 0.05 > "$work/builtin.txt"
tail -1 "$work/builtin.txt"
$exe loop "$prm" --data "$work/sphere.csv" --output "$work/switch" --no-plots --sample-error 0.05 \
  --candidate "$switch" > "$work/switch.txt" || { cat "$work/switch.txt"; echo "FAIL: exit code (switch)"; exit 1; }
tail -1 "$work/switch.txt"
cat > "$work/catalogue.prm" <<'PRM'
subsection Candidate effects
  set names = spherical_tubers, mass_spread
  subsection spherical_tubers
    set description = tubers as single spheres instead of clumps
    set keys        = Analytic model/tuber shape
    set choices     = sphere
  end
  subsection mass_spread
    set description  = relative spread of the tuber masses
    set keys         = Materials/potato/mass spread
    set lower bounds = 0
    set upper bounds = 0.6
    set probe steps  = 0.05
  end
end
PRM
$exe loop "$prm" --data "$work/both.csv" --output "$work/both" --no-plots --sample-error 0.05 \
  --catalogue "$work/catalogue.prm" > "$work/both.txt" || { cat "$work/both.txt"; echo "FAIL: exit code (both)"; exit 1; }
tail -1 "$work/both.txt"
$exe diagnose "$prm" --data "$work/none.csv" --output "$work/none" --no-plots --sample-error 0.05 \
  --candidate "$switch" > "$work/none.txt" || { cat "$work/none.txt"; echo "FAIL: exit code (none)"; exit 1; }
tail -1 "$work/none.txt"

/usr/bin/python3 - "$work" <<'PY' || exit 1
import json, sys
w = sys.argv[1]
rep = lambda d: json.load(open("%s/%s/report.json" % (w, d)))
fail = []
b = rep("builtin")
if b["verdict"] == "effect_found": fail.append("built-in catalogue claims %s" % b.get("accepted_effects"))
s = rep("switch")
top = s["diagnosis"]["candidates"][0]
print("switch: verdict %s, first %s (dBIC %.4g, choice %s), chi2/dof after %.3g" % (
    s["verdict"], top["name"], top["delta_bic"], top["parameters"][0].get("confirmed_choice"),
    s["calibration"]["chi2_per_dof"]))
if s["verdict"] != "effect_found": fail.append("switch verdict " + s["verdict"])
if top["name"] != "spherical_tubers" or top["parameters"][0].get("confirmed_choice") != "sphere":
    fail.append("switch not ranked first at sphere")
if not s["calibration"]["chi2_per_dof"] <= 1.5: fail.append("switch chi2/dof > 1.5")
if "set tuber shape = sphere" not in open(w + "/switch/calibrated.prm").read():
    fail.append("calibrated.prm does not set the option by name")
t = rep("both")
cal = t["calibration"]
print("both: accepted %s, chi2/dof after %.3g" % (t["accepted_effects"], cal["chi2_per_dof"]))
if sorted(t["accepted_effects"]) != ["mass_spread", "spherical_tubers"]: fail.append("both: accepted %s" % t["accepted_effects"])
if not cal["chi2_per_dof"] <= 1.5: fail.append("both: chi2/dof > 1.5")
for p in cal["parameters"]:
    if p["key"] == "Analytic model/tuber shape":
        if p.get("choice") != "sphere": fail.append("both: choice %s" % p.get("choice"))
    else:
        print("mass spread %.4g +- %.2g (hidden 0.25, %.1f %% off)" % (p["value"], p["standard_error"], 100 * abs(p["value"] - 0.25) / 0.25))
        if not abs(p["value"] - 0.25) <= 0.05: fail.append("mass spread not within 20 %")
n = rep("none")
sw = [c for c in n["diagnosis"]["candidates"] if c["name"] == "spherical_tubers"][0]
print("none: verdict %s, switch shift %.3g, detectable %s" % (n["verdict"], sw["switch_shift"], sw["switch_detectable"]))
if n["verdict"] != "nothing_missing": fail.append("none: verdict " + n["verdict"])
if not sw["switch_detectable"] or "spherical_tubers (sphere) would be detected" not in n["summary"]:
    fail.append("none: the power statement does not name the switch as detectable")
if fail: print("FAIL: " + "; ".join(fail)); sys.exit(1)
PY
echo PASS
