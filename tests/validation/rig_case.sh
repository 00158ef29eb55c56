#!/bin/bash
# The validation workflow on the DEM rig itself (the reduced rig of inputs/validation/base.prm):
# synthetic data with (or without) a hidden effect, then `validate loop` on the baseline.
#   rig_case.sh "MPIEXEC" TUBERFLOW BASE_PRM WORK_DIR CASE CATALOGUE
# CATALOGUE: the candidate effects (inputs/validation/catalogue.prm).
# BASE_PRM is tests/validation/data/rig_full.prm: the reduced rig with Table 1's rolling
# resistance (0.055), so that the throughput (7-40 % at these settings) can move both ways.
# CASE (apps/validate/README.md section 7, "Tests on the DEM rig"):
#   elongation   hidden longer tubers, Paper1 rig/tuber length = 0.082 m (base 0.0748 m)
#   friction     hidden lower tuber-steel friction, Interactions/potato-steel/friction = 0.2
#                (base 0.43; a wet, polished belt: well below Table 1's 0.38-0.475. At 0.30 the
#                baseline still passed at these 4 settings: p = 0.034)
#   friction_realisations, elongation_realisations   the same data, the model averaged over 2
#                placement seeds per evaluation (--realisations 2,Paper1 rig/seed): model noise
#                below measurement noise (apps/validate/README.md, "Model noise")
#   friction_detailed   the friction data made by a more detailed model than the one fitted
#                (the truth at half the time step, Simulation/time step = 5e-5 s; the model keeps
#                1e-4 s), the model averaged over 2 placement seeds: the effect must still rank
#                first and fit, and the report must give the model-form error left after the
#                calibration (issue 14, item 6). The recovered value is printed, not asserted:
#                a parameter fitted to another model's data absorbs the difference.
#   null         no hidden effect: the data are the baseline model's own (another realisation)
#   plate_angle  not in the catalogue: the impact plate is mounted at 30 deg instead of the
#                model's 45 deg (Paper1 rig/plate angle = 30; at 55 deg the baseline still
#                passed, p = 0.995: omega is too noisy at 4 settings)
#   plate_angle_declared  the plate_angle data, with the plate angle declared as a candidate
#                (--candidate, no rebuild: apps/validate/README.md, "Adding an effect")
#   belt_slip    not in the catalogue: the belt runs 30 % slower than its nominal 60 m/min
#                (Paper1 rig/belt speed = 0.7 m/s at every setting; at 20 % slip the baseline
#                still passed, p = 0.057)
#   belt_slip_realisations   a slip of 30 % by its own key (Paper1 rig/belt slip = 0.3), the
#                model averaged over 2 placement seeds (a study: shorter tubers still mimic it)
#   tuber_shape  a selection key as the hidden effect: the tubers are single spheres
#                (Paper1 rig/tuber shape = sphere, the model's clumps otherwise), the switch
#                declared with --candidate beside the catalogue; asserts as for a hidden effect,
#                the recovered value being the option (apps/validate/README.md, "Adding an effect")
# The data are made with independent tests (every repetition its own DEM run, placement seeds
# 7, 8, ...: `synth --independent-tests`), the loop with forward differences and without plots.
# Asserts, for a hidden effect: the baseline fails (p < 0.01), the hidden effect ranks first and
# is found, the calibrated chi^2/dof <= 1.5, and the recovered parameter is within 20 % of the
# hidden value and within 2 of its standard errors (as the other hidden-effect tests). For null:
# the verdict is nothing_missing. For plate_angle and belt_slip: the verdict is no_candidate
# (no effect named).
set -euo pipefail
mpiexec=$1; exe=$2; base_prm=$3; work=$4; case=$5; catalogue=$6
effect=""; key=""; hidden=""; extra=(); truth=()
case "$case" in
  elongation) effect=tuber_elongation; key="Paper1 rig/tuber length"; hidden=0.082 ;;
  friction)   effect=tuber_steel_friction; key="Interactions/potato-steel/friction"; hidden=0.2 ;;
  elongation_realisations)
    effect=tuber_elongation; key="Paper1 rig/tuber length"; hidden=0.082
    extra=(--realisations "2,Paper1 rig/seed") ;;
  friction_realisations)
    effect=tuber_steel_friction; key="Interactions/potato-steel/friction"; hidden=0.2
    extra=(--realisations "2,Paper1 rig/seed") ;;
  friction_detailed)
    effect=tuber_steel_friction; key="Interactions/potato-steel/friction"; hidden=0.2
    truth=("Simulation/time step=5e-5")
    extra=(--realisations "2,Paper1 rig/seed") ;;
  null)       ;;
  plate_angle) key="Paper1 rig/plate angle"; hidden=30 ;;
  plate_angle_declared)
    effect=plate_angle; key="Paper1 rig/plate angle"; hidden=30
    extra=(--candidate "plate_angle,Paper1 rig/plate angle,20,60,10") ;;
  belt_slip)  key="Paper1 rig/belt speed"; hidden=0.7 ;;
  belt_slip_realisations)
    key="Paper1 rig/belt slip"; hidden=0.3
    extra=(--realisations "2,Paper1 rig/seed") ;;
  tuber_shape)
    effect=spherical_tubers; key="Paper1 rig/tuber shape"; hidden=sphere
    extra=(--candidate "spherical_tubers,Paper1 rig/tuber shape,sphere") ;;
  tuber_shape_realisations)
    effect=spherical_tubers; key="Paper1 rig/tuber shape"; hidden=sphere
    extra=(--candidate "spherical_tubers,Paper1 rig/tuber shape,sphere"
           --realisations "2,Paper1 rig/seed") ;;
  *) echo "unknown case '$case'"; exit 2 ;;
esac
rm -rf "$work"; mkdir -p "$work"
cat > "$work/settings.csv" <<'CSV'
belt_speed_m_per_min,head_angle_deg,base_height_mm,tuber_count,mean_tuber_mass_g,repetitions
60,17.5,1050,40,140,5
60,19,1050,40,155,5
60,20,1170,40,150,5
60,21,1050,40,135,5
CSV
hide=()
[ -n "$key" ] && hide=(--hidden "$key=$hidden")
for t in "${truth[@]}"; do hide+=(--realisation "$t"); done
$mpiexec -np 2 "$exe" validate synth "$base_prm" --settings "$work/settings.csv" "${hide[@]}" \
    --realisation "Paper1 rig/seed=7" --independent-tests "Paper1 rig/seed" \
    --seed 99 --groups 2 --output "$work/m.csv"
set +e
$mpiexec -np 2 "$exe" validate loop "$base_prm" --data "$work/m.csv" --output "$work/report" \
    --catalogue "$catalogue" "${extra[@]}" --groups 2 --no-plots --forward-differences
code=$?
set -e
echo "loop exit code $code"
/usr/bin/python3 - "$work/report/report.json" "$case" "$effect" "${hidden:-0}" <<'PY'
import json, sys
r = json.load(open(sys.argv[1])); case, effect, hidden = sys.argv[2], sys.argv[3], sys.argv[4]
try:
    hidden, choice = float(hidden), False
except ValueError:  # a switch: the hidden value is an option's name
    choice = True
fail = []
stages = r["stages"]
base = stages[0]["comparison"]
print("baseline chi2/dof %.3g (%d terms) p %.3g" % (base["chi2"] / base["dof"], base["terms"], base["p_value"]))
cands = r["diagnosis"]["candidates"]
for c in cands:
    print("  %d. %s: dBIC %.3g, confirmed chi2/dof %.3g, p %.3g" % (
        c["rank"], c["name"], c["delta_bic"], c["confirmed_chi2_per_dof"], c["confirmed_p_value"]))
print("verdict", r["verdict"], "| model runs", r.get("model_runs"))
if effect:
    if not base["p_value"] < 0.01: fail.append("the baseline does not fail")
    if cands[0]["name"] != effect: fail.append(effect + " does not rank first")
    if r["verdict"] != "effect_found": fail.append("verdict " + r["verdict"])
    final = stages[-1]["comparison"]
    cpd = final["chi2"] / final["dof"]
    print("calibrated chi2/dof %.3g (p %.3g)" % (cpd, final["p_value"]))
    if not cpd <= 1.5: fail.append("calibrated chi2/dof %.3g > 1.5" % cpd)
    p = r["calibration"]["parameters"][0]
    v, se = p["value"], p["standard_error"]
    if choice:
        print("%s: %s (hidden %s)" % (p["key"], p.get("choice", v), hidden))
    else:
        print("%s: %.4g +- %.2g (hidden %g)" % (p["key"], v, se, hidden))
    print("model-form error after calibration:", "; ".join(
        "%s %s %.3g [%.3g, %.3g]" % (e["observable"], e["statistic"], e["delta"], e["lower"], e["upper"])
        for e in final.get("model_form_error", [])))
    if case.endswith("_detailed"):
        # data from a finer model: the parameter absorbs the model-form difference, so its
        # recovery is reported, not asserted; the model-form error must be reported and sound
        print("recovered %.1f %% off the hidden value" % (100 * (v - hidden) / hidden))
        mf = final.get("model_form_error", [])
        stats = {(t["observable"], t["statistic"]) for t in final["residuals"]}
        if {(e["observable"], e["statistic"]) for e in mf} != stats:
            fail.append("no model-form error for every statistic")
        for e in mf:
            if not (0 <= e["lower"] <= e["delta"] <= e["upper"]): fail.append("model-form interval unsound")
    elif choice:
        if p.get("choice") != hidden: fail.append("the choice is %s, not %s" % (p.get("choice", v), hidden))
    else:
        if not abs(v - hidden) <= 0.2 * abs(hidden): fail.append("not within 20 %")
        if not abs(v - hidden) <= 2 * se: fail.append("not within 2 standard errors")
elif case == "null":
    if r["verdict"] != "nothing_missing": fail.append("verdict " + r["verdict"] + ", not nothing_missing")
else:
    if r["verdict"] != "no_candidate": fail.append("verdict " + r["verdict"] + ", not no_candidate")
print("summary:", r.get("summary"))
if fail:
    print("FAILED: " + "; ".join(fail)); sys.exit(1)
print("PASSED")
PY
