#!/usr/bin/env bash
# usage: stopped_model.sh TUBERFLOW BASE.prm DATA.csv WORKDIR
# `tuberflow validate compare` stopped by SIGTERM while a model run is in progress: it exits 3
# with "no result of it is used", writes no report, does not tell how to continue the model run
# (that run's output goes with it, so no checkpoint is written), and leaves no scratch
# directory (/tmp/tuberflow_validate_PID).
set -euo pipefail
exe=$1 base=$2 data=$3 work=$4
rm -rf "$work" && mkdir -p "$work"
OMP_NUM_THREADS=1 "$exe" validate compare "$base" --data "$data" --no-plots --output "$work/report" \
  > "$work/out.log" 2> "$work/err.log" &
pid=$!
scratch=${TMPDIR:-/tmp}/tuberflow_validate_$pid
for _ in $(seq 600); do # until the model run has started (its output directory exists)
  compgen -G "$scratch/run_*" > /dev/null && break
  kill -0 "$pid" 2> /dev/null || break # it ended (e.g. an input error)
  sleep 0.05
done
compgen -G "$scratch/run_*" > /dev/null || { echo "FAIL: no model run started in 30 s"; cat "$work/err.log"; exit 1; }
sleep 0.5
kill -TERM "$pid"
rc=0
wait "$pid" || rc=$?
cat "$work/err.log"
fail=0
[ "$rc" -eq 3 ] || { echo "FAIL: exit code $rc, expected 3"; fail=1; }
grep -qF "no result of it is used" "$work/err.log" || { echo "FAIL: no 'no result of it is used'"; fail=1; }
if grep -qF "continue with" "$work/err.log"; then echo "FAIL: told how to continue a model run"; fail=1; fi
[ ! -e "$work/report/report.json" ] || { echo "FAIL: a report was written"; fail=1; }
[ ! -e "$scratch" ] || { echo "FAIL: scratch directory $scratch left: $(ls -R "$scratch" | head -5)"; fail=1; }
[ "$fail" -eq 0 ] && echo "stopped_model: exit 3, no report, no checkpoint, no scratch directory"
exit "$fail"
