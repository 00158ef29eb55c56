#!/usr/bin/env bash
# usage: coupled_two_parts.sh "MPIEXEC..." TUBERFLOW REPO WORKDIR
# Several coupled parts in one case (Coupling/parts): tests/data/coupled_two_belts.prm couples two
# pintle-belt segments, a (the demo's belt) and b (the same part moved 0.4 m along x by
# Geometry/Offset; its surface written by `tuberflow fem-surface`), two tubers falling on each.
# The parts share no tuber, so each part's coupling series (coupling_a.csv, coupling_b.csv, but
# for the wall-time columns 16-19) must be byte for byte the series of a run in which only that
# part is coupled and the other belt is a rigid mesh wall (coupled_two_belts_only_a.prm, _b). The two-part
# run is on 2 ranks, the references on 1 and 3. Both parts must have been hit (contacts > 0).
# Bad input: an iterated scheme with two parts, one wall for both parts, and a part key set
# beside Coupling/parts, a missing part file: exit 2, the key named, nothing written. Then the
# two-part run stopped at a checkpoint and continued (restart_coupled.sh).
set -euo pipefail
mpiexec=$1 exe=$2 repo=$3 work=$4
rm -rf "$work" && mkdir -p "$work"
fail() { echo "FAIL: $*"; exit 1; }
sed 's/^\(  set Part  *= pintle belt.*\)$/\1\n  set Offset = 0.4, 0, 0            # [m] part b of coupled_two_belts.prm/' \
  "$repo/inputs/coupling/belt_part.prm" > "$work/belt_b.prm"
grep -q "set Offset = 0.4, 0, 0" "$work/belt_b.prm" || fail "could not place part b"
"$exe" fem-surface "$work/belt_b.prm" --boundary-ids 2 --output "$work/belt_b.stl" > "$work/surface.log" 2>&1 ||
  { cat "$work/surface.log"; fail "fem-surface"; }
case=$repo/tests/data/coupled_two_belts.prm
files=(--set "Walls/belt2/file=$work/belt_b.stl" --set "Coupling/b/part file=$work/belt_b.prm")
run() { # name ranks case-file args...
  local name=$1 np=$2 file=$3
  shift 3
  $mpiexec -np "$np" "$exe" run "$file" --output "$work/$name" "$@" > "$work/$name.log" 2>&1 ||
    { cat "$work/$name.log"; fail "run $name"; }
}
run both 2 "$case" "${files[@]}"
run only_a 1 "${case%.prm}_only_a.prm" --set "Walls/belt2/file=$work/belt_b.stl"
run only_b 3 "${case%.prm}_only_b.prm" "${files[@]}"
for p in a b; do
  hits=$(awk -F, 'NR > 1 && $13 > 0 { n++ } END { print n + 0 }' "$work/both/coupling_$p.csv")
  [ "$hits" -gt 0 ] || fail "no tuber touched part $p"
  cmp <(cut -d, -f1-15,20- "$work/both/coupling_$p.csv") <(cut -d, -f1-15,20- "$work/only_$p/coupling_$p.csv") ||
    fail "coupling_$p.csv of the two-part run differs from the run coupling only $p"
  [ -f "$work/both/fem_$p.pvd" ] || fail "no fem_$p.pvd"
  echo "ok  part $p: coupling_$p.csv as in the run coupling only $p ($hits windows with contacts)"
done
python3 - "$work/both/summary.json" <<'PY'
import json, sys
c = json.load(open(sys.argv[1]))["coupling"]
assert sorted(c) == ["a", "b"], sorted(c)
for p in "ab":
    assert c[p]["coupling_windows"] == 120 and c[p]["coupling_peak_force_N"] > 0, (p, c[p])
print("ok  summary.json coupling/a and coupling/b, 120 windows each")
PY
expect() { bash "$repo/tests/apps/expect_input_error.sh" "$exe" run "$work/bad" "$@" > "$work/bad.log" 2>&1 ||
             { cat "$work/bad.log"; fail "bad input: $1"; }; }
expect "Coupling/scheme = iterated" "$case" "${files[@]}" --set "Coupling/scheme=iterated"
expect "Coupling/b/mesh wall = 'belt' is already coupled" "$case" "${files[@]}" --set "Coupling/b/mesh wall=belt"
expect "Coupling/mesh wall = 'belt'" "$case" "${files[@]}" --set "Coupling/mesh wall=belt"
expect "Coupling/b/part file" "$case" "${files[@]}" --set "Coupling/b/part file=no_such_part.prm"
echo "ok  bad input: iterated with two parts, one wall twice, a part key beside parts, a missing part file"
# Both parts through a checkpoint (restart_coupled.sh: step 1,150, mid-window, both belts loaded).
bash "$repo/tests/apps/restart_coupled.sh" "$mpiexec" "$exe" "$case" "$work/restart" 0.0575 "${files[@]}"
