#!/usr/bin/env bash
# usage: restart_bitwise.sh "MPIEXEC..." TUBERFLOW CASE.prm WORKDIR CHECKPOINT_TIME CHECKPOINT_STEP
# An uninterrupted 2-rank run writes a checkpoint half way; a 3-rank run restarted from it must end
# in a bitwise-identical state.
set -euo pipefail
mpiexec=$1 exe=$2 case=$3 work=$4 t=$5 step=$6
rm -rf "$work"
$mpiexec -np 2 "$exe" run "$case" --output "$work/full" --set "Output/checkpoint interval=$t" | tail -n 1
$mpiexec -np 3 "$exe" run "$case" --output "$work/restarted" --restart "$work/full/checkpoint_$step.h5" | tail -n 1
"$exe" compare "$work/full/checkpoint.h5" "$work/restarted/checkpoint.h5"
