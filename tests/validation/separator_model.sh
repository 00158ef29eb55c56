#!/bin/bash
# The Paper 2 separator as the model of `tuberflow validate` (apps/machines/paper2_separator/
# separator_model.h) against an independent path to the same numbers: measurements written from
# the summary.json of direct `tuberflow separator` runs (1 rank) at three settings (the rack type
# as a setting variable: rack_type 1 = rectangular), then `validate compare` on them at 1 rank,
# 2 ranks in one group (the model's runs on 2 ranks) and 3 ranks in 3 groups. The tiny separator
# is bitwise the same at any rank count (mpi_paper2_separator_sinks_ranks_invariants), so each
# comparison must find exactly the data: chi^2 = 0 on 9 terms. A setting column mapped to the
# wrong key, an observable read from the wrong count or a rank-dependent result gives chi^2 > 0
# (the data's uncertainty is 0.01 points).
#   separator_model.sh "MPIEXEC" TUBERFLOW CASE_PRM AGGLOMERATE_H5 WORK_DIR
set -euo pipefail
mpiexec=$1; exe=$2; case_prm=$3; agglomerate=$4; work=$5
rm -rf "$work"; mkdir -p "$work"
cat > "$work/base.prm" <<PRM
include $case_prm
subsection Paper2 separator
  set agglomerate file    = $agglomerate
  set delete removed soil = true
end
PRM
settings=("45 0.6 0.302 0" "30 0.8 0.151 0" "60 0.4 0.453 1")
racks=(triangular rectangular oblique)
{
  echo "tilt_angle_deg,blade_speed_m_s,chain_speed_m_s,rack_type,observable,value,uncertainty,n,kind"
  k=0
  for s in "${settings[@]}"; do
    read -r tilt blade chain rack <<<"$s"
    "$exe" separator "$work/base.prm" --output "$work/direct_$k" \
        --set "Paper2 separator/tilt angle=$tilt" --set "Paper2 separator/blade speed=$blade" \
        --set "Paper2 separator/chain speed=$chain" \
        --set "Paper2 separator/rack type=${racks[$rack]}" > "$work/direct_$k.log"
    /usr/bin/python3 - "$work/direct_$k/summary.json" "$tilt,$blade,$chain,$rack" <<'PY'
import json, sys
j = json.load(open(sys.argv[1]))
for q in ["debris_removal_rate", "bond_breakage_potato_soil", "bond_breakage_soil_soil"]:
    print("%s,%s,%.17g,0.01,1,mean" % (sys.argv[2], q, j[q]))
PY
    k=$((k + 1))
  done
} > "$work/m.csv"
cat "$work/m.csv"
check() { # NP GROUPS
  $mpiexec -np "$1" "$exe" validate compare "$work/base.prm" --data "$work/m.csv" --groups "$2" \
      --no-plots --output "$work/compare_np$1" > "$work/compare_np$1.log" 2>&1 || {
    cat "$work/compare_np$1.log"; echo "FAILED: compare on $1 ranks exited $?"; exit 1; }
  /usr/bin/python3 - "$work/compare_np$1/report.json" "$1" <<'PY'
import json, sys
c = json.load(open(sys.argv[1]))["stages"][0]["comparison"]
print("np %s: chi2 %r on %d terms, p %.3g" % (sys.argv[2], c["chi2"], c["terms"], c["p_value"]))
if c["terms"] != 9 or c["chi2"] != 0.0:
    for t in c["residuals"]:
        print("  ", t)
    print("FAILED: the model is not the direct runs"); sys.exit(1)
PY
}
check 1 1
check 2 1
check 3 3
echo PASSED
