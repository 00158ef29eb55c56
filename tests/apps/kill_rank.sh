#!/usr/bin/env bash
# usage: kill_rank.sh "MPIEXEC..." TUBERFLOW CASE.prm WORKDIR
# One rank of a 2-rank run dies by SIGKILL (a node lost, the OOM killer) while the run goes
# (issue 17). Passes when: the other rank and mpirun end within 30 s of the kill (no hang; Open
# MPI's runtime ends the job when a rank dies); the run's exit code is not 0; every checkpoint
# under its final name is complete (the newest one is continued: a half-written one would be a
# .part file); continued on 3 ranks from the newest, the run ends in the state of an uninterrupted
# run, bitwise (tuberflow compare); and timeseries.csv lines are all complete.
set -uo pipefail
mpiexec=$1 exe=$2 case=$3 work=$4
end=0.3 every=0.01 # [s]: 6,000 steps, a checkpoint every 200
limit=30           # [s] for the job to end after the kill
rm -rf "$work" && mkdir -p "$work"
fail() { echo "FAIL: $*"; exit 1; }
args=(--set "Simulation/end time=$end" --set "Output/checkpoint interval=$every" --set "Output/final checkpoint=true")
$mpiexec -np 2 "$exe" run "$case" --output "$work/killed" "${args[@]}" > "$work/killed.log" 2>&1 &
pid=$!
for _ in $(seq 1200); do # until the second checkpoint is complete
  [ "$(ls "$work/killed" 2>/dev/null | grep -cE '^checkpoint_[0-9]+\.h5$')" -ge 2 ] && break
  kill -0 $pid 2>/dev/null || break
  sleep 0.05
done
victim=$(pgrep -P "$pid" -x tuberflow | tail -n 1)
[ -n "$victim" ] || fail "no rank process under mpirun $pid (did the run end first?)"
kill -KILL "$victim"
t0=$(date +%s.%N)
for _ in $(seq $((limit * 20))); do
  kill -0 $pid 2>/dev/null || break
  sleep 0.05
done
if kill -0 $pid 2>/dev/null; then
  pkill -KILL -P $pid; kill -KILL $pid
  fail "the job still runs $limit s after one rank was killed"
fi
rc=0 && wait $pid || rc=$?
took=$(python3 -c "import time; print(f'{time.time() - $t0:.1f}')")
[ $rc -ne 0 ] || fail "the job ended with exit code 0 after one rank was killed"
pgrep -f "$work/killed" > /dev/null && fail "a rank of the killed job is still running"
echo "ok  one rank killed: the job ended after $took s with exit code $rc"
last=$(ls "$work/killed" | grep -E '^checkpoint_[0-9]+\.h5$' | sort -t_ -k2 -n | tail -n 1)
[ -n "$last" ] || fail "no complete checkpoint left"
python3 - "$work/killed/timeseries.csv" <<'PY' || fail "timeseries.csv has an incomplete line"
import csv, sys
rows = list(csv.reader(open(sys.argv[1], newline="")))
bad = [i + 1 for i, r in enumerate(rows) if len(r) != len(rows[0])]
sys.exit(f"lines {bad}" if bad else 0)
PY
echo "ok  timeseries.csv: every line complete; continuing from $last ($(ls "$work/killed" | grep -c '\.part$') .part file(s) left)"
$mpiexec -np 3 "$exe" run "$case" --output "$work/killed" --restart "$work/killed/$last" "${args[@]}" > "$work/restarted.log" 2>&1 ||
  { cat "$work/restarted.log"; fail "the continuation from $last"; }
$mpiexec -np 2 "$exe" run "$case" --output "$work/full" "${args[@]}" > "$work/full.log" 2>&1 ||
  { cat "$work/full.log"; fail "the uninterrupted run"; }
"$exe" compare "$work/full/checkpoint.h5" "$work/killed/checkpoint.h5" || fail "the continued run's final state differs"
cmp "$work/full/timeseries.csv" "$work/killed/timeseries.csv" || fail "the continued time series differs"
echo PASS
