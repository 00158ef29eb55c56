#!/bin/bash
# `Paper2 separator/clear blades at start` on the tiny separator with its blades lowered into the
# tiny agglomerate (blade clearance 5 mm, blade phase 0.05 m): the soil spheres touching a blade at
# t = 0 leave before the first step. Checks: some do (> 0), the same number at 1, 2 and 3 ranks,
# and soil is conserved against the run that keeps them: total + cleared_at_start = the total
# without clearing (the imported count), and the cleared run starts with fewer intact bonds.
# Usage: separator_clear_blades.sh "MPI_CMD" EXE CASE AGGLOMERATE WORK
set -u
mpi=$1 exe=$2 case=$3 agg=$4 work=$5
fail() { echo "FAIL: $*"; exit 1; }
rm -rf "$work" && mkdir -p "$work"
common=(--set "Paper2 separator/agglomerate file=$agg" --set "Simulation/end time=0.05"
        --set "Paper2 separator/blade clearance=0.005" --set "Paper2 separator/blade phase=0.05")
$mpi -np 2 "$exe" separator "$case" --output "$work/keep" "${common[@]}" \
  --set "Paper2 separator/clear blades at start=false" > "$work/keep.log" 2>&1 || { cat "$work/keep.log"; fail "run keeping them"; }
for n in 1 2 3; do
  $mpi -np $n "$exe" separator "$case" --output "$work/np$n" "${common[@]}" \
    --set "Paper2 separator/clear blades at start=true" > "$work/np$n.log" 2>&1 || { cat "$work/np$n.log"; fail "run on $n ranks"; }
done
python3 - "$work" <<'PY' || fail "conservation or rank agreement"
import json, sys
w = sys.argv[1]
keep = json.load(open(w + "/keep/summary.json"))
runs = [json.load(open("%s/np%d/summary.json" % (w, n))) for n in (1, 2, 3)]
cleared = [r["soil"]["cleared_at_start"] for r in runs]
totals = [r["soil"]["total"] for r in runs]
bonds = [r["bonds"]["soil_soil"]["intact_at_start"] for r in runs]
print("cleared", cleared, "totals", totals, "kept run total", keep["soil"]["total"],
      "soil-soil bonds at start", bonds, "kept", keep["bonds"]["soil_soil"]["intact_at_start"])
ok = cleared[0] > 0 and len(set(cleared)) == 1 and len(set(totals)) == 1 and len(set(bonds)) == 1
ok = ok and keep["soil"]["cleared_at_start"] == 0
ok = ok and totals[0] + cleared[0] == keep["soil"]["total"]
ok = ok and bonds[0] < keep["bonds"]["soil_soil"]["intact_at_start"]
sys.exit(0 if ok else 1)
PY
echo "PASS"
