#!/bin/bash
# A coupled FEM part carried by its wall's prescribed motion (tests/data/coupled_moving_blade.prm)
# at 1, 2 and 3 ranks: the blade follows the rigid motion (coupled_moving_wall.py: theory, from the
# STL), and the coupling series agree bitwise across rank counts (timing columns aside).
# Usage: coupled_moving_wall.sh "MPI_CMD" EXE WORK
set -u
mpi=$1 exe=$2 work=$3
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
fail() { echo "FAIL: $*"; exit 1; }
rm -rf "$work" && mkdir -p "$work"
# The part quasi-statically (the test's copy of the blade part file).
sed 's/^\(  set Scheme  *=\) generalized alpha/\1 static/' "$root/inputs/coupling/blade_part.prm" > "$work/blade_static.prm"
grep -q "set Scheme *= static" "$work/blade_static.prm" || fail "could not make the part static"
for n in 1 2 3; do
  $mpi -np $n "$exe" run "$root/tests/data/coupled_moving_blade.prm" --output "$work/np$n" \
    --set "Coupling/part file=$work/blade_static.prm" > "$work/np$n.log" 2>&1 || { cat "$work/np$n.log"; fail "run on $n ranks"; }
done
python3 "$here/coupled_moving_wall.py" "$work/np1" "$root/inputs/coupling/blade_surface.stl" 0.5 0.02 || fail "the blade does not follow its wall's motion"
for n in 2 3; do
  cmp <(cut -d, -f1-15,20- "$work/np1/coupling.csv") <(cut -d, -f1-15,20- "$work/np$n/coupling.csv") || fail "coupling.csv on $n ranks differs from 1 rank"
done
echo "PASS"
