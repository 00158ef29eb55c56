# Tests of apps/validate (apps/validate/README.md), GoogleTest. Labels: unit (statistics, data format,
# comparison, fits, synthesis, report, driver) and validation (the workflow on synthetic data with
# hidden, absent and out-of-catalogue effects, using the analytic stand-in for the Paper 1 rig).
include(GoogleTest)
# The analytic stand-in of the Paper 1 rig (analytic_model.h): a cheap model with switchable
# effects that only the tests use.
add_library(tuberflow_validate_analytic STATIC analytic_model.cc)
target_include_directories(tuberflow_validate_analytic PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(tuberflow_validate_analytic PUBLIC tuberflow_validate)
target_compile_options(tuberflow_validate_analytic PRIVATE ${TUBERFLOW_WARNINGS})
find_package(GTest REQUIRED)
set(VALIDATION_WORK ${CMAKE_CURRENT_BINARY_DIR}/work)
file(MAKE_DIRECTORY ${VALIDATION_WORK})

function(validation_suite name label)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE tuberflow_validate_analytic GTest::gtest_main)
  target_compile_options(${name} PRIVATE ${TUBERFLOW_WARNINGS})
  target_compile_definitions(${name} PRIVATE
    TUBERFLOW_VALIDATION_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
    TUBERFLOW_VALIDATION_WORK="${VALIDATION_WORK}")
  gtest_discover_tests(${name} PROPERTIES LABELS ${label} DISCOVERY_TIMEOUT 60)
endfunction()

validation_suite(validate_unit_tests unit
  test_statistics.cc test_measurement_csv.cc test_compare.cc test_calibrate.cc test_synthesize.cc
  test_prm_fragment.cc test_driver.cc test_sparse_samples.cc test_verdict.cc test_catalogue_file.cc
  test_realisations.cc test_probe_noise.cc test_failed_candidate.cc
  test_main_mpi.cc)
validation_suite(validate_validation_tests validation test_hidden_effects.cc test_main_mpi.cc)

# The driver with the analytic model, for command-line tests (exit codes, files, MPI groups).
add_executable(validate_analytic validate_analytic_main.cc)
target_link_libraries(validate_analytic PRIVATE tuberflow_validate_analytic)
target_compile_options(validate_analytic PRIVATE ${TUBERFLOW_WARNINGS})

# Command line: bad input exits with 2, names file and line, and writes nothing.
set(VALIDATE_EXE $<TARGET_FILE:validate_analytic>)
set(VALIDATE_DATA ${CMAKE_CURRENT_SOURCE_DIR}/data)
file(WRITE ${VALIDATION_WORK}/negative_uncertainty.csv
     "belt_speed_m_per_min,observable,value,uncertainty,n,kind\n20,relative_throughput,50,1,5,mean\n20,omega,1,,1,sample\n20,omega,2,,1,sample\n60,relative_throughput,70,-2,5,mean\n")
file(WRITE ${VALIDATION_WORK}/small.csv
     "belt_speed_m_per_min,head_angle_deg,base_height_mm,tuber_count,mean_tuber_mass_g,observable,value,uncertainty,n,kind\n20,20,1050,136,147,relative_throughput,65,1.8,5,mean\n")
file(WRITE ${VALIDATION_WORK}/small_days.csv
     "belt_speed_m_per_min,head_angle_deg,base_height_mm,tuber_count,mean_tuber_mass_g,day,observable,value,uncertainty,n,kind\n20,20,1050,136,147,1,relative_throughput,65,1.8,5,mean\n60,20,1050,136,147,2,relative_throughput,85,1.8,5,mean\n")
file(WRITE ${VALIDATION_WORK}/speed_only.csv
     "belt_speed_m_per_min,observable,value,uncertainty,n,kind\n20,relative_throughput,65,1.8,5,mean\n")
function(validate_bad_input name expected)
  add_test(NAME validate_bad_input_${name}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/expect_input_error.sh ${VALIDATE_EXE}
                   ${VALIDATION_WORK}/bad_${name} "${expected}" ${ARGN})
  set_tests_properties(validate_bad_input_${name} PROPERTIES LABELS "unit")
endfunction()
validate_bad_input(negative_uncertainty "negative_uncertainty.csv:5: column 'uncertainty': -2 is negative"
                   compare ${VALIDATE_DATA}/analytic.prm --data ${VALIDATION_WORK}/negative_uncertainty.csv)
validate_bad_input(unknown_effect "no effect 'rolling' in the catalogue"
                   calibrate ${VALIDATE_DATA}/analytic.prm --data ${VALIDATION_WORK}/small.csv --effect rolling)
validate_bad_input(missing_setting_variable "has no variable 'head_angle_deg', which the model needs"
                   compare ${VALIDATE_DATA}/analytic.prm --data ${VALIDATION_WORK}/speed_only.csv --set "Analytic model/seed=2")
validate_bad_input(missing_catalogue "no_such.prm: no such file"
                   diagnose ${VALIDATE_DATA}/analytic.prm --data ${VALIDATION_WORK}/small.csv --catalogue ${VALIDATION_WORK}/no_such.prm)
validate_bad_input(short_candidate "(5 fields) or, for a selection key, NAME,KEY,CHOICE[|CHOICE...] (3 fields); got 4"
                   diagnose ${VALIDATE_DATA}/analytic.prm --data ${VALIDATION_WORK}/small.csv --candidate "a,Analytic model/crowding,0,1")
validate_bad_input(choices_of_numeric_key "key 'Analytic model/crowding': choices are given, but the model's key is not a selection"
                   diagnose ${VALIDATE_DATA}/analytic.prm --data ${VALIDATION_WORK}/small.csv --candidate "a,Analytic model/crowding,0")
validate_bad_input(switch_unknown_choice "Analytic model/tuber shape = 'cube': not an option of this selection key (clump|sphere)"
                   diagnose ${VALIDATE_DATA}/analytic.prm --data ${VALIDATION_WORK}/small.csv --candidate "a,Analytic model/tuber shape,cube")
validate_bad_input(switch_choice_is_baseline "choice 'clump' must be an option other than the baseline's 'clump'"
                   diagnose ${VALIDATE_DATA}/analytic.prm --data ${VALIDATION_WORK}/small.csv --candidate "a,Analytic model/tuber shape,clump")
validate_bad_input(switch_with_bounds "a selection key (options clump|sphere): declare the options to try with 'choices'"
                   diagnose ${VALIDATE_DATA}/analytic.prm --data ${VALIDATION_WORK}/small.csv --candidate "a,Analytic model/tuber shape,0,1,1")
validate_bad_input(set_unknown_option "--set Analytic model/tuber shape = 'cube': not an option of this selection key (clump|sphere)"
                   compare ${VALIDATE_DATA}/analytic.prm --data ${VALIDATION_WORK}/small.csv --set "Analytic model/tuber shape=cube")
validate_bad_input(set_text_on_numeric_key "--set Analytic model/crowding=many: 'many' is not a finite number, and the model's key is not a selection key"
                   compare ${VALIDATE_DATA}/analytic.prm --data ${VALIDATION_WORK}/small.csv --set "Analytic model/crowding=many")
validate_bad_input(candidate_key_unknown "key 'Analytic model/crowd': not a parameter of the analytic model"
                   diagnose ${VALIDATE_DATA}/analytic.prm --data ${VALIDATION_WORK}/small.csv --candidate "a,Analytic model/crowd,0,1,0.1")
validate_bad_input(duplicate_candidate "effect 'mass_spread': the name appears twice"
                   diagnose ${VALIDATE_DATA}/analytic.prm --data ${VALIDATION_WORK}/small.csv --candidate "mass_spread,Analytic model/crowding,0,1,0.1")
validate_bad_input(unknown_override "not a parameter of the analytic model"
                   synth ${VALIDATE_DATA}/analytic.prm --settings ${VALIDATE_DATA}/paper1_settings.csv --hidden "No/such=1")

# A candidate declared on the command line or in a file is found and recovered (no rebuild).
add_test(NAME validate_declared_candidate
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/declared_candidate.sh ${VALIDATE_EXE}
                 ${VALIDATE_DATA} ${VALIDATION_WORK}/declared_candidate)
set_tests_properties(validate_declared_candidate PROPERTIES LABELS "validation")

# Gross errors among the samples: the robust comparison (median, MAD scale) names no physics for
# them and still finds a hidden effect under them.
add_test(NAME validate_robust_samples
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/robust_samples.sh ${VALIDATE_EXE}
                 ${VALIDATE_DATA} ${VALIDATION_WORK}/robust_samples)
set_tests_properties(validate_robust_samples PROPERTIES LABELS "validation")

# A selection key as a candidate (a switch): found alone and beside a numeric effect, and its power.
add_test(NAME validate_switch_candidate
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/switch_candidate.sh ${VALIDATE_EXE}
                 ${VALIDATE_DATA} ${VALIDATION_WORK}/switch_candidate)
set_tests_properties(validate_switch_candidate PROPERTIES LABELS "validation")

# Two hidden effects: both found by re-diagnosing, calibrated jointly, recovered within 20 %.
add_test(NAME validate_two_hidden_effects
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/two_effects.sh ${VALIDATE_EXE}
                 ${VALIDATE_DATA} ${VALIDATION_WORK}/two_effects)
set_tests_properties(validate_two_hidden_effects PROPERTIES LABELS "validation")

# Per-day offsets of the measurement, fitted as one bias per day: not named physics, not hiding it.
add_test(NAME validate_day_offsets
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/day_offsets.sh ${VALIDATE_EXE}
                 ${VALIDATE_DATA} ${VALIDATION_WORK}/day_offsets)
set_tests_properties(validate_day_offsets PROPERTIES LABELS "validation")
validate_bad_input(day_offset_outside_synth "--day-offset and --outliers make synthetic data (synth), not diagnose"
                   diagnose ${VALIDATE_DATA}/analytic.prm --data ${VALIDATION_WORK}/small.csv --day-offset "relative_throughput,0.05")
validate_bad_input(day_offset_format "--day-offset 'relative_throughput': expected OBS,SD"
                   synth ${VALIDATE_DATA}/analytic.prm --settings ${VALIDATE_DATA}/paper1_settings.csv --day-offset relative_throughput)
validate_bad_input(day_offset_without_day "needs a day column 'day' in the settings"
                   synth ${VALIDATE_DATA}/analytic.prm --settings ${VALIDATE_DATA}/paper1_settings.csv --day-offset "relative_throughput,0.05")
validate_bad_input(nuisance_day_absent "no setting of the data is on day 7"
                   loop ${VALIDATE_DATA}/analytic.prm --data ${VALIDATION_WORK}/small_days.csv --nuisance "d7,Nuisance/relative_throughput/scale bias on day 7,-0.2,0.2,0.05")
validate_bad_input(outliers_format "--outliers '0.1': expected FRACTION,FACTOR"
                   synth ${VALIDATE_DATA}/analytic.prm --settings ${VALIDATE_DATA}/paper1_settings.csv --outliers 0.1)

# A measurement bias fitted as a nuisance is not named a physical effect (and does not bias one).
add_test(NAME validate_nuisance_bias
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/nuisance.sh ${VALIDATE_EXE}
                 ${VALIDATE_DATA} ${VALIDATION_WORK}/nuisance)
set_tests_properties(validate_nuisance_bias PROPERTIES LABELS "validation")
validate_bad_input(nuisance_not_a_bias "is not a nuisance key (Nuisance/<observable>/scale bias)"
                   loop ${VALIDATE_DATA}/analytic.prm --data ${VALIDATION_WORK}/small.csv --nuisance "b,Analytic model/crowding,0,1,0.1")
validate_bad_input(nuisance_unknown_observable "the model has no observable 'omega'"
                   loop ${VALIDATE_DATA}/analytic.prm --data ${VALIDATION_WORK}/small.csv --nuisance "b,Nuisance/omega/scale bias,-0.1,0.1,0.05")

validate_bad_input(design_without_grid "validate design needs --grid G.csv"
                   design ${VALIDATE_DATA}/analytic.prm --data ${VALIDATION_WORK}/small.csv)
validate_bad_input(design_one_effect "--effects: name at least two candidates"
                   design ${VALIDATE_DATA}/analytic.prm --data ${VALIDATION_WORK}/small.csv --grid ${VALIDATE_DATA}/design_grid.csv --effects mass_spread)
validate_bad_input(design_unknown_effect "no effect 'rolling' in the catalogue"
                   design ${VALIDATE_DATA}/analytic.prm --data ${VALIDATION_WORK}/small.csv --grid ${VALIDATE_DATA}/design_grid.csv --effects mass_spread,rolling)
validate_bad_input(grid_outside_design "--grid and --effects apply to validate design, not to diagnose"
                   diagnose ${VALIDATE_DATA}/analytic.prm --data ${VALIDATION_WORK}/small.csv --grid ${VALIDATE_DATA}/design_grid.csv)
file(WRITE ${VALIDATION_WORK}/grid_without_mass.csv
     "belt_speed_m_per_min,head_angle_deg,base_height_mm,tuber_count\n20,20,1050,136\n")
validate_bad_input(design_grid_lacks_variable "grid_without_mass.csv: no column 'mean_tuber_mass_g', a setting variable of the data"
                   design ${VALIDATE_DATA}/analytic.prm --data ${VALIDATION_WORK}/small.csv --grid ${VALIDATION_WORK}/grid_without_mass.csv)
validate_bad_input(design_missing_grid_file "no_such_grid.csv"
                   design ${VALIDATE_DATA}/analytic.prm --data ${VALIDATION_WORK}/small.csv --grid ${VALIDATION_WORK}/no_such_grid.csv)

validate_bad_input(realisations_of_a_candidate "'Interactions/potato-steel/rolling friction' is a parameter of candidate 'rolling_resistance'"
                   diagnose ${VALIDATE_DATA}/analytic.prm --data ${VALIDATION_WORK}/small.csv --realisations "2,Interactions/potato-steel/rolling friction")
validate_bad_input(refinement_steps "--refinement-steps -1: must be a whole number >= 0"
                   diagnose ${VALIDATE_DATA}/analytic.prm --data ${VALIDATION_WORK}/small.csv --refinement-steps -1)
validate_bad_input(backtracking_steps "--backtracking-steps 0.5: must be a whole number >= 0"
                   diagnose ${VALIDATE_DATA}/analytic.prm --data ${VALIDATION_WORK}/small.csv --backtracking-steps 0.5)
validate_bad_input(realisations_unknown_key "--realisations 2,Analytic model/sed: key 'Analytic model/sed'"
                   compare ${VALIDATE_DATA}/analytic.prm --data ${VALIDATION_WORK}/small.csv --realisations "2,Analytic model/sed")
validate_bad_input(realisations_in_synth "synth's truth has --independent-tests"
                   synth ${VALIDATE_DATA}/analytic.prm --settings ${VALIDATE_DATA}/paper1_settings.csv --realisations "2,Analytic model/seed")

# The settings spread over MPI sub-communicators give the numbers of one rank (needs the MPI
# launcher of the parent project, TUBERFLOW_MPIEXEC, or finds mpiexec itself).
if(NOT TUBERFLOW_MPIEXEC)
  set(TUBERFLOW_MPIEXEC ${MPIEXEC_EXECUTABLE} --allow-run-as-root --oversubscribe)
endif()
string(REPLACE ";" " " VALIDATE_MPI "${TUBERFLOW_MPIEXEC}")
add_test(NAME validate_mpi_groups_match_one_rank
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/mpi_groups.sh "${VALIDATE_MPI}" ${VALIDATE_EXE}
                 ${VALIDATE_DATA} ${VALIDATION_WORK}/mpi_groups)
set_tests_properties(validate_mpi_groups_match_one_rank PROPERTIES LABELS "validation;mpi" PROCESSORS 2)

# validate design: the proposed settings separate two candidates that the data cannot; the same
# design on 1, 2 (2 groups) and 3 ranks.
add_test(NAME validate_design_separates
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/design.sh "${VALIDATE_MPI}" ${VALIDATE_EXE}
                 ${VALIDATE_DATA} ${VALIDATION_WORK}/design)
set_tests_properties(validate_design_separates PROPERTIES LABELS "validation;mpi" PROCESSORS 2)

# The workflow on the DEM rig itself (the reduced rig of inputs/validation/base.prm): synthetic
# data with a hidden rolling resistance on 4 settings, then `validate loop`; the hidden effect must
# rank first and be recovered (tests/validation/rig_rolling_resistance.sh). About 2-3 minutes on 2
# cores (measured 130 s; about 130 DEM runs of 2-3 s).
if(TARGET tuberflow)
  add_test(NAME validation_rig_rolling_resistance
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/rig_rolling_resistance.sh "${VALIDATE_MPI}"
                   $<TARGET_FILE:tuberflow> ${CMAKE_CURRENT_SOURCE_DIR}/../../inputs/validation
                   ${VALIDATION_WORK}/rig_rolling_resistance)
  set_tests_properties(validation_rig_rolling_resistance PROPERTIES LABELS "validation;mpi"
                       PROCESSORS 2 TIMEOUT 900)
endif()

# Candidates of the rig: it has none built in; a declared one must be a numeric key of the case
# that no setting column sets, with bounds the case accepts.
if(TARGET tuberflow)
  set(RIG_INPUTS ${CMAKE_CURRENT_SOURCE_DIR}/../../inputs/validation)
  function(rig_candidate_bad_input name expected)
    add_test(NAME validate_rig_bad_input_${name}
             COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/expect_input_error.sh $<TARGET_FILE:tuberflow>
                     ${VALIDATION_WORK}/rig_bad_${name} "${expected}" validate diagnose
                     ${RIG_INPUTS}/base.prm --data ${RIG_INPUTS}/measurements.csv ${ARGN})
    set_tests_properties(validate_rig_bad_input_${name} PROPERTIES LABELS "unit")
  endfunction()
  rig_candidate_bad_input(no_candidates "no candidate effects; this model has none built in")
  rig_candidate_bad_input(setting_key "set by the data's setting column belt_speed_m_per_min"
                          --candidate "v,Paper1 rig/belt speed,0.1,1,0.1")
  rig_candidate_bad_input(selection_key "a selection key (options off|table|power): declare the options to try with 'choices'"
                          --candidate "law,Materials/potato/impact law,0,1,0.1")
  rig_candidate_bad_input(selection_choice "Paper1 rig/tuber shape = 'cube': not an option of this selection key (clump|sphere)"
                          --candidate "round,Paper1 rig/tuber shape,cube")
  rig_candidate_bad_input(text_key_choices "choices are given, but the model's key is not a selection"
                          --candidate "long,Paper1 rig/tuber length,long")
  rig_candidate_bad_input(not_a_key "'Paper1 rig/tuber lenght' is not a key of the case"
                          --candidate "l,Paper1 rig/tuber lenght,0.07,0.09,0.006")
  rig_candidate_bad_input(bound_rejected "Interactions/potato-steel/friction = -0.5 is outside the allowed range"
                          --candidate "mu,Interactions/potato-steel/friction,-0.5,0.5,0.2")
endif()

# More of the workflow on the DEM rig (tests/validation/rig_case.sh, apps/validate/README.md
# section 7, "Tests on the DEM rig"), on tests/validation/data/rig_full.prm: data made with
# independent tests (every repetition its own DEM run), then `validate loop` with forward
# differences on 4 settings; about 1.5-2.5 minutes each on 2 free cores.
#  - validation_rig_null: data from the baseline itself -> nothing_missing.
#  - validation_rig_plate_angle: the plate at 30 deg instead of 45 (not in the catalogue) ->
#    no_candidate.
#  - validation_rig_friction_realisations, validation_rig_elongation_realisations: the data of
#    the friction and elongation cases, the model averaged over 2 placement seeds per evaluation
#    (--realisations 2,Paper1 rig/seed, common random numbers): friction 0.2031 +- 0.017 for 0.2,
#    elongation 0.0815 for 0.082 (ranked first by 2.8 in BIC over rolling resistance, which the
#    verdict names as not ruled out). About 2-3.5 minutes each.
#  - validation_rig_friction_detailed: the friction data made by a more detailed model (half the
#    time step) than the one fitted, 2 placement seeds per evaluation: friction still ranks first
#    and fits (chi2/dof 5.67 -> 0.42), and the report gives the model-form error left after the
#    calibration; the recovered 0.243 (21 % off) is printed, not asserted. About 1.5-2.5 minutes.
#  - validation_rig_tuber_shape_realisations: a selection key hidden (the tubers are single
#    spheres, Paper1 rig/tuber shape = sphere), the switch declared with --candidate, 2 placement
#    seeds per evaluation: the switch ranks first (dBIC -83.1, rolling resistance next at -67.9)
#    and fits (chi2/dof 10.2 -> 0.89). About 40 s. With one run per evaluation (tuber_shape, a
#    study) shorter tubers (elongation at its 69 mm bound, dBIC -29.3) mimic the round shape
#    better than the noisy switch (-24.0): no effect found.
#  The single-run cases friction and elongation and the out-of-catalogue belt_slip are studies,
#  not tests (apps/validate/README.md gives their numbers and why): with one model run per
#  setting the model's noise exceeds the measurement's, and the _realisations cases above are
#  their design that passes; a belt slip is mimicked by shorter tubers at these settings, with
#  or without realisations (belt_slip_realisations). Run one by hand:
#    bash tests/validation/rig_case.sh "mpirun --allow-run-as-root" build/apps/tuberflow \
#         tests/validation/data/rig_full.prm /tmp/rig_friction friction \
#         inputs/validation/catalogue.prm
if(TARGET tuberflow)
  foreach(case null plate_angle friction_realisations elongation_realisations friction_detailed
               tuber_shape_realisations)
    add_test(NAME validation_rig_${case}
             COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/rig_case.sh "${VALIDATE_MPI}"
                     $<TARGET_FILE:tuberflow> ${CMAKE_CURRENT_SOURCE_DIR}/data/rig_full.prm
                     ${VALIDATION_WORK}/rig_${case} ${case}
                     ${CMAKE_CURRENT_SOURCE_DIR}/../../inputs/validation/catalogue.prm)
    set_tests_properties(validation_rig_${case} PROPERTIES LABELS "validation;mpi"
                         PROCESSORS 2 TIMEOUT 900)
  endforeach()
endif()

# A validation stopped by SIGTERM during a model run (tests/validation/stopped_model.sh): exit 3,
# no report, no checkpoint or "continue with" for the model run (its output goes with it), no
# scratch directory left.
if(TARGET tuberflow)
  add_test(NAME validate_stopped_by_signal
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/stopped_model.sh $<TARGET_FILE:tuberflow>
                   ${CMAKE_CURRENT_SOURCE_DIR}/../../inputs/validation/base.prm
                   ${CMAKE_CURRENT_SOURCE_DIR}/../../inputs/validation/measurements.csv
                   ${VALIDATION_WORK}/stopped_by_signal)
  set_tests_properties(validate_stopped_by_signal PROPERTIES LABELS "reliability;validation")
endif()

# The Paper 2 separator as the validation model (issue 15; separator_model.h): `validate compare`
# on measurements written from direct `tuberflow separator` runs of the tiny separator finds
# chi^2 = 0 at 1, 2 and 3 ranks (tests/validation/separator_model.sh). About 30 s.
if(TARGET tuberflow)
  set(P2_TINY_AGG ${CMAKE_BINARY_DIR}/tests/apps/work/paper2_tiny_agglomerate/checkpoint.h5)
  set(P2_TINY ${CMAKE_CURRENT_SOURCE_DIR}/../data/paper2_tiny_separator.prm)
  add_test(NAME validate_separator_model_is_the_direct_runs
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/separator_model.sh "${VALIDATE_MPI}"
                   $<TARGET_FILE:tuberflow> ${P2_TINY} ${P2_TINY_AGG} ${VALIDATION_WORK}/separator_model)
  set_tests_properties(validate_separator_model_is_the_direct_runs PROPERTIES
                       LABELS "validation;mpi;paper2" PROCESSORS 2 FIXTURES_REQUIRED paper2_agglomerate)
  # the tiny separator on the tiny agglomerate of the fixture (a case that reads, in a clone
  # without out/paper2/; the bad inputs must be named before any run)
  file(WRITE ${VALIDATION_WORK}/separator_base.prm
       "include ${P2_TINY}\nsubsection Paper2 separator\n  set agglomerate file = ${P2_TINY_AGG}\nend\n")
  file(WRITE ${VALIDATION_WORK}/separator_bad_column.csv
       "head_angle_deg,observable,value,uncertainty,n,kind\n20,debris_removal_rate,90,1,1,mean\n")
  file(WRITE ${VALIDATION_WORK}/separator_data.csv
       "tilt_angle_deg,blade_speed_m_s,chain_speed_m_s,observable,value,uncertainty,n,kind\n45,0.6,0.302,debris_removal_rate,90,1,1,mean\n")
  function(separator_bad_input name expected)
    add_test(NAME validate_separator_bad_input_${name}
             COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/expect_input_error.sh $<TARGET_FILE:tuberflow>
                     ${VALIDATION_WORK}/separator_bad_${name} "${expected}" validate ${ARGN})
    set_tests_properties(validate_separator_bad_input_${name} PROPERTIES LABELS "unit;paper2"
                         FIXTURES_REQUIRED paper2_agglomerate)
  endfunction()
  separator_bad_input(unknown_column "the Paper2 separator model has no setting variable 'head_angle_deg' (known: tilt_angle_deg, blade_speed_m_s, chain_speed_m_s, rack_type)"
                      compare ${VALIDATION_WORK}/separator_base.prm --data ${VALIDATION_WORK}/separator_bad_column.csv)
  separator_bad_input(setting_key "set by the data's setting column tilt_angle_deg"
                      diagnose ${VALIDATION_WORK}/separator_base.prm --data ${VALIDATION_WORK}/separator_data.csv
                      --candidate "tilt,Paper2 separator/tilt angle,30,60,5")
  separator_bad_input(realisation_step "STEP = '0' must be a finite non-zero number"
                      compare ${VALIDATION_WORK}/separator_base.prm --data ${VALIDATION_WORK}/separator_data.csv
                      --realisations "2,Paper2 separator/agglomerate start,0")
  separator_bad_input(no_machine "the validation model is a machine of the case; enable one of Paper1 rig"
                      compare ${CMAKE_CURRENT_SOURCE_DIR}/../data/dense_collide.prm
                      --data ${VALIDATION_WORK}/separator_data.csv)
endif()
