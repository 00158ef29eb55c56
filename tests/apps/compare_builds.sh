#!/usr/bin/env bash
# usage: compare_builds.sh OLD_TREE NEW_TREE WORKDIR [NP]
# Runs the regression cases of tests/data with two source trees' builds of tuberflow
# (TREE/build/apps/tuberflow, each on its own TREE/tests/data and inputs/; e.g. before and after a
# change that claims "results bitwise unchanged") on NP ranks (default 2) and requires
# bitwise-identical final states (`tuberflow compare`: positions, velocities, angular velocities
# matched by id). Not a ctest test (it needs a second build); run by hand, e.g.
#   git worktree add --detach /tmp/ref <base>
#   cmake -S /tmp/ref -B /tmp/ref/build -DCMAKE_BUILD_TYPE=Release
#   cmake --build /tmp/ref/build -j2 --target tuberflow
#   tests/apps/compare_builds.sh /tmp/ref . /tmp/cmp
set -euo pipefail
old_tree=$(cd "$1" && pwd) new_tree=$(cd "$2" && pwd) work=$3 np=${4:-2}
mpi="mpirun --allow-run-as-root --oversubscribe -np $np"
rm -rf "$work" && mkdir -p "$work"
status=0
run_pair() { # name, subcommand, state file, case, extra args...
  local name=$1 cmd=$2 state=$3 case=$4
  shift 4
  for b in old new; do
    local tree=$old_tree
    [ $b = new ] && tree=$new_tree
    $mpi "$tree/build/apps/tuberflow" $cmd "$tree/tests/data/$case" --output "$work/$name.$b" "$@" \
      > "$work/$name.$b.log" 2>&1 ||
      { cat "$work/$name.$b.log"; echo "FAIL: $name ($b build) did not run"; return 1; }
  done
  if "$new_tree/build/apps/tuberflow" compare "$work/$name.old/$state" "$work/$name.new/$state" > "$work/$name.cmp" 2>&1; then
    echo "identical  $name"
  else
    cat "$work/$name.cmp"; echo "DIFFERENT  $name"; status=1
  fi
}
run_pair dense_collide run checkpoint.h5 "dense_collide.prm"
run_pair tubers run checkpoint.h5 "tubers.prm"
run_pair rig_small run checkpoint.h5 "rig_small.prm"
run_pair bond_agglomerate run checkpoint.h5 "bond_agglomerate.prm"
run_pair agglomerate_tiny agglomerate agglomerate.h5 "agglomerate_tiny.prm" --no-plot
run_pair p2_agglomerate run checkpoint.h5 "paper2_tiny_agglomerate.prm"
run_pair p2_separator separator checkpoint.h5 "paper2_tiny_separator.prm" --set "Output/final checkpoint=true" \
  --set "Paper2 separator/agglomerate file=$work/p2_agglomerate.new/checkpoint.h5"
exit $status
