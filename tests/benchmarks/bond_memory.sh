#!/usr/bin/env bash
# Memory of a long bonded run (issue 17: "RSS after 1e5 and 1e6 steps of a bonded run agree
# within 5 %").
#
# usage: tests/benchmarks/bond_memory.sh BUILD_DIR
#   BUILD_DIR  a build of tuberflow (BUILD_DIR/apps/tuberflow; Release, FEM not needed); never built here
# environment:
#   STEPS      step counts, the first the reference (default "100000 1000000")
#   RANKS      rank counts (default "1 2")
#   LIMIT      largest allowed ratio of the peak RSS to the reference's (default 1.05)
#   BENCH_DIR  working directory (default BUILD_DIR/bench/bond_memory)
#   MPIRUN     launcher (default "mpirun --allow-run-as-root --oversubscribe")
#
# Runs bond_memory.prm (216 bonded soil spheres broken up by a paddle; debris leaves through a
# slot in the floor, so bonds break and partners of broken bonds leave all through the run; no
# snapshots or checkpoints) for each step count and rank count, every rank under /usr/bin/time -v,
# and prints one row per run: steps, ranks, the "Maximum resident set size" of the largest rank
# [kB], the ratio to the reference step count's at the same ranks, wall time, and what happened in
# the run (particles left, removed, bonds intact/broken, neighbour rebuilds). Exits 1 if a ratio
# exceeds LIMIT. About a minute in all on 2 cores (the 1e6-step runs 16-20 s each).
set -euo pipefail
usage() { sed -n '2,21p' "$0" | sed 's/^# \{0,1\}//' >&2; exit 2; }
[ $# -eq 1 ] || usage
HERE=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
BUILD=$(cd "$1" && pwd)
TUBERFLOW=$BUILD/apps/tuberflow
[ -x "$TUBERFLOW" ] || { echo "bond_memory.sh: $TUBERFLOW not found (build it first)" >&2; exit 1; }
[ -x /usr/bin/time ] || { echo "bond_memory.sh: /usr/bin/time is missing (apt-get install time)" >&2; exit 1; }
STEPS=${STEPS:-100000 1000000}
RANKS=${RANKS:-1 2}
LIMIT=${LIMIT:-1.05}
BENCH_DIR=${BENCH_DIR:-$BUILD/bench/bond_memory}
read -r -a MPIRUN <<< "${MPIRUN:-mpirun --allow-run-as-root --oversubscribe}"
PRM=$HERE/bond_memory.prm
DT=5e-5 # Simulation/time step of bond_memory.prm
mkdir -p "$BENCH_DIR"

# per-rank wrapper: GNU time's report of each rank in $TIMEPREFIX.rank<r>
cat > "$BENCH_DIR/rank_time.sh" <<'WRAP'
#!/usr/bin/env bash
exec /usr/bin/time -v -o "${TIMEPREFIX}.rank${OMPI_COMM_WORLD_RANK:-${PMI_RANK:-0}}" "$@"
WRAP
chmod +x "$BENCH_DIR/rank_time.sh"

# largest "Maximum resident set size" [kB] over the ranks of one run
peak_kb() { awk '/Maximum resident set size/{if($NF>m)m=$NF} END{print m}' "$1".rank*; }

ref_steps=${STEPS%% *}
status=0
printf '%-8s %-5s %-12s %-7s %-7s %s\n' steps ranks max_rss_kB ratio wall_s "end state"
for np in $RANKS; do
  ref_kb=
  for n in $STEPS; do
    out=$BENCH_DIR/s${n}_np$np
    rm -rf "$out" && mkdir -p "$out"
    end=$(python3 -c "print(repr($n * $DT))")
    t0=$(date +%s.%N)
    TIMEPREFIX=$out/time "${MPIRUN[@]}" -x TIMEPREFIX -np "$np" "$BENCH_DIR/rank_time.sh" "$TUBERFLOW" run "$PRM" \
      --output "$out" --set "Simulation/time step=$DT" --set "Simulation/end time=$end" > "$out.log" 2>&1 ||
      { tail -n 20 "$out.log"; echo "bond_memory.sh: the run of $n steps on $np ranks failed ($out.log)" >&2; exit 1; }
    t1=$(date +%s.%N)
    kb=$(peak_kb "$out/time")
    [ "$n" = "$ref_steps" ] && ref_kb=$kb
    ratio=$(python3 -c "print(f'{$kb / $ref_kb:.3f}')")
    state=$(python3 - "$out/summary.json" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
b = s["bonds"]["soil_soil"]
print(f"steps {s['steps']}, particles {s['particles']}, removed {s['particles_removed']}, "
      f"bonds intact {b['intact']} broken {b['broken']} of {b['formed']}, rebuilds {s['neighbour_rebuilds']}")
PY
)
    printf '%-8s %-5s %-12s %-7s %-7s %s\n' "$n" "$np" "$kb" "$ratio" "$(python3 -c "print(f'{$t1 - $t0:.0f}')")" "$state"
    if python3 -c "import sys; sys.exit(0 if $kb / $ref_kb > $LIMIT else 1)"; then
      echo "  ratio $ratio exceeds $LIMIT: memory grows with the step count"
      status=1
    fi
  done
done
exit $status
