#!/usr/bin/env bash
# usage: bundled_inputs.sh TUBERFLOW AGGLOMERATE.h5
# Every case a user is given in inputs/ reads and validates (`tuberflow run --check`: every key,
# its range, the files it names), so that a renamed key or a tightened range cannot leave a
# bundled input broken unnoticed. Not cases, and not checked here: FEM part files (subsection
# Discretisation; the coupled tests and fem-surface read them), validation catalogues (subsection
# Candidate effects; tests/validation reads their format) and the fragments listed below, which
# other inputs include and which are incomplete alone (checked through those). A Paper 2 case
# names the agglomerate a user generates first (out/paper2/...), directly or through an include;
# every case gets the test's tiny one instead (the check reads its header), so that the result
# does not depend on what the clone's out/ holds.
set -euo pipefail
exe=$1 agglomerate=$2
repo=$(cd "$(dirname "$0")/../.." && pwd)
cd "$repo"
mapfile -t files < <(find inputs -name '*.prm' | sort)
fragments=" inputs/paper1/rig.prm inputs/paper1/compliant_belt.prm inputs/paper2/materials.prm "
checked=0 failed=0
for f in "${files[@]}"; do
  if grep -q "^ *subsection \(Discretisation\|Candidate effects\)" "$f"; then
    continue
  fi
  if [[ "$fragments" == *" $f "* ]]; then
    continue
  fi
  # every case gets it (a Paper 2 case may name the agglomerate through an include; the key
  # exists in every case and is read only by the separator)
  extra=(--set "Paper2 separator/agglomerate file=$agglomerate")
  checked=$((checked + 1))
  if ! out=$("$exe" run --check "$f" "${extra[@]}" 2>&1); then
    echo "FAIL: $f: $out (a fragment that is incomplete alone belongs in this script's list)"
    failed=$((failed + 1))
  fi
done
echo "bundled_inputs: $checked cases checked, $failed invalid"
[ "$checked" -ge 70 ] || { echo "FAIL: expected at least 70 bundled cases, found $checked"; exit 1; }
[ "$failed" -eq 0 ]
