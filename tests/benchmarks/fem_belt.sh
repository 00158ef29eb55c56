#!/usr/bin/env bash
# FEM benchmark (not a ctest): the cost of one implicit generalised-alpha step of the pintle-belt
# segment (inputs/fem/pintle_belt.prm, linear model, its own loads) at several global refinement
# levels, on the two paths:
#   old - `tuberflow fem` (distributed ElasticSolver, CG + AMG, at 1 and 2 ranks);
#   new - the coupling's FEM part (tuberflow_fem_part_bench over coupling::FemPart) with
#         Coupled part/Solver = direct (replicated model, sparse Cholesky factorised once) and
#         modal (static + MODES eigenmodes), at 1 rank (the replicated model does the same work
#         on every rank).
#
# usage: tests/benchmarks/fem_belt.sh BUILD_DIR [LEVELS] [STEPS] [PRECONDITIONER]
#   BUILD_DIR       build tree (apps/tuberflow or tests/fem/tuberflow_fem_run, and
#                   tests/coupling_fem/tuberflow_fem_part_bench)
#   LEVELS          refinement levels of the 0.04 m base mesh, default "0 1" (4,005 and 23,595 dofs)
#   STEPS           time steps per run, default 3 (the new path's first step factorises)
#   PRECONDITIONER  gamg (default, as in pintle_belt.prm) or boomeramg, old path
# environment:
#   MODE=wall       (default) wall times; REPS repetitions (default 1), old and new interleaved
#                   within each repetition, so that their ratio is fair on a shared machine;
#   MODE=callgrind  instructions per step (valgrind --tool=callgrind, counting only inside the
#                   step function): each path runs once with 1 step (= the first step, which
#                   assembles/factorises the operator) and once with STEPS steps; the steady
#                   cost per step is their difference / (STEPS - 1). Machine-independent, usable
#                   while other jobs run; slow (~50x), so STEPS=2 or 3.
#   MODES=20        eigenmodes of the modal path; NEW_SOLVERS="direct modal".
#   MODEL=linear    or neo-Hookean (Material model/Model; then use NEW_SOLVERS=direct).
# Prints one line per run; raw output is kept in $BUILD_DIR/fem_belt_bench/.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
build="$(cd "${1:?usage: fem_belt.sh BUILD_DIR [LEVELS] [STEPS] [PRECONDITIONER]}" && pwd)"
levels="${2:-0 1}"
steps="${3:-3}"
preconditioner="${4:-gamg}"
mode="${MODE:-wall}"
reps="${REPS:-1}"
modes="${MODES:-20}"
new_solvers="${NEW_SOLVERS:-direct modal}"
model="${MODEL:-linear}"
case_file="$here/../../inputs/fem/pintle_belt.prm"

if [[ -x "$build/apps/tuberflow" ]]; then
  old=("$build/apps/tuberflow" fem)
elif [[ -x "$build/tests/fem/tuberflow_fem_run" ]]; then
  old=("$build/tests/fem/tuberflow_fem_run")
else
  echo "fem_belt.sh: neither apps/tuberflow nor tests/fem/tuberflow_fem_run in $build" >&2
  exit 1
fi
new="$build/tests/coupling_fem/tuberflow_fem_part_bench"
if [[ ! -x "$new" ]]; then
  echo "fem_belt.sh: $new is missing (build target tuberflow_fem_part_bench)" >&2
  exit 1
fi

work="$build/fem_belt_bench"
mkdir -p "$work"
dt=1e-3

# The case file with the benchmark's overrides (later "set" lines win): a coarse base mesh
# (0.04 m cells) refined `level` times, no output, the steps requested, the new path's solver.
make_prm() { # level solver steps -> file
  local prm="$work/belt_${model}_level$1_$2_steps$3.prm" end_time
  end_time=$(python3 -c "print($3 * $dt)")
  cat "$case_file" > "$prm"
  cat >> "$prm" <<EOP
subsection Geometry
  set Global refinements = $1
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
subsection Coupled part
  set Solver = $2
  set Modes = $modes
end
subsection Material model
  set Model = $model
end
EOP
  echo "$prm"
}

# Peak resident memory [MB] of the largest rank, from /usr/bin/time -v logs.
peak_rss() { grep -h "Maximum resident set size" "$@" | awk '{ if ($6 > m) m = $6 } END { printf "%.0f", m / 1024 }'; }

# Instructions counted by callgrind (inside the step function) in the output file $1.
instructions() { grep -h "^summary:" "$1" | awk '{ print $2 }'; }
# "first-step rest-per-step" from the 1-step and the $steps-step counts.
per_step() { python3 -c "a, b = $1, $2; print(f'{a:.4g} {(b - a) / max($steps - 1, 1):.4g}')"; }

run_old() { # level ranks rep
  local prm out log
  if [[ "$mode" == callgrind ]]; then
    local counts=()
    for n in 1 "$steps"; do
      prm=$(make_prm "$1" direct "$n")
      out="$work/old_${model}_level$1_cg_steps$n"
      rm -rf "$out"
      mpirun --allow-run-as-root --oversubscribe -np 1 valgrind --tool=callgrind \
        --toggle-collect='*TimeIntegratorT<tuberflow::fem::ElasticSolver>::advance*' \
        --callgrind-out-file="$out.callgrind" "${old[@]}" "$prm" --output "$out" > "$out.log" 2>&1
      counts+=("$(instructions "$out.callgrind")")
    done
    read -r first rest < <(per_step "${counts[0]}" "${counts[1]}")
    printf "%-22s %-6s %-6s %-9s %-14s %-14s\n" "old CG+$preconditioner" "$1" 1 \
      "$(python3 -c "import json;print(json.load(open('$out/summary.json'))['dofs'])")" "$first" "$rest"
    return
  fi
  prm=$(make_prm "$1" direct "$steps")
  out="$work/old_${model}_level$1_np$2_rep$3"
  log="$out.log"
  rm -rf "$out"
  mpirun --allow-run-as-root --oversubscribe -np "$2" /usr/bin/time -v "${old[@]}" "$prm" \
    --output "$out" > "$log" 2>&1
  python3 - "$out/summary.json" "$1" "$2" "$(peak_rss "$log")" "$preconditioner" <<'EOP'
import json, sys
s = json.load(open(sys.argv[1]))
setup = s["wall_time_s"] - s["steps"] * s["time_per_step_s"]
print(f'{"old CG+" + sys.argv[5]:<22} {sys.argv[2]:<6} {sys.argv[3]:<6} {s["dofs"]:<9} '
      f'{setup:<10.3f} {"-":<12} {s["time_per_step_s"]:<12.4f} {sys.argv[4]:<8} '
      f'{s["solver_iterations_per_step"]:.0f} CG its/step')
EOP
}

# The JSON line of a tuberflow_fem_part_bench log.
bench_json() { grep -h '^{' "$1" | tail -1; }

run_new() { # level solver rep
  local prm out
  if [[ "$mode" == callgrind ]]; then
    local counts=()
    for n in 1 "$steps"; do
      prm=$(make_prm "$1" "$2" "$n")
      out="$work/new_${model}_level$1_$2_cg_steps$n"
      valgrind --tool=callgrind --toggle-collect='*IntegratedFemPart<*>::advance*' \
        --callgrind-out-file="$out.callgrind" "$new" "$prm" "$n" > "$out.log" 2>&1
      counts+=("$(instructions "$out.callgrind")")
    done
    read -r first rest < <(per_step "${counts[0]}" "${counts[1]}")
    printf "%-22s %-6s %-6s %-9s %-14s %-14s\n" "new $2" "$1" 1 \
      "$(bench_json "$out.log" | python3 -c "import json,sys;print(json.load(sys.stdin)['dofs'])")" \
      "$first" "$rest"
    return
  fi
  prm=$(make_prm "$1" "$2" "$steps")
  out="$work/new_${model}_level$1_$2_rep$3"
  "$new" "$prm" "$steps" > "$out.log" 2>&1
  bench_json "$out.log" | python3 -c "
import json, sys
s = json.load(sys.stdin)
print(f'{\"new $2\":<22} {$1:<6} {1:<6} {s[\"dofs\"]:<9} {s[\"setup_s\"]:<10.3f} '
      f'{s[\"first_step_s\"]:<12.4f} {s[\"step_s\"]:<12.5f} {s[\"max_rss_mb\"]:<8.0f} '
      f'{s[\"iterations_per_step\"]:.2f} its/step')"
}

echo "pintle belt ($model), generalised-alpha (dt = $dt s), $steps steps per run, mode $mode, $(nproc) cores," \
     "load average $(cut -d' ' -f1-3 /proc/loadavg)"
if [[ "$mode" == callgrind ]]; then
  printf "%-22s %-6s %-6s %-9s %-14s %-14s\n" path level ranks "dofs/size" "Ir 1st step" "Ir/step (rest)"
else
  printf "%-22s %-6s %-6s %-9s %-10s %-12s %-12s %-8s\n" path level ranks "dofs/size" "setup s" \
    "1st step s" "s/step" "RSS MB"
fi
for rep in $(seq 1 "$reps"); do
  for level in $levels; do
    run_old "$level" 1 "$rep"
    for solver in $new_solvers; do
      run_new "$level" "$solver" "$rep"
    done
    [[ "$mode" == callgrind ]] || run_old "$level" 2 "$rep"
  done
done
