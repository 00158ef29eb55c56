#!/usr/bin/env bash
# usage: compliant_ranks.sh "MPIEXEC..." TUBERFLOW WORKDIR
# The rig with the compliant belt (tests/data/rig_compliant.prm) at 1, 2 and 3 ranks: bitwise
# the same tubers (final checkpoints), coupling series (timing columns aside) and time series
# (with the rods' sag column); and the rods' load reached the strap: its time-averaged force
# over the last 0.4 s is the settled tubers' weight (momentum balance, 3 %; the rest is the
# tubers' and the strap's own oscillation). The same strap linearised about its static state
# (Coupled part/Dynamics = linearised, inputs/paper1/belt_strap.prm C5; 1 rank): the sag the
# tubers add (mean over the last 0.4 s minus the sag at t = 0) must match the full model's within
# 5 % (the tension's change the linearisation drops is 0.2 % here; the rest is the two runs'
# different oscillations).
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
sed 's/^\( *set Dynamics *=\).*/\1 linearised/' "$here/../../inputs/paper1/belt_strap.prm" > "$work/strap_linearised.prm"
grep -q "Dynamics = linearised" "$work/strap_linearised.prm" || fail "no Dynamics key in belt_strap.prm"
(cd "$here/../data" && "$exe" run rig_compliant.prm --output "$work/linearised" \
  --set "Coupling/part file=$work/strap_linearised.prm" > "$work/linearised.log" 2>&1) ||
  { cat "$work/linearised.log"; fail "the linearised strap's run"; }
python3 - "$work/linearised" "$work/np1" <<'PY' || fail "the linearised strap's sag differs from the full model's"
import csv, sys
def added_sag(d):
    rows = list(csv.DictReader(open(d + "/timeseries.csv")))
    s = [float(r["belt_sag_m"]) for r in rows if float(r["time_s"]) > 0.4]
    return sum(s) / len(s) - float(rows[0]["belt_sag_m"])
lin, full = added_sag(sys.argv[1]), added_sag(sys.argv[2])
print("sag added by the tubers (last 0.4 s): linearised %.4f mm, nonlinear %.4f mm (%+.2f %%, allowed 5 %%)"
      % (1e3 * lin, 1e3 * full, 100 * (lin / full - 1)))
sys.exit(0 if full > 0 and abs(lin / full - 1) < 0.05 else 1)
PY
echo PASS
