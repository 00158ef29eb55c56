#!/usr/bin/env bash
# usage: restart_machine.sh "MPIEXEC..." TUBERFLOW COMMAND CASE.prm WORKDIR CHECKPOINT_TIME|signal SERIES [--set ...]
# A machine case (the Paper 1 rig, the Paper 2 separator) continued from a checkpoint on another
# rank count ends exactly as an uninterrupted run (issue 17). With CHECKPOINT_TIME: a 2-rank run
# writes checkpoints every CHECKPOINT_TIME seconds; a copy of its directory is continued on 3 ranks
# from the first one (the rows the run wrote after it are dropped and written again). With
# `signal`: a 2-rank run is stopped by SIGUSR1 to one of its ranks once the first SERIES file has 10
# rows (exit 3, a checkpoint_<step>.h5) and its directory is continued on 3 ranks from the
# checkpoint, beside an uninterrupted 2-rank run. The continuation's summary.json must equal
# the uninterrupted run's, key for key, but for what a checkpoint does not hold (the rank count,
# the timing keys (a coupled case's too), the counts of neighbour rebuilds, rebalances and FEM
# factorisations), and the
# files named in SERIES (comma-separated: time series, samples) byte for byte. The checkpoint is
# copied with the files beside it (CHECKPOINT*: a coupled run's CHECKPOINT.fem).
set -euo pipefail
mpiexec=$1 exe=$2 cmd=$3 case=$4 work=$5 t=$6 series=$7
shift 7
IFS=, read -ra files <<< "$series"
rm -rf "$work" && mkdir -p "$work"
fail() { echo "FAIL: $*"; exit 1; }
if [ "$t" = signal ]; then
  $mpiexec -np 2 "$exe" $cmd "$case" --output "$work/restarted" "$@" > "$work/stopped.log" 2>&1 &
  pid=$!
  for _ in $(seq 1200); do
    [ -f "$work/restarted/${files[0]}" ] && [ "$(wc -l < "$work/restarted/${files[0]}")" -gt 10 ] && break
    kill -0 $pid 2>/dev/null || break
    sleep 0.05
  done
  victim=$(pgrep -P "$pid" -x tuberflow | tail -n 1)
  [ -n "$victim" ] || fail "no rank process under mpirun $pid (did the run end first?)"
  kill -USR1 "$victim"
  rc=0 && wait $pid || rc=$?
  [ $rc -eq 3 ] || { cat "$work/stopped.log"; fail "the stopped run's exit code is $rc, not 3"; }
  first=$(python3 -c "import json,os; print(os.path.basename(json.load(open('$work/restarted/summary.json'))['stop_checkpoint']))")
  cp "$work/restarted/$first"* "$work/" # with the files beside it (a coupled run's $first.fem)
  $mpiexec -np 2 "$exe" $cmd "$case" --output "$work/full" "$@" > "$work/full.log" 2>&1 ||
    { cat "$work/full.log"; fail "the uninterrupted run"; }
else
  $mpiexec -np 2 "$exe" $cmd "$case" --output "$work/full" --set "Output/checkpoint interval=$t" "$@" > "$work/full.log" 2>&1 ||
    { cat "$work/full.log"; fail "the uninterrupted run"; }
  first=$(ls "$work/full" | grep -E '^checkpoint_[0-9]+\.h5$' | sort -t_ -k2 -n | head -n 1)
  [ -n "$first" ] || fail "the uninterrupted run wrote no checkpoint_<step>.h5"
  cp -r "$work/full" "$work/restarted"
  cp "$work/full/$first"* "$work/"
fi
rm -f "$work/restarted/summary.json"
$mpiexec -np 3 "$exe" $cmd "$case" --output "$work/restarted" --restart "$work/$first" "$@" > "$work/restarted.log" 2>&1 ||
  { cat "$work/restarted.log"; fail "the restarted run"; }
echo "continued on 3 ranks from $first"
python3 - "$work/full/summary.json" "$work/restarted/summary.json" <<'PY'
import json, sys
volatile = {"ranks", "wall_time_s", "timed_steps", "timed_loop_s", "particle_steps_per_s",
            "neighbour_rebuilds", "rebalances"}
# A coupled case's wall times and the process's factorisations (coupling/README.md, summary keys).
coupling_times = {"coupling_fem_s", "coupling_dem_s", "coupling_map_s", "coupling_exchange_s",
                  "coupling_fem_s_per_window", "coupling_dem_s_per_window", "fem_factorisations"}
a, b = (json.load(open(f)) for f in sys.argv[1:3])
def strip(c):  # the coupling keys of one part, or of several ({part: keys})
    for k in list(c):
        if k in coupling_times:
            del c[k]
        elif isinstance(c[k], dict):
            strip(c[k])
for j in (a, b):
    strip(j.get("coupling", {}))
diff = [k for k in sorted(set(a) | set(b)) if k not in volatile and a.get(k) != b.get(k)]
for k in diff:
    print("FAIL: summary.json %s: uninterrupted %s, restarted %s" % (k, a.get(k), b.get(k)))
sys.exit(1 if diff else print("ok  summary.json equal but for", ", ".join(sorted(volatile & set(a)))))
PY
for f in "${files[@]}"; do
  cmp "$work/full/$f" "$work/restarted/$f" || { echo "FAIL: $f differs"; exit 1; }
  echo "ok  $f identical ($(wc -l < "$work/full/$f") lines)"
done
