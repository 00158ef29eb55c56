#!/usr/bin/env bash
# The 23 Table 2 settings with the compliant belt (issue 13), beside the rigid study in study/:
#   bash inputs/paper1/compliant_study.sh OUT [TUBERFLOW] [RANKS]
# writes OUT/cases/<setting>.prm (the setting + compliant_belt.prm, with absolute paths to this
# repository's strap files) and runs them as one `tuberflow sweep` on RANKS ranks (default 2:
# two settings at a time, one rank each) into OUT/sweep (sweep.csv, one directory per setting).
# About 2 minutes per setting on one core (inputs/paper1/README.md, "Compliant belt").
set -euo pipefail
out=${1:?usage: compliant_study.sh OUT [TUBERFLOW] [RANKS]}
exe=${2:-tuberflow}
ranks=${3:-2}
repo=$(cd "$(dirname "$0")/../.." && pwd)
mkdir -p "$out/cases"
for f in "$repo"/inputs/paper1/v*.prm; do
  cat > "$out/cases/$(basename "$f")" <<CASE
include $f
include $repo/inputs/paper1/compliant_belt.prm
subsection Paper1 rig
  set strap surface file = $repo/inputs/paper1/strap_surface.stl
end
subsection Coupling
  set part file = $repo/inputs/paper1/belt_strap.prm
end
CASE
done
mpirun --allow-run-as-root --oversubscribe -np "$ranks" "$exe" sweep "$out"/cases/v*.prm --output "$out/sweep"
