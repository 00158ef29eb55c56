#!/usr/bin/env bash
# Hidden belt compliance on the full Paper 1 rig (issue 13; inputs/paper1/README.md, "Belt
# compliance as a candidate effect"): synthetic data made with the compliant belt (the strap as
# a coupled FEM part), 4 Table 2 settings x 3 independent tests, then `validate loop` on the
# rigid baseline with belt_compliance (a switch of two keys) beside rolling resistance,
# friction and elongation. A study, not a test: about 30 minutes on 2 cores (a compliant run
# costs about 9x a rigid one).
#   bash inputs/paper1/validation/compliance_study.sh OUT [TUBERFLOW] [REALISATIONS]
set -euo pipefail
out=${1:?usage: compliance_study.sh OUT [TUBERFLOW] [REALISATIONS]}
exe=${2:-tuberflow}
realisations=${3:-1}
here=$(cd "$(dirname "$0")" && pwd)
mpi=(mpirun --allow-run-as-root --oversubscribe -np 2)
mkdir -p "$out"
export OMP_NUM_THREADS=1
"${mpi[@]}" "$exe" validate synth "$here/base.prm" --settings "$here/settings.csv" \
    --hidden "Paper1 rig/compliant belt=true" --hidden "Coupling/enable=true" \
    --realisation "Paper1 rig/seed=7" --independent-tests "Paper1 rig/seed" \
    --seed 13 --groups 2 --output "$out/measurements.csv"
extra=()
[ "$realisations" -gt 1 ] && extra=(--realisations "$realisations,Paper1 rig/seed")
"${mpi[@]}" "$exe" validate loop "$here/base.prm" --data "$out/measurements.csv" \
    --catalogue "$here/catalogue.prm" --groups 2 --forward-differences "${extra[@]}" \
    --output "$out/report" | tee "$out/loop.txt"
