#!/usr/bin/env bash
# usage: mpi_groups.sh "MPIEXEC ARGS" VALIDATE_EXE DATA_DIR WORK
# The same `validate loop` on 1 rank, on 2 ranks in one group and on 2 ranks in 2 groups (the
# settings spread over two sub-communicators) gives identical numbers in report.json.
set -eu
mpi=$1 exe=$2 data=$3 work=$4
rm -rf "$work" && mkdir -p "$work"
prm=$data/analytic.prm
$exe synth "$prm" --settings "$data/paper1_settings.csv" --output "$work/m.csv" --seed 31 \
  --hidden "Interactions/potato-steel/restitution velocity slope=0.05" --realisation "Analytic model/seed=1001"
$exe loop "$prm" --data "$work/m.csv" --output "$work/np1" --no-plots --sample-error 0.05 > "$work/np1.txt"
$mpi -np 2 $exe loop "$prm" --data "$work/m.csv" --output "$work/np2" --no-plots --sample-error 0.05 > "$work/np2.txt"
$mpi -np 2 $exe loop "$prm" --data "$work/m.csv" --output "$work/np2g2" --no-plots --sample-error 0.05 --groups 2 > "$work/np2g2.txt"
cat "$work/np2g2.txt"
for d in np2 np2g2; do
  # everything but the lines naming the ranks, the groups and the output paths
  if ! diff <(grep -v -E '"(ranks|groups)"' "$work/np1/report.json") \
            <(grep -v -E '"(ranks|groups)"' "$work/$d/report.json") > "$work/$d.diff"; then
    echo "FAIL: $d/report.json differs from np1 (see $work/$d.diff)"; exit 1
  fi
  diff <(head -1 "$work/np1.txt") <(head -1 "$work/$d.txt") || { echo "FAIL: summary differs"; exit 1; }
done
[ "$(grep -c 'effect found: velocity_dependent_restitution' "$work/np2g2.txt")" = 1 ] || { echo "FAIL: verdict"; exit 1; }
echo PASS
