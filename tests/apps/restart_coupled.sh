#!/usr/bin/env bash
# usage: restart_coupled.sh "MPIEXEC..." TUBERFLOW CASE.prm WORKDIR CHECKPOINT_TIME|signal [--set ...]
# A coupled DEM-FEM case (apps/coupling_case) continued from a checkpoint on 3 ranks ends as the
# uninterrupted 2-rank run (restart_machine.sh: summary.json key for key, timeseries.csv byte for
# byte). Beyond that, the coupling's own outputs must be the same bytes: coupling.csv (coupling_NAME.csv
# per part) but for its four wall-time columns (fem_s, dem_s, map_s, exchange_s: 16-19), and the FEM
# records, fem.pvd and every fem_*.vtu (fem_NAME*), but for the time stamp deal.II writes into
# their comment lines.
set -euo pipefail
mpiexec=$1 exe=$2 case=$3 work=$4 t=$5
shift 5
bash "$(dirname "$0")/restart_machine.sh" "$mpiexec" "$exe" run "$case" "$work" "$t" timeseries.csv "$@"
fail() { echo "FAIL: $*"; exit 1; }
series=$(cd "$work/full" && ls coupling*.csv) # coupling.csv, or coupling_NAME.csv per part
for f in $series; do
  cmp <(cut -d, -f1-15,20- "$work/full/$f") <(cut -d, -f1-15,20- "$work/restarted/$f") ||
    fail "$f differs (the columns but wall times)"
  echo "ok  $f identical but for the wall times ($(wc -l < "$work/full/$f") lines)"
done
records=$(cd "$work/full" && ls fem*.pvd fem*_*.vtu)
[ -n "$records" ] || fail "the uninterrupted run wrote no FEM records"
for f in $records; do
  [ -f "$work/restarted/$f" ] || fail "the restarted run lacks $f"
  cmp <(grep -v '^#This file was generated' "$work/full/$f") \
      <(grep -v '^#This file was generated' "$work/restarted/$f") || fail "$f differs"
done
extra=$(cd "$work/restarted" && ls fem*_*.vtu | grep -vxF "$records" || true)
[ -z "$extra" ] || fail "the restarted run has FEM records the uninterrupted one has not: $extra"
echo "ok  $(echo $records | wc -w) FEM records identical (fem*.pvd, fem*_*.vtu)"
# Continuations that cannot be: exit 2, the reason named, nothing written (expect_input_error.sh).
ckpt=$(ls "$work" | grep -E '^checkpoint_[0-9]+\.h5$' | head -n 1)
expect() { bash "$(dirname "$0")/expect_input_error.sh" "$exe" run "$work/bad" "$@" > "$work/bad.log" 2>&1 ||
             { cat "$work/bad.log"; fail "bad restart: $1"; }; }
cp "$work/$ckpt" "$work/alone.h5"
expect ".fem is missing (a coupled run writes it" "$case" --restart "$work/alone.h5" "$@"
expect "Coupling/ratio" "$case" --restart "$work/$ckpt" --set "Coupling/ratio=10" "$@"
echo "ok  a checkpoint without its FEM file, and one of another ratio: exit 2, nothing written"
