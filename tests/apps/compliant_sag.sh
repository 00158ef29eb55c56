#!/usr/bin/env bash
# usage: compliant_sag.sh TUBERFLOW WORKDIR [E_PA]
# The compliant belt's sag at t = 0 (its own weight, its pre-tension) against beam-string theory
# (compliant_sag.py): the strap of inputs/paper1/belt_strap.prm with 36 and 72 cells along, each
# written as its DEM surface by `tuberflow fem-surface` and run for one coupling window in the
# rig of tests/data/rig_compliant.prm. With E_PA the runs set Coupling/part Young's modulus (the
# strap's E instead of the part file's; the tension follows it) and the theory uses it.
set -euo pipefail
exe=$1 work=$2 modulus=${3:-}
extra=() theory=()
if [ -n "$modulus" ]; then
  extra=(--set "Coupling/part Young's modulus=$modulus")
  theory=("$modulus")
fi
here=$(cd "$(dirname "$0")" && pwd)
repo=$(cd "$here/../.." && pwd)
rm -rf "$work" && mkdir -p "$work"
for n in 36 72; do
  sed "s/^\( *set Cells along length *=\) *[0-9]*/\1 $n/" "$repo/inputs/paper1/belt_strap.prm" > "$work/strap_$n.prm"
  grep -q "Cells along length = $n" "$work/strap_$n.prm"
  "$exe" fem-surface "$work/strap_$n.prm" --boundary-ids 2 --output "$work/strap_$n.stl" > "$work/surface_$n.log" 2>&1 ||
    { cat "$work/surface_$n.log"; exit 1; }
  "$exe" run "$repo/tests/data/rig_compliant.prm" --output "$work/run_$n" \
    --set "Paper1 rig/strap surface file=$work/strap_$n.stl" --set "Coupling/part file=$work/strap_$n.prm" \
    --set "Simulation/end time=0.002" --set "Output/final checkpoint=false" --set "Paper1 rig/head angle=20" "${extra[@]}" > "$work/run_$n.log" 2>&1 ||
    { cat "$work/run_$n.log"; exit 1; }
done
python3 "$here/compliant_sag.py" "$work/strap_36.prm" 20 "$work/run_36/timeseries.csv" "$work/run_72/timeseries.csv" "${theory[@]}"
