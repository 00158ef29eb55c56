#!/bin/bash
# The coupling's cost on the DEM side (coupling/README.md, "Cost"): a bed of soil-like spheres
# resting on a Q2 plate (the test-only spring plate, whose FEM step is negligible), coupled
# (explicit scheme, ratio n) against the same triangles as a rigid mesh wall.
#
#   tests/benchmarks/coupling.sh [SPHERES] [FACES_PER_SIDE] [RATIO] [RANKS]     (defaults 2000 12 10 1)
#
# 1. Wall clock, REPS (default 3) interleaved pairs rigid/coupled: microseconds per DEM step, the
#    per-window means of the coupling time series (DEM substeps, FEM, mapping, exchange) and the
#    median ratio coupled/rigid. Only meaningful on a quiet machine (check `uptime`).
# 2. With CALLGRIND=1 (1 rank, fewer steps): instruction counts of DemSolver::step (inclusive) for
#    both runs and of the coupling's parts, which do not depend on the machine's load.
# BIN overrides the driver (default build/tests/coupling/coupling_benchmark).
set -euo pipefail
SPHERES=${1:-2000}
FACES=${2:-12}
RATIO=${3:-10}
RANKS=${4:-1}
REPS=${REPS:-3}
WARMUP=${WARMUP:-2000}
TIMED=${TIMED:-4000}
BIN=${BIN:-build/tests/coupling/coupling_benchmark}
MPI="mpirun --allow-run-as-root --oversubscribe -np ${RANKS}"
[ -x "$BIN" ] || { echo "no benchmark driver $BIN (cmake --build build --target coupling_benchmark)"; exit 2; }
echo "load: $(uptime)"
ratios=()
for rep in $(seq 1 "$REPS"); do
  r=$($MPI "$BIN" rigid "$SPHERES" "$FACES" "$RATIO" "$WARMUP" "$TIMED" | grep '^mode=')
  c=$($MPI "$BIN" coupled "$SPHERES" "$FACES" "$RATIO" "$WARMUP" "$TIMED")
  echo "$r"
  echo "$c"
  ur=$(echo "$r" | sed -E 's/.*us_per_step=([0-9.]+).*/\1/')
  uc=$(echo "$c" | grep '^mode=' | sed -E 's/.*us_per_step=([0-9.]+).*/\1/')
  ratios+=("$(python3 -c "print($uc / $ur)")")
done
python3 - "${ratios[@]}" <<'PY'
import statistics, sys
r = [float(x) for x in sys.argv[1:]]
print("wall-clock ratio coupled/rigid per DEM step: median %.3f (runs: %s)" % (statistics.median(r), ", ".join("%.3f" % x for x in r)))
PY
if [ "${CALLGRIND:-0}" = "1" ]; then
  out=${BENCH_DIR:-build/bench}
  mkdir -p "$out"
  for mode in rigid coupled; do
    valgrind --tool=callgrind --callgrind-out-file="$out/coupling_$mode.callgrind" \
      "$BIN" "$mode" "$SPHERES" "$FACES" "$RATIO" 300 400 > "$out/coupling_$mode.log" 2>&1
  done
  step() { callgrind_annotate --inclusive=yes "$1" | awk '/DemSolver::step\(\)/ && !done {gsub(",", "", $1); print $1; done = 1}'; }
  ir_r=$(step "$out/coupling_rigid.callgrind")
  ir_c=$(step "$out/coupling_coupled.callgrind")
  echo "instructions in DemSolver::step (700 steps): rigid $ir_r, coupled $ir_c, ratio $(python3 -c "print('%.3f' % ($ir_c / $ir_r))")"
  callgrind_annotate --inclusive=yes "$out/coupling_coupled.callgrind" |
    grep -E 'CouplingObserver::(after_forces|before_wall_update|begin_window|finish_window|reduce|advance_fem|set_surface)|LoadAccumulator::add\(' || true
fi
