#!/usr/bin/env bash
# Hidden belt compliance on the full Paper 1 rig (issue 13; inputs/paper1/README.md, "Belt
# compliance as a candidate effect"): synthetic data made with the compliant belt (the strap as
# a coupled FEM part), 4 Table 2 settings x 3 independent tests, then `validate loop` on the
# rigid baseline with belt_compliance (a switch of two keys) beside rolling resistance,
# friction and elongation. A study, not a test: about 30 minutes on 2 cores (a compliant run
# costs about 9x a rigid one).
#   bash inputs/paper1/validation/compliance_study.sh OUT [TUBERFLOW] [REALISATIONS] [MODE] [E]
# MODE switch (default): as above. MODE modulus: the numeric compliance, the strap's Young's
# modulus hidden at E [Pa] (default 5e7, half of C3) in data made with the compliant belt, the
# baseline the compliant belt at 1e8 Pa (compliant_base.prm), candidates belt_stiffness and
# rolling resistance (stiffness_catalogue.prm): the loop should find belt_stiffness and
# calibrate it to E within 20 %. LOOP_OPTIONS (environment) adds options to `validate loop`,
# e.g. LOOP_OPTIONS="--refinement-steps 0 --max-effects 1" (the runs of the README's table).
set -euo pipefail
out=${1:?usage: compliance_study.sh OUT [TUBERFLOW] [REALISATIONS] [switch|modulus]}
exe=${2:-tuberflow}
realisations=${3:-1}
mode=${4:-switch}
hidden_modulus=${5:-5e7}
here=$(cd "$(dirname "$0")" && pwd)
case "$mode" in
  switch) base=$here/base.prm catalogue=$here/catalogue.prm
          hidden=(--hidden "Paper1 rig/compliant belt=true" --hidden "Coupling/enable=true") ;;
  modulus) base=$here/compliant_base.prm catalogue=$here/stiffness_catalogue.prm
           hidden=(--hidden "Coupling/part Young's modulus=$hidden_modulus") ;;
  *) echo "compliance_study.sh: MODE = '$mode' is not one of switch|modulus" >&2; exit 2 ;;
esac
mpi=(mpirun --allow-run-as-root --oversubscribe -np 2)
mkdir -p "$out"
export OMP_NUM_THREADS=1
"${mpi[@]}" "$exe" validate synth "$base" --settings "$here/settings.csv" "${hidden[@]}" \
    --realisation "Paper1 rig/seed=7" --independent-tests "Paper1 rig/seed" \
    --seed 13 --groups 2 --output "$out/measurements.csv"
extra=()
[ "$realisations" -gt 1 ] && extra=(--realisations "$realisations,Paper1 rig/seed")
read -r -a loop_options <<< "${LOOP_OPTIONS:-}"
extra+=("${loop_options[@]}")
"${mpi[@]}" "$exe" validate loop "$base" --data "$out/measurements.csv" \
    --catalogue "$catalogue" --groups 2 --forward-differences "${extra[@]}" \
    --output "$out/report" | tee "$out/loop.txt"
