#!/usr/bin/env bash
# The cost of the DEM-FEM coupling in the pintle-belt drop demo (inputs/coupling/belt_drop.prm,
# production ratio n = 20): the same run with the belt as a rigid mesh wall (Coupling/enable =
# false: the same triangles, not moving), coupled with the direct FEM model (Cholesky factor
# computed once) and coupled with the modal model (20 eigenmodes + static modes). Not part of
# ctest: it measures time.
#   tests/benchmarks/coupled_belt_drop.sh [BUILD_DIR] [RANKS...]     (default: build, 1 2)
# REPS=n (default 3) repeats every configuration, interleaved (rigid, direct, modal, rigid, ...),
# so the ratios of one repetition share the machine's state; END=t (default 1.0 s) the end time.
# Prints per run the wall time, the time loop's time (summary.json timed_loop_s: without the
# set-up, i.e. plugin load, FEM mesh, Cholesky factor or eigenmodes), peak RSS (/usr/bin/time -v) and the coupling's FEM / DEM / mapping
# / exchange seconds (summary.json), and per rank count the median ratios coupled / rigid. No FEM
# records are written (Coupling/fem output interval = 0: the first window and the end only).
# Time it only on an otherwise idle machine (check `uptime`).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
repo=$(cd "$here/../.." && pwd)
build=$(cd "${1:-$repo/build}" && pwd)
shift || true
ranks=${*:-1 2}
reps=${REPS:-3}
end=${END:-1.0}
exe=$build/apps/tuberflow
work=${BENCH_DIR:-$build/coupled_belt_drop_bench}
rm -rf "$work"
mkdir -p "$work"
# The modal variant of the part file (only Coupled part/Solver differs).
sed 's/^  set Solver = direct /  set Solver = modal  /' "$repo/inputs/coupling/belt_part.prm" > "$work/belt_part_modal.prm"
grep -q "Solver = modal" "$work/belt_part_modal.prm"
case_file=$repo/inputs/coupling/belt_drop.prm
mpi="mpirun --allow-run-as-root --oversubscribe"
run() { # tag ranks rep extra-args...
  local tag=$1 np=$2 rep=$3
  shift 3
  local out=$work/${tag}_np${np}_rep${rep}
  /usr/bin/time -v $mpi -np "$np" "$exe" run "$case_file" --output "$out" \
    --set "Simulation/end time=$end" --set "Output/snapshot interval=0" \
    --set "Coupling/fem output interval=0" "$@" > "$out.log" 2>&1
  local wall loop rss
  wall=$(python3 -c "import json; print(json.load(open('$out/summary.json'))['wall_time_s'])")
  loop=$(python3 -c "import json; print(json.load(open('$out/summary.json'))['timed_loop_s'])")
  rss=$(awk -F': ' '/Maximum resident set size/ {print $2}' "$out.log")
  python3 - "$out/summary.json" "$tag" "$np" "$rep" "$wall" "$loop" "$rss" <<'P'
import json, sys
j = json.load(open(sys.argv[1])); tag, np, rep, wall, loop, rss = sys.argv[2:]
c = j.get("coupling", {})
parts = "  ".join(f"{k[9:]}={c[k]:.2f}" for k in ("coupling_fem_s", "coupling_dem_s", "coupling_map_s", "coupling_exchange_s") if k in c)
print(f"{tag:7s} np={np} rep={rep}  wall {float(wall):7.2f} s  loop {float(loop):7.2f} s  peak RSS {int(rss) / 1024:6.0f} MB  {parts}")
P
  echo "$tag $np $rep $wall $loop" >> "$work/times.txt"
}
echo "machine: $(uptime)"
for np in $ranks; do
  for rep in $(seq 1 "$reps"); do
    run rigid "$np" "$rep" --set "Coupling/enable=false"
    run direct "$np" "$rep"
    run modal "$np" "$rep" --set "Coupling/part file=$work/belt_part_modal.prm"
  done
done
python3 - "$work/times.txt" <<'P'
import collections, statistics, sys
t = collections.defaultdict(dict)
for line in open(sys.argv[1]):
    tag, np, rep, wall, loop = line.split()
    t[(int(np), int(rep))][tag] = (float(wall), float(loop))
for np in sorted({k[0] for k in t}):
    reps = [v for k, v in t.items() if k[0] == np]
    for tag in ("direct", "modal"):
        for i, what in ((1, "time loop"), (0, "wall incl. set-up")):
            r = [v[tag][i] / v["rigid"][i] for v in reps]
            print(f"np={np}: {tag}/rigid, {what}: median {statistics.median(r):.2f} "
                  f"(repetitions: {', '.join(f'{x:.2f}' for x in r)})")
P
