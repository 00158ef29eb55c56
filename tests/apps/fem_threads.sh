#!/usr/bin/env bash
# usage: fem_threads.sh TUBERFLOW CASE.prm WORKDIR
# One OpenMP thread per MPI rank in a coupled run (coupling/fem_plugin_loader.h): the largest
# number of threads of the process during a run of CASE (a coupled case whose FEM part uses the
# direct solver, i.e. CHOLMOD, which starts 4 OpenMP threads unless capped), polled every 50 ms,
# must stay below that of the same run with OMP_THREAD_LIMIT=4 set by the user (which the
# loader keeps): that run shows the probe sees CHOLMOD's threads, so the test can fail.
set -euo pipefail
exe=$1 case_file=$2 work=$3
rm -rf "$work" && mkdir -p "$work"
peak_threads() { # peak_threads OUT [ENV=V ...]: runs the case, prints the peak thread count
  local out=$1; shift
  env OMP_NUM_THREADS=1 "$@" "$exe" run "$case_file" --output "$work/$out" > "$work/$out.log" 2>&1 &
  local pid=$! peak=0 n
  while kill -0 "$pid" 2> /dev/null; do
    n=$(ls "/proc/$pid/task" 2> /dev/null | wc -l)
    [ "$n" -gt "$peak" ] && peak=$n
    sleep 0.05
  done
  wait "$pid" || { cat "$work/$out.log"; exit 1; }
  echo "$peak"
}
capped=$(peak_threads default)
uncapped=$(peak_threads limit4 OMP_THREAD_LIMIT=4)
echo "fem_threads: peak threads $capped (default) against $uncapped (OMP_THREAD_LIMIT=4)"
[ "$uncapped" -ge $((capped + 3)) ] || { echo "FAIL: the default run had CHOLMOD's extra threads (or the probe saw none)"; exit 1; }
