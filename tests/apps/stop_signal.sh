#!/usr/bin/env bash
# usage: stop_signal.sh MODE TUBERFLOW CASE.prm WORKDIR "MPIEXEC..." [RANKS [SIGNAL [TARGET]]]
# A run stopped while it goes (issue 17). The run writes a time-series row every 20 steps; the
# signal is sent once timeseries.csv holds at least 5 rows (not after a fixed sleep).
#   MODE term  SIGNAL (default TERM) to the process (RANKS = 1: tuberflow itself; RANKS > 1:
#              TARGET mpirun (default), which forwards it to every rank, or TARGET rank: one of
#              the ranks only, as a batch system signals the tasks themselves; the others must
#              learn of it at the collective check): exit code 3 (mpirun's own code after a
#              SIGTERM or SIGINT to it: Open MPI ends with 1 then), the message with the command to continue,
#              the checkpoint, the time series up to the stop step, summary.json interrupted at
#              that step; then the printed command continues the run in the same directory, and
#              its final checkpoint, its summary (but the timing keys and the counts of neighbour
#              rebuilds and rebalances: a checkpoint does not hold them) and its time series equal an
#              uninterrupted run's (the checkpoint bitwise: tuberflow compare; the others byte for
#              byte), and so does its snapshot index particles.xdmf.
#   MODE kill  SIGKILL: the time series keeps every row written (at most one interval behind the
#              state reached) and every line is complete (the same number of fields as the header).
set -uo pipefail
mode=$1 exe=$2 case=$3 work=$4 mpiexec=$5 ranks=${6:-1} sig=${7:-TERM} target=${8:-mpirun}
series_steps=20 # Output/time series interval / time step (5e-5 s)
interval=0.001  # [s]
snapshots=0.005 # [s] = 100 steps
end=0.05        # [s] = 1,000 steps at 1 rank; 20,000 at more: mpirun forwards a signal to the
[ "$ranks" -gt 1 ] && end=1.0 # ranks late, by more than 3,000 steps of this case (1.3 s) when
                              # other tests share the cores (measured in CI; 4,000 were too few)
rm -rf "$work" && mkdir -p "$work"
fail() { echo "FAIL: $*"; exit 1; }
launch() { # launch DIR ARGS...: the run in the background; $pid is the signalled process
  local dir=$1; shift
  if [ "$ranks" -gt 1 ]; then
    $mpiexec -np "$ranks" "$exe" run "$case" --output "$dir" --set "Output/time series interval=$interval" \
      --set "Output/snapshot interval=$snapshots" --set "Simulation/end time=$end" "$@" >"$dir.out" 2>"$dir.err" &
  else
    "$exe" run "$case" --output "$dir" --set "Output/time series interval=$interval" \
      --set "Output/snapshot interval=$snapshots" --set "Simulation/end time=$end" "$@" >"$dir.out" 2>"$dir.err" &
  fi
  pid=$!
}
rows() { [ -f "$1/timeseries.csv" ] && echo $(($(wc -l <"$1/timeseries.csv") - 1)) || echo 0; }
wait_rows() { # wait_rows DIR N: until the series has N rows (or the run ended)
  for _ in $(seq 600); do
    [ "$(rows "$1")" -ge "$2" ] && return 0
    kill -0 "$pid" 2>/dev/null || return 1
    sleep 0.05
  done
  return 1
}
# The rows of a CSV whose lines all have the header's number of fields (else: which line breaks).
check_csv() {
  python3 - "$1" <<'PY'
import csv, sys
rows = list(csv.reader(open(sys.argv[1], newline="")))
bad = [i + 1 for i, r in enumerate(rows) if len(r) != len(rows[0])]
sys.exit(f"{sys.argv[1]}: lines {bad} do not have {len(rows[0])} fields" if bad else 0)
PY
}

stopped=$work/stopped
launch "$stopped" --set "Output/progress interval=0" # a progress line per row
wait_rows "$stopped" 5 || fail "the run ended or did not write 5 rows: $(cat "$stopped.err")"
kill -0 "$pid" 2>/dev/null || fail "the run ended before the signal"
if [ "$mode" = kill ]; then
  kill -KILL "$pid"
  wait "$pid"
  [ "$ranks" -gt 1 ] && sleep 1 # the ranks of a killed mpirun go too
  check_csv "$stopped/timeseries.csv" || fail "timeseries.csv does not parse"
  n=$(rows "$stopped")
  [ "$n" -ge 5 ] || fail "only $n rows left after kill -9"
  last=$(tail -n 1 "$stopped/timeseries.csv" | cut -d, -f1)
  [ $((last % series_steps)) -eq 0 ] || fail "last row at step $last is off the interval grid"
  [ "$last" -eq $(((n - 1) * series_steps)) ] || fail "rows are missing: $n rows, last at step $last"
  shown=$(grep -o "step [0-9]*/" "$stopped.out" | tail -n 1 | tr -dc 0-9)
  [ -n "$shown" ] || fail "no progress line"
  [ "$last" -ge "$shown" ] || fail "the last progress line shows step $shown, the last row is at $last"
  echo "PASS: kill -9 left $n complete rows (last at step $last)"
  exit 0
fi
expected=3
if [ "$ranks" -gt 1 ] && [ "$target" = rank ]; then
  # mpirun starts the ranks as its children; signal the last of them only
  victim=$(pgrep -P "$pid" -x tuberflow | tail -n 1)
  [ -n "$victim" ] || fail "no rank process under mpirun $pid"
  kill -"$sig" "$victim"
else
  kill -"$sig" "$pid"
  [ "$ranks" -gt 1 ] && [ "$sig" != USR1 ] && expected=1 # mpirun reports its own end
fi
wait "$pid"
rc=$?
cat "$stopped.err"
[ $rc -eq $expected ] || fail "exit code $rc, expected $expected"
grep -q "stopped by SIG$sig at step" "$stopped.err" || fail "no stop message (did the run end before the signal took effect? $(tail -n 1 "$stopped.out"))"
cmd=$(grep -A1 "continue with:" "$stopped.err" | tail -n 1 | sed 's/^ *//')
[ -n "$cmd" ] || fail "no command to continue"
step=$(python3 -c "import json; print(json.load(open('$stopped/summary.json'))['stop_step'])")
python3 "$(dirname "$0")/json_check.py" "$stopped/summary.json" 'interrupted' "stop_step == steps == $step" \
  "stop_signal == 'SIG$sig'" "stop_step % 10 == 0" "stop_checkpoint.endswith('checkpoint_$step.h5')" || fail "summary.json"
[ -s "$stopped/checkpoint_$step.h5" ] || fail "no checkpoint_$step.h5"
[ ! -e "$stopped/checkpoint.h5" ] || fail "a final checkpoint.h5 of an unfinished run"
check_csv "$stopped/timeseries.csv" || fail "timeseries.csv does not parse"
last=$(tail -n 1 "$stopped/timeseries.csv" | cut -d, -f1)
[ "$last" -eq "$step" ] || fail "time series ends at step $last, the run stopped at $step"
[ "$(rows "$stopped")" -eq $((step / series_steps + 1 + (step % series_steps != 0))) ] || fail "rows missing before the stop"
echo "stopped at step $step with $(rows "$stopped") rows; continuing: $cmd"
# The printed command, as a user would paste it (at the same rank count).
cmd=${cmd/#tuberflow /}
if [ "$ranks" -gt 1 ]; then eval "$mpiexec -np $ranks $exe $cmd" >"$stopped.out2"; else eval "$exe $cmd" >"$stopped.out2"; fi \
  || fail "the continued run failed"
full=$work/full
launch "$full" --set "Output/progress interval=0"
wait "$pid" || fail "the uninterrupted run failed"
"$exe" compare "$full/checkpoint.h5" "$stopped/checkpoint.h5" || fail "final states differ"
cmp "$full/timeseries.csv" "$stopped/timeseries.csv" || fail "time series differ"
cmp "$full/particles.xdmf" "$stopped/particles.xdmf" || fail "snapshot indexes differ"
# The summaries: the same keys and values but the timing keys and the counters a checkpoint does
# not hold. Numbers that are sums over the particles (kinetic energy, wall forces) are added in
# each rank's storage order, which a restart changes: at more than one rank they may differ in
# the last bits (relative 1e-12) while the states are bitwise equal; at one rank: exactly equal.
python3 - "$full/summary.json" "$stopped/summary.json" "$ranks" <<'PY' || fail "summaries differ"
import json, math, sys
skip = {"wall_time_s", "timed_steps", "timed_loop_s", "particle_steps_per_s", "neighbour_rebuilds", "rebalances"}
a, b = (json.load(open(f)) for f in sys.argv[1:3])
rtol = 0.0 if int(sys.argv[3]) == 1 else 1e-12
def same(x, y, path):
    if isinstance(x, dict) and isinstance(y, dict):
        if x.keys() != y.keys():
            return print(f"{path}: keys {sorted(x)} != {sorted(y)}") or False
        return all([same(x[k], y[k], f"{path}/{k}") for k in x if k not in skip])
    if isinstance(x, list) and isinstance(y, list):
        return len(x) == len(y) and all([same(u, v, f"{path}[{i}]") for i, (u, v) in enumerate(zip(x, y))])
    ok = x == y or (type(x) is float and type(y) is float and math.isclose(x, y, rel_tol=rtol, abs_tol=0))
    if not ok:
        print(f"{path}: {x!r} != {y!r}")
    return ok
sys.exit(0 if same(a, b, "") else 1)
PY
echo "PASS: stopped at step $step (exit 3), continued to the same final state, series and summary"
