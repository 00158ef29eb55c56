#!/usr/bin/env bash
# usage: compliant_ranks.sh "MPIEXEC..." TUBERFLOW WORKDIR
# The rig with the compliant belt (tests/data/rig_compliant.prm) at 1, 2 and 3 ranks: bitwise
# the same tubers (final checkpoints), coupling series (timing columns aside) and time series
# (with the rods' sag column); and the rods' load reached the strap: its time-averaged force
# over the last 0.4 s is the settled tubers' weight (momentum balance, 3 %; the rest is the
# tubers' and the strap's own oscillation).
set -euo pipefail
mpi=$1 exe=$2 work=$3
here=$(cd "$(dirname "$0")" && pwd)
fail() { echo "FAIL: $*"; exit 1; }
bash "$here/ranks_bitwise.sh" "$mpi" "$exe" "$here/../data/rig_compliant.prm" "$work"
for n in 2 3; do
  cmp <(cut -d, -f1-15,20- "$work/np1/coupling.csv") <(cut -d, -f1-15,20- "$work/np$n/coupling.csv") ||
    fail "coupling.csv on $n ranks differs from 1 rank"
  cmp "$work/np1/timeseries.csv" "$work/np$n/timeseries.csv" || fail "timeseries.csv on $n ranks differs"
done
python3 - "$work/np1" <<'PY' || fail "the strap does not carry the tubers' weight"
import csv, json, sys
d = sys.argv[1]
s = json.load(open(d + "/summary.json"))
rows = [r for r in csv.DictReader(open(d + "/coupling.csv")) if float(r["time_s"]) > 0.4]
fz = sum(float(r["fem_force_z_N"]) for r in rows) / len(rows)
weight = 9.81 * s["rig"]["initial_mass_kg"]
sag = [float(r["belt_sag_m"]) for r in csv.DictReader(open(d + "/timeseries.csv"))]
print("strap load %.3f N against the tubers' weight %.3f N; sag %.2f mm at t = 0, %.2f mm at the end"
      % (-fz, weight, 1e3 * sag[0], 1e3 * sag[-1]))
sys.exit(0 if abs(-fz / weight - 1) < 0.03 and sag[-1] > sag[0] else 1)
PY
echo PASS
