#!/usr/bin/env bash
# usage: compare_builds.sh OLD_TUBERFLOW NEW_TUBERFLOW WORKDIR [NP]
# Runs the regression cases of tests/data with two builds of tuberflow (e.g. before and after a
# change that claims "results bitwise unchanged") on NP ranks (default 2) and requires
# bitwise-identical final states (`tuberflow compare`: positions, velocities, angular velocities
# matched by id). Not a ctest test (it needs a second build); run by hand, e.g.
#   git worktree add /tmp/ref <base> && cmake -S /tmp/ref -B /tmp/ref/build -DCMAKE_BUILD_TYPE=Release
#   cmake --build /tmp/ref/build -j2 --target tuberflow
#   tests/apps/compare_builds.sh /tmp/ref/build/apps/tuberflow build/apps/tuberflow /tmp/cmp
set -euo pipefail
old=$1 new=$2 work=$3 np=${4:-2}
data=$(cd "$(dirname "$0")/../data" && pwd)
mpi="mpirun --allow-run-as-root --oversubscribe -np $np"
rm -rf "$work" && mkdir -p "$work"
status=0
run_pair() { # name, subcommand, state file, case, extra args...
  local name=$1 cmd=$2 state=$3 case=$4
  shift 4
  for b in old new; do
    local exe=$old
    [ $b = new ] && exe=$new
    $mpi "$exe" $cmd "$case" --output "$work/$name.$b" "$@" > "$work/$name.$b.log" 2>&1 ||
      { cat "$work/$name.$b.log"; echo "FAIL: $name ($b build) did not run"; return 1; }
  done
  if "$new" compare "$work/$name.old/$state" "$work/$name.new/$state" > "$work/$name.cmp" 2>&1; then
    echo "identical  $name"
  else
    cat "$work/$name.cmp"; echo "DIFFERENT  $name"; status=1
  fi
}
run_pair dense_collide run checkpoint.h5 "$data/dense_collide.prm"
run_pair tubers run checkpoint.h5 "$data/tubers.prm"
run_pair rig_small run checkpoint.h5 "$data/rig_small.prm"
run_pair bond_agglomerate run checkpoint.h5 "$data/bond_agglomerate.prm"
run_pair agglomerate_tiny agglomerate agglomerate.h5 "$data/agglomerate_tiny.prm" --no-plot
run_pair p2_agglomerate run checkpoint.h5 "$data/paper2_tiny_agglomerate.prm"
run_pair p2_separator separator checkpoint.h5 "$data/paper2_tiny_separator.prm" --set "Output/final checkpoint=true" \
  --set "Paper2 separator/agglomerate file=$work/p2_agglomerate.new/checkpoint.h5"
exit $status
