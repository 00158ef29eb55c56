#!/usr/bin/env bash
# usage: compliant_restart.sh "MPIEXEC..." TUBERFLOW WORKDIR
# The rig with the compliant belt (tests/data/rig_compliant.prm) continued from a checkpoint on
# another rank count ends exactly as the uninterrupted run (restart_machine.sh), with its strap
# linearised and re-linearised often (inputs/paper1/belt_strap.prm with Coupled part/Dynamics =
# linearised, Relinearisation distance = 0.2 mm): the checkpoint must carry the expansion point
# and its count.
set -euo pipefail
mpi=$1 exe=$2 work=$3
here=$(cd "$(dirname "$0")" && pwd)
fail() { echo "FAIL: $*"; exit 1; }
mkdir -p "$work"
part=$work/../compliant_restart_strap.prm
sed 's/^\( *set Dynamics *=\).*/\1 linearised/; s/^\( *set Relinearisation distance *=\).*/\1 0.0002/' \
  "$here/../../inputs/paper1/belt_strap.prm" > "$part"
grep -q "Relinearisation distance = 0.0002" "$part" && grep -q "Dynamics = linearised" "$part" ||
  fail "no Dynamics or Relinearisation distance key in belt_strap.prm"
bash "$here/restart_machine.sh" "$mpi" "$exe" run "$here/../data/rig_compliant.prm" "$work" 0.4 timeseries.csv \
  --set "Coupling/part file=$part"
python3 - "$work" <<'PY' || fail "the strap was not re-linearised before and after the checkpoint"
import json, sys
w = sys.argv[1]
n = json.load(open(w + "/full/summary.json"))["coupling"]["fem_relinearisations"]
print("re-linearisations over the run: %d" % n)
sys.exit(0 if n >= 2 else 1)
PY
echo PASS
