#!/usr/bin/env bash
# usage: declared_candidate.sh VALIDATE_EXE DATA_DIR WORK
# A user adds a candidate effect without rebuilding (apps/validate/README.md, "Adding an effect"):
# data with a hidden crowding effect, which the analytic model's built-in catalogue lacks.
# Without it `validate loop` finds no candidate (exit 1); with crowding declared by --candidate,
# and again in a catalogue file, it finds crowding, calibrates it within 20 % of the hidden value
# and reports the declaration in report.json.
set -u
exe=$1 data=$2 work=$3
hidden=0.5
rm -rf "$work" && mkdir -p "$work"
prm=$data/analytic.prm
$exe synth "$prm" --settings "$data/paper1_settings.csv" --output "$work/m.csv" --seed 16 \
  --hidden "Analytic model/crowding=$hidden" --realisation "Analytic model/seed=1001" || exit 1
$exe loop "$prm" --data "$work/m.csv" --output "$work/builtin" --no-plots --sample-error 0.05 > "$work/builtin.txt"
rc=$?
tail -1 "$work/builtin.txt"
[ $rc -eq 1 ] || { echo "FAIL: without crowding the loop should exit 1, got $rc"; exit 1; }
grep -q "no candidate explains" "$work/builtin.txt" || { echo "FAIL: verdict without crowding"; exit 1; }

$exe loop "$prm" --data "$work/m.csv" --output "$work/option" --no-plots --sample-error 0.05 \
  --candidate "crowding,Analytic model/crowding,-1,2,0.1" > "$work/option.txt" || { echo "FAIL: exit code"; exit 1; }
cat > "$work/catalogue.prm" <<'PRM'
subsection Candidate effects
  set names = crowding
  subsection crowding
    set description  = throughput falling with the number of tubers on the belt
    set keys         = Analytic model/crowding   # [-] per 20 tubers
    set lower bounds = -1
    set upper bounds = 2
    set probe steps  = 0.1
  end
end
PRM
$exe loop "$prm" --data "$work/m.csv" --output "$work/file" --no-plots --sample-error 0.05 \
  --catalogue "$work/catalogue.prm" > "$work/file.txt" || { echo "FAIL: exit code"; exit 1; }
for d in option file; do
  tail -1 "$work/$d.txt"
  /usr/bin/python3 - "$work/$d/report.json" "$hidden" "$d" <<'PY' || exit 1
import json, sys
r = json.load(open(sys.argv[1])); hidden = float(sys.argv[2]); how = sys.argv[3]
fail = []
if r["verdict"] != "effect_found": fail.append("verdict " + r["verdict"])
if r["diagnosis"]["candidates"][0]["name"] != "crowding": fail.append("crowding does not rank first")
p = r["calibration"]["parameters"][0]
print("%s: crowding %.4g +- %.2g (hidden %g)" % (how, p["value"], p["standard_error"], hidden))
if not abs(p["value"] - hidden) <= 0.2 * hidden: fail.append("not within 20 % of the hidden value")
names = [e["name"] for e in r["catalogue"]]
crowd = [e for e in r["catalogue"] if e["name"] == "crowding"][0]
# --candidate adds to the built-in four; a --catalogue file replaces them
want = 5 if how == "option" else 1
if len(names) != want: fail.append("catalogue %s, expected %d effects" % (names, want))
origin = "--candidate" if how == "option" else "catalogue.prm: Candidate effects/crowding"
if origin not in crowd["origin"]: fail.append("origin '%s'" % crowd["origin"])
if fail: print("FAIL: " + "; ".join(fail)); sys.exit(1)
PY
done
echo PASS
