#!/usr/bin/env bash
# usage: ranks_bitwise.sh "MPIEXEC..." TUBERFLOW CASE.prm WORKDIR [--set ...]
# Runs the case at 1, 2 and 3 ranks and requires bitwise-identical particle states (positions,
# velocities, angular velocities matched by id) in the final checkpoints.
set -euo pipefail
mpiexec=$1 exe=$2 case=$3 work=$4
shift 4
rm -rf "$work"
for n in 1 2 3; do
  $mpiexec -np $n "$exe" run "$case" --output "$work/np$n" "$@" > "$work.np$n.log" 2>&1 ||
    { cat "$work.np$n.log"; exit 1; }
  tail -n 1 "$work.np$n.log"
done
"$exe" compare "$work/np1/checkpoint.h5" "$work/np2/checkpoint.h5"
"$exe" compare "$work/np1/checkpoint.h5" "$work/np3/checkpoint.h5"
