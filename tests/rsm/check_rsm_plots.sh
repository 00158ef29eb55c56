#!/usr/bin/env bash
# usage: check_rsm_plots.sh TUBERFLOW TABLE.csv OUTDIR
# Runs `tuberflow rsm` with plots; with /usr/bin/python3 + matplotlib expects one PNG per response
# and factor pair (3 x 3 for Table 7) plus one fit plot per response; without them, expects the
# "plots skipped" notice and exits 77 (ctest: skipped).
set -u
exe=$1 data=$2 out=$3
rm -rf "$out"
log=$("$exe" rsm --data "$data" --output "$out" 2>&1)
rc=$?
echo "$log" | tail -n 3
[ $rc -eq 0 ] || { echo "FAIL: exit code $rc"; exit 1; }
if ! /usr/bin/python3 -c 'import matplotlib' 2>/dev/null; then
  grep -q "plots skipped" <<<"$log" || { echo "FAIL: no 'plots skipped' notice"; exit 1; }
  echo "SKIP: no /usr/bin/python3 with matplotlib"; exit 77
fi
n=$(ls "$out"/plots/*__*__*.png 2>/dev/null | wc -l)
m=$(ls "$out"/plots/fit__*.png 2>/dev/null | wc -l)
[ "$n" -eq 9 ] && [ "$m" -eq 3 ] || { echo "FAIL: $n surface and $m fit plots (expected 9 and 3)"; exit 1; }
ls "$out"/plots/*.part 2>/dev/null && { echo "FAIL: temporary files left"; exit 1; }
echo "PASS: $n surface plots, $m fit plots"
