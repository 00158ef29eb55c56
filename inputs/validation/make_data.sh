#!/bin/bash
# Regenerates inputs/validation/measurements.csv: synthetic measurements of the reduced rig
# (base.prm) at settings.csv, made by the model itself with a hidden effect switched on, an
# independent realisation (another placement seed) and Paper 1-like measurement noise
# (apps/validate/README.md section 6).
#   inputs/validation/make_data.sh [TUBERFLOW_EXECUTABLE]       (about 30 s on 2 cores)
# HIDDEN EFFECT (do not tell the user of the main job): rolling resistance tuber-steel,
# Interactions/potato-steel/rolling friction = 0.07 (the base file has 0).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
exe=${1:-tuberflow}
mpirun=${MPIRUN:-mpirun --allow-run-as-root}
$mpirun -np 2 "$exe" validate synth "$here/base.prm" --settings "$here/settings.csv" \
    --hidden "Interactions/potato-steel/rolling friction=0.07" \
    --realisation "Paper1 rig/seed=7" --seed 2024 --groups 2 --output "$here/measurements.csv"
