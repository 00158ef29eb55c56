# Paper 2 potato-soil agglomerate (`tuberflow agglomerate`, apps/machines/paper2_agglomerate/) on the
# tiny case tests/data/agglomerate_tiny.prm (800 soil spheres, one 0.2 kg potato, 1,216 N; ~10 s
# per run). The generation runs once at 1, 2 and 3 ranks (fixture); the checks read its outputs.
set(EXE $<TARGET_FILE:tuberflow>)
set(DATA ${CMAKE_SOURCE_DIR}/tests/data)
set(WORK ${CMAKE_CURRENT_BINARY_DIR}/work)
set(MPI_CMD "${MPIEXEC_EXECUTABLE} --allow-run-as-root --oversubscribe")
set(JSON ${CMAKE_SOURCE_DIR}/tests/apps/json_check.py)
file(MAKE_DIRECTORY ${WORK})

# 1, 2 and 3 ranks: bitwise-identical final states (the servo plane moves on the exactly summed
# plane force, dem/servo.h, so its motion does not depend on the partition).
add_test(NAME mpi_agglomerate_ranks_bitwise
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/ranks.sh ${MPI_CMD} ${EXE} ${DATA}/agglomerate_tiny.prm ${WORK}/tiny)
set_tests_properties(mpi_agglomerate_ranks_bitwise PROPERTIES LABELS "mpi;regression;paper2" PROCESSORS 2
                     FIXTURES_SETUP agglomerate_tiny)

# Bond counts (formed, intact after bonding, intact and broken after relaxing, per class) are the
# same at 1, 2 and 3 ranks, and formed = intact + broken (no bond lost).
add_test(NAME mpi_agglomerate_bond_counts
         COMMAND python3 ${JSON} ${WORK}/tiny/np3/summary.json
                 "bonds == __import__('json').load(open('${WORK}/tiny/np1/summary.json'))['bonds']"
                 "bonds == __import__('json').load(open('${WORK}/tiny/np2/summary.json'))['bonds']"
                 "all(b['intact'] + b['broken'] == b['formed'] for b in bonds.values())"
                 "all(b['intact_after_bonding'] == b['formed'] for b in bonds.values())"
                 "bonds['soil_soil']['formed'] > 500 and bonds['potato_soil']['formed'] > 50"
                 "soil_particles == 800 and potatoes == 1 and particles_removed == 0")
set_tests_properties(mpi_agglomerate_bond_counts PROPERTIES LABELS "mpi;regression;paper2"
                     FIXTURES_REQUIRED agglomerate_tiny)

# The servo reaches the target load and holds the filtered force within the load tolerance (2 %)
# for the whole hold time; the unfiltered mean over the hold is within 2 % of the target too.
add_test(NAME agglomerate_servo_holds_load
         COMMAND python3 ${JSON} ${WORK}/tiny/np1/summary.json
                 "load['reached']"
                 "load['hold_time_s'] >= 0.02 - 1e-12"
                 "load['hold_max_relative_error'] <= load['tolerance']"
                 "abs(load['hold_mean_force_N'] / load['target_N'] - 1) <= 0.02")
set_tests_properties(agglomerate_servo_holds_load PROPERTIES LABELS "verification;paper2"
                     FIXTURES_REQUIRED agglomerate_tiny)

# Static equilibrium of the bed during the hold (means over the hold): the trough's vertical
# reaction (floor + side-wall friction) equals the plane's load plus the bed's weight,
# R = F_plane + m g, within a quarter of the weight (~2 N of ~1,200 N; the weight is 8.1 N, so
# forgetting it or the wall friction fails the test).
add_test(NAME agglomerate_static_equilibrium
         COMMAND python3 ${JSON} ${WORK}/tiny/np1/summary.json
                 "abs(equilibrium_during_hold['trough_reaction_N'] - equilibrium_during_hold['plane_force_N'] - equilibrium_during_hold['weight_N']) <= 0.25 * equilibrium_during_hold['weight_N']"
                 "abs(equilibrium_during_hold['weight_N'] / (total_mass_kg * 9.81) - 1) < 1e-12")
set_tests_properties(agglomerate_static_equilibrium PROPERTIES LABELS "verification;paper2"
                     FIXTURES_REQUIRED agglomerate_tiny)

# Bad input: exit 2, the message names the key, no output written.
function(agglomerate_bad_input name expected)
  add_test(NAME bad_input_agglomerate_${name}
           COMMAND bash ${CMAKE_SOURCE_DIR}/tests/apps/expect_input_error.sh ${EXE} agglomerate ${WORK}/bad_${name} "${expected}"
                   ${DATA}/agglomerate_tiny.prm ${ARGN} --no-plot)
  set_tests_properties(bad_input_agglomerate_${name} PROPERTIES LABELS "regression;paper2")
endfunction()
agglomerate_bad_input(soil_does_not_fit "Paper2 agglomerate/soil count = 5000 does not fit"
                      --set "Paper2 agglomerate/soil count=5000")
agglomerate_bad_input(mass_range "Paper2 agglomerate/potato mass max = 0.1 must be >= Paper2 agglomerate/potato mass min = 0.2"
                      --set "Paper2 agglomerate/potato mass max=0.1")
agglomerate_bad_input(potato_too_large "Paper2 agglomerate/potato mass max = 1.5: potato 1"
                      --set "Paper2 agglomerate/potato mass min=1.5" --set "Paper2 agglomerate/potato mass max=1.5")
agglomerate_bad_input(unknown_material "Paper2 agglomerate/trough material = 'wood' is not one of Materials/names"
                      --set "Paper2 agglomerate/trough material=wood")
agglomerate_bad_input(servo_gain "Paper2 agglomerate/servo gain=-1"
                      --set "Paper2 agglomerate/servo gain=-1")
agglomerate_bad_input(disabled "none of Paper1 rig/enable, Paper2 agglomerate/enable"
                      --set "Paper2 agglomerate/enable=false")

# The compaction bond rule (soil-soil bond rule = compaction, inputs/paper2/agglomerate.md) on the
# tiny case at 2 ranks, with the stage states. Up to the bonding it is the fixture's run (the rule
# only filters which pairs bond), so: the potato-soil bonds are the contact-reach run's, the
# soil-soil bonds are a non-empty subset of its pairs (chosen among the pressed pairs), and the
# three stage states are written.
add_test(NAME agglomerate_compaction_rule
         COMMAND bash -c "rm -rf ${WORK}/compaction && ${MPI_CMD} -np 2 ${EXE} agglomerate ${DATA}/agglomerate_tiny.prm --output ${WORK}/compaction --no-plot --stage-states --set 'Paper2 agglomerate/soil-soil bond rule=compaction' > ${WORK}/compaction.log 2>&1 && test -s ${WORK}/compaction/settled.h5 && test -s ${WORK}/compaction/compressed.h5 && test -s ${WORK}/compaction/released.h5 && python3 ${JSON} ${WORK}/compaction/summary.json \"stages['soil_soil_bond_rule'] == 'compaction'\" \"0 < bonds['soil_soil']['formed'] <= stages['compacted_soil_soil_pairs']\" \"bonds['soil_soil']['formed'] < __import__('json').load(open('${WORK}/tiny/np1/summary.json'))['bonds']['soil_soil']['formed']\" \"bonds['potato_soil']['formed'] == __import__('json').load(open('${WORK}/tiny/np1/summary.json'))['bonds']['potato_soil']['formed']\" \"stages['bond_time_s'] == __import__('json').load(open('${WORK}/tiny/np1/summary.json'))['stages']['bond_time_s']\"")
set_tests_properties(agglomerate_compaction_rule PROPERTIES LABELS "mpi;regression;paper2" PROCESSORS 2
                     FIXTURES_REQUIRED agglomerate_tiny)
agglomerate_bad_input(compaction_needs_after_release
                      "Paper2 agglomerate/soil-soil bond rule = compaction needs Paper2 agglomerate/bond moment = after release"
                      --set "Paper2 agglomerate/soil-soil bond rule=compaction" --set "Paper2 agglomerate/bond moment=under load")
agglomerate_bad_input(compaction_force_ratio
                      "Paper2 agglomerate/compaction force ratio = 0 is outside the allowed range (0, 1000]"
                      --set "Paper2 agglomerate/soil-soil bond rule=compaction" --set "Paper2 agglomerate/compaction force ratio=0")
agglomerate_bad_input(compaction_needs_hertz "it needs Contact model/normal force = hertz"
                      --set "Paper2 agglomerate/soil-soil bond rule=compaction" --set "Contact model/normal force=linear"
                      --set "Contact model/linear normal stiffness=1e4")

# Restart (issue 17): a run checkpointed on 2 ranks and continued on 3 (tests/apps/restart_machine.sh)
# ends with the uninterrupted run's summary.json (but the rank count, timing and rebuild counts)
# and timeseries.csv byte for byte. Checkpointed at t = 0.58 s, inside the hold (the servo's
# filtered force, the plane's height and speed, the hold's running sums); with the compaction rule
# at t = 0.65 s, during the release (the pressed pairs chosen at the end of the hold, bonded
# after the relaxation); and stopped by SIGUSR1 to one rank while the bed settles.
set(RESTART ${CMAKE_SOURCE_DIR}/tests/apps/restart_machine.sh)
add_test(NAME restart_agglomerate_hold
         COMMAND bash ${RESTART} ${MPI_CMD} ${EXE} agglomerate ${DATA}/agglomerate_tiny.prm ${WORK}/restart_hold 0.58 timeseries.csv --no-plot)
add_test(NAME restart_agglomerate_compaction
         COMMAND bash ${RESTART} ${MPI_CMD} ${EXE} agglomerate ${DATA}/agglomerate_tiny.prm ${WORK}/restart_compaction 0.65 timeseries.csv --no-plot
                 --set "Paper2 agglomerate/soil-soil bond rule=compaction")
add_test(NAME restart_agglomerate_signal
         COMMAND bash ${RESTART} ${MPI_CMD} ${EXE} agglomerate ${DATA}/agglomerate_tiny.prm ${WORK}/restart_signal signal timeseries.csv --no-plot)
set_tests_properties(restart_agglomerate_hold restart_agglomerate_compaction restart_agglomerate_signal
                     PROPERTIES LABELS "mpi;regression;paper2;reliability" PROCESSORS 2)
