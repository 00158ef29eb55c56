#!/usr/bin/env bash
# FEM benchmark (not a ctest): time per implicit generalised-alpha step of the pintle-belt segment
# (inputs/fem/pintle_belt.prm) at 1 and 2 ranks, and CG/BoomerAMG iterations per step at several
# global refinement levels.
#
# usage: tests/benchmarks/fem_belt.sh BUILD_DIR [LEVELS] [STEPS] [PRECONDITIONER]
#   BUILD_DIR       build tree containing apps/tuberflow or tests/fem/tuberflow_fem_run
#   LEVELS          refinement levels, default "0 1 2"
#   STEPS           time steps per run, default 3
#   PRECONDITIONER  gamg (default, as in pintle_belt.prm) or boomeramg
# Prints one line per run; raw summaries are kept in $BUILD_DIR/fem_belt_bench/.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
build="$(cd "${1:?usage: fem_belt.sh BUILD_DIR [LEVELS] [STEPS]}" && pwd)"
levels="${2:-0 1 2}"
steps="${3:-3}"
preconditioner="${4:-gamg}"
case_file="$here/../../inputs/fem/pintle_belt.prm"

if [[ -x "$build/apps/tuberflow" ]]; then
  run=("$build/apps/tuberflow" fem)
elif [[ -x "$build/tests/fem/tuberflow_fem_run" ]]; then
  run=("$build/tests/fem/tuberflow_fem_run")
else
  echo "fem_belt.sh: neither apps/tuberflow nor tests/fem/tuberflow_fem_run in $build" >&2
  exit 1
fi

work="$build/fem_belt_bench"
mkdir -p "$work"
dt=1e-3
end_time=$(python3 -c "print($steps * $dt)")

echo "pintle belt, generalised-alpha, CG + $preconditioner, rtol 1e-8"
printf "%-6s %-6s %-9s %-8s %-12s %-14s\n" level ranks dofs steps "its/step" "s/step"
for level in $levels; do
  prm="$work/belt_${preconditioner}_level$level.prm"
  # Later "set" lines override earlier ones: the benchmark uses a coarse base mesh (0.04 m cells)
  # refined `level` times, no output, the number of steps requested.
  cat "$case_file" > "$prm"
  cat >> "$prm" <<EOP
subsection Geometry
  set Global refinements = $level
  subsection Pintle belt
    set Element size = 0.04
  end
end
subsection Time
  set Time step = $dt
  set End time = $end_time
end
subsection Linear solver
  set Preconditioner = $preconditioner
end
subsection Output
  set Write VTU = false
  set Verbose = false
end
EOP
  for ranks in 1 2; do
    out="$work/${preconditioner}_level${level}_np${ranks}"
    mpirun --allow-run-as-root --oversubscribe -np "$ranks" "${run[@]}" "$prm" --output "$out" \
      > "$out.log" 2>&1
    python3 - "$out/summary.json" "$level" "$ranks" <<'EOP'
import json, sys
s = json.load(open(sys.argv[1]))
its = s["solver_iterations_per_step"]
print(f'{sys.argv[2]:<6} {sys.argv[3]:<6} {s["dofs"]:<9} {s["steps"]:<8} {its:<12.1f} '
      f'{s["time_per_step_s"]:<14.4f}')
EOP
  done
done
