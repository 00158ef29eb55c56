# Tests of the tuberflow executable: MPI bitwise reproducibility, migration and load balancing,
# checkpoint/restart, bad input, and small regression runs of every app.
set(EXE $<TARGET_FILE:tuberflow>)
set(DATA ${CMAKE_SOURCE_DIR}/tests/data)
set(WORK ${CMAKE_CURRENT_BINARY_DIR}/work)
set(MPI_CMD "${MPIEXEC_EXECUTABLE} --allow-run-as-root --oversubscribe")
file(MAKE_DIRECTORY ${WORK})

# CASE at 1, 2 and 3 ranks: bitwise-identical final states.
function(ranks_bitwise_test name case)
  add_test(NAME ${name} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/ranks_bitwise.sh ${MPI_CMD} ${EXE} ${case} ${WORK}/${name})
  set_tests_properties(${name} PROPERTIES LABELS "mpi;regression" PROCESSORS 2)
endfunction()
# CASE on 2 ranks with a checkpoint at step 1,000 (t = 0.05 s), continued on 3 ranks: bitwise.
function(restart_bitwise_test name case)
  add_test(NAME ${name} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/restart_bitwise.sh ${MPI_CMD} ${EXE} ${case} ${WORK}/${name} 0.05 1000)
  set_tests_properties(${name} PROPERTIES LABELS "mpi;regression" PROCESSORS 2)
endfunction()

# Dense colliding system, periodic in x and y, rotating paddle, EPSD history: 2,000 steps.
ranks_bitwise_test(mpi_bitwise_dense_collide ${DATA}/dense_collide.prm)

# A pile pushed across the ranks: migration and rebalancing; bitwise equal at 1, 2, 3 ranks,
# and particles are conserved (in the box or counted as removed).
add_test(NAME mpi_moving_pile_migration_balance
         COMMAND bash -c "bash ${CMAKE_CURRENT_SOURCE_DIR}/ranks_bitwise.sh '${MPI_CMD}' ${EXE} ${DATA}/moving_pile.prm ${WORK}/pile && python3 ${CMAKE_CURRENT_SOURCE_DIR}/json_check.py ${WORK}/pile/np3/summary.json 'particles + particles_removed == 800' 'rebalances >= 5' 'ranks == 3'")
set_tests_properties(mpi_moving_pile_migration_balance PROPERTIES LABELS "mpi" PROCESSORS 2)

# Rigid clumps (Paper 1 tubers, adaptive contact model): migrate and ghost whole, bitwise at 1/2/3 ranks.
ranks_bitwise_test(mpi_bitwise_tubers ${DATA}/tubers.prm)
# Tubers blown out of a non-periodic side are removed and counted once per tuber.
add_test(NAME regression_tubers_removed_count_once
         COMMAND bash -c "rm -rf ${WORK}/tubers_out && ${MPI_CMD} -np 2 ${EXE} run ${DATA}/tubers.prm --output ${WORK}/tubers_out --set 'Domain/periodic=false, true, false' --set 'Simulation/gravity=60, 0, -9.81' && python3 ${CMAKE_CURRENT_SOURCE_DIR}/json_check.py ${WORK}/tubers_out/summary.json 'particles + particles_removed == 60' 'particles_removed > 0'")
set_tests_properties(regression_tubers_removed_count_once PROPERTIES LABELS "regression" PROCESSORS 2)
restart_bitwise_test(restart_bitwise_tubers ${DATA}/tubers.prm)
restart_bitwise_test(restart_bitwise ${DATA}/dense_collide.prm)

# Bad input: exit 2, the message names the key, no output written.
set(BASE ${DATA}/bad/base.prm)
function(bad_input name expected)
  add_test(NAME bad_input_${name}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/expect_input_error.sh ${EXE} run ${WORK}/bad_${name} "${expected}" ${ARGN})
  set_tests_properties(bad_input_${name} PROPERTIES LABELS "regression")
endfunction()
bad_input(unknown_key "end tme" ${DATA}/bad/unknown_key.prm)
bad_input(unknown_override "no such key" ${BASE} --set "Simulation/end tme=1")
bad_input(negative_modulus "Materials/grain/Young's modulus = -5e6 is outside the allowed range (0, inf)"
          ${BASE} --set "Materials/grain/Young's modulus=-5e6")
bad_input(poisson_ratio "Materials/grain/Poisson ratio = 0.5 is outside the allowed range (-1, 0.5)"
          ${BASE} --set "Materials/grain/Poisson ratio=0.5")
bad_input(restitution_zero "Interactions/grain-grain/restitution = 0 is outside the allowed range (0, 1]"
          ${BASE} --set "Interactions/grain-grain/restitution=0")
bad_input(restitution_above_one "Interactions/grain-steel/restitution = 1.2 is outside the allowed range (0, 1]"
          ${BASE} --set "Interactions/grain-steel/restitution=1.2")
bad_input(negative_friction "Interactions/grain-grain/friction = -0.1 is outside the allowed range [0, inf)"
          ${BASE} --set "Interactions/grain-grain/friction=-0.1")
bad_input(missing_mesh "Walls/floor/file = 'no_such.stl': mesh file not found"
          ${BASE} --set "Walls/floor/type=mesh" --set "Walls/floor/file=no_such.stl")
bad_input(empty_region "the insertion region is empty" ${BASE} --set "Insertion/grains/upper corner=0.0, 0.1, 0.3")
bad_input(overfull_region "holds only" ${BASE} --set "Insertion/grains/count=100000")
bad_input(unknown_material "does not match the given pattern <[Selection grain|steel ]>" ${BASE} --set "Walls/floor/material=wood")
bad_input(missing_case "does not exist" ${DATA}/bad/no_such_case.prm)
# A physical key without a default, left unset (apps/README.md, "No silent defaults").
bad_input(required_key_unset "Simulation/end time is not set; it is required, range (0, inf)"
          ${BASE} --set "Simulation/end time=")
bad_input(impact_table_lengths "impact table heights, Young's moduli and restitutions must be non-empty lists of the same length"
          ${BASE} --set "Materials/grain/impact law=table" --set "Materials/grain/impact table heights=0.02, 0.5" --set "Materials/grain/impact table Young's moduli=2.7e6, 5.7e6" --set "Materials/grain/impact table restitutions=0.6")

# The demo (README main job), shortened: runs on 2 ranks and writes all its outputs.
add_test(NAME regression_demo
         COMMAND bash -c "rm -rf ${WORK}/demo && ${MPI_CMD} -np 2 ${EXE} run ${CMAKE_SOURCE_DIR}/inputs/demo.prm --output ${WORK}/demo --set 'Simulation/end time=0.05' && test -s ${WORK}/demo/particles.xdmf && test -s ${WORK}/demo/timeseries.csv && test -s ${WORK}/demo/snapshots/particles_000001.h5 && python3 ${CMAKE_CURRENT_SOURCE_DIR}/json_check.py ${WORK}/demo/summary.json 'particles + particles_removed == 2000' 'steps == 733' 'kinetic_energy_J > 0'")
set_tests_properties(regression_demo PROPERTIES LABELS "regression" PROCESSORS 2)

# The .prm reader (unit).
include(GoogleTest)
add_executable(prm_reader_tests test_prm_reader.cc)
target_link_libraries(prm_reader_tests PRIVATE tuberflow_cases GTest::gtest_main)
target_compile_options(prm_reader_tests PRIVATE ${TUBERFLOW_WARNINGS})
gtest_discover_tests(prm_reader_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)

# No silent defaults: every `set` line of the bundled cases removed in turn (apps/README.md).
add_executable(no_silent_defaults_tests test_no_silent_defaults.cc)
target_link_libraries(no_silent_defaults_tests PRIVATE tuberflow_cases GTest::gtest_main)
target_compile_definitions(no_silent_defaults_tests PRIVATE TUBERFLOW_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
gtest_discover_tests(no_silent_defaults_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)

# `tuberflow fem` through the executable and its plugin (regression + bad input).
if(TUBERFLOW_WITH_FEM)
  add_test(NAME regression_fem_cantilever
           COMMAND bash -c "rm -rf ${WORK}/fem && ${MPI_CMD} -np 2 ${EXE} fem ${CMAKE_SOURCE_DIR}/inputs/fem/cantilever.prm --output ${WORK}/fem && test -s ${WORK}/fem/solution.pvd && python3 ${CMAKE_CURRENT_SOURCE_DIR}/json_check.py ${WORK}/fem/summary.json 'ranks == 2' 'steps == 150' 'abs(energy_final_J / energy_initial_J - 1) < 1e-6'")
  set_tests_properties(regression_fem_cantilever PROPERTIES LABELS "regression;fem" PROCESSORS 2)
  add_test(NAME bad_input_fem_missing_case
           COMMAND bash -c "${EXE} fem ${DATA}/bad/no_such_case.prm --output ${WORK}/bad_fem; test $? -eq 2 && test ! -e ${WORK}/bad_fem")
  set_tests_properties(bad_input_fem_missing_case PROPERTIES LABELS "regression;fem")
endif()

# Paper 1 rig (reduced: 20 tubers on a 0.7 m belt). At 1, 2 and 3 ranks: bitwise-identical tubers
# and identical sensor records (every angular-velocity sample, in body order); the summary's
# invariants: T_rel (Eq. 2) is the retained mass over the initial mass, the counts add up.
add_test(NAME mpi_bitwise_rig
         COMMAND bash -c "bash ${CMAKE_CURRENT_SOURCE_DIR}/ranks_bitwise.sh '${MPI_CMD}' ${EXE} ${DATA}/rig_small.prm ${WORK}/rig && cmp ${WORK}/rig/np1/omega_samples.csv ${WORK}/rig/np2/omega_samples.csv && cmp ${WORK}/rig/np1/omega_samples.csv ${WORK}/rig/np3/omega_samples.csv && python3 ${CMAKE_CURRENT_SOURCE_DIR}/json_check.py ${WORK}/rig/np3/summary.json @${CMAKE_CURRENT_SOURCE_DIR}/rig_invariants.txt")
set_tests_properties(mpi_bitwise_rig PROPERTIES LABELS "mpi;regression;rig" PROCESSORS 2)
# A horizontal belt cannot lose tubers off its tail: at least 90 % of them end in the box, every
# retained one was spun by the plate first, and the run ends because the belt is empty.
add_test(NAME regression_rig_flat_belt_delivers_everything
         COMMAND bash -c "rm -rf ${WORK}/rig_flat && ${EXE} run ${DATA}/rig_flat.prm --output ${WORK}/rig_flat && python3 ${CMAKE_CURRENT_SOURCE_DIR}/json_check.py ${WORK}/rig_flat/summary.json 'rig[\"belt_empty\"]' 'relative_throughput_count >= 90' 'omega_after_impact[\"count\"] >= rig[\"retained_tubers\"]' 'end_time_s < 8'")
set_tests_properties(regression_rig_flat_belt_delivers_everything PROPERTIES LABELS "regression;rig")
# `tuberflow sweep` on 2 ranks (2 groups): one CSV row per file, in order, equal to the runs' own
# summaries.
add_test(NAME regression_rig_sweep
         COMMAND bash -c "rm -rf ${WORK}/sweep && ${MPI_CMD} -np 2 ${EXE} sweep ${DATA}/rig_small.prm ${DATA}/rig_flat.prm --output ${WORK}/sweep --set 'Simulation/end time=1.5' && python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_sweep.py ${WORK}/sweep rig_small rig_flat")
set_tests_properties(regression_rig_sweep PROPERTIES LABELS "regression;rig" PROCESSORS 2)
bad_input(rig_unknown_material "Paper1 rig/tuber material = 'clay' is not one of Materials/names (potato, steel)"
          ${DATA}/rig_small.prm --set "Paper1 rig/tuber material=clay")
bad_input(rig_head_angle "Paper1 rig/head angle=50: The string <50> does not match the given pattern <[Double 0...45 (inclusive)]>"
          ${DATA}/rig_small.prm --set "Paper1 rig/head angle=50")
bad_input(rig_restart_not_hdf5 "is not an HDF5 file" ${DATA}/rig_small.prm --restart ${DATA}/rig_small.prm)
# A cut or changed checkpoint given to --restart: exit 2 naming the file, nothing written; never a
# crash or a hang (corrupt_checkpoint.sh).
add_test(NAME bad_input_corrupt_checkpoint
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/corrupt_checkpoint.sh ${EXE} ${BASE} ${WORK}/corrupt_checkpoint)
set_tests_properties(bad_input_corrupt_checkpoint PROPERTIES LABELS "regression" TIMEOUT 300)
# The rig continued from a checkpoint (its sensors' events in it) on another rank count: the
# summary (T_rel, omega samples, counts), timeseries.csv and omega_samples.csv of an uninterrupted
# run (restart_machine.sh). The checkpoint at t = 2 s holds retention and impact events.
add_test(NAME restart_rig_summary
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/restart_machine.sh ${MPI_CMD} ${EXE} run ${DATA}/rig_small.prm
                 ${WORK}/restart_rig 2.0 timeseries.csv,omega_samples.csv)
set_tests_properties(restart_rig_summary PROPERTIES LABELS "mpi;regression" PROCESSORS 2)
# The same, stopped by SIGUSR1 to one rank (the interrupted path of the rig: its summary and
# samples written at the stop, the checkpoint with the sensors' events, then continued on 3 ranks).
add_test(NAME restart_rig_signal
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/restart_machine.sh ${MPI_CMD} ${EXE} run ${DATA}/rig_small.prm
                 ${WORK}/restart_rig_signal signal timeseries.csv,omega_samples.csv)
set_tests_properties(restart_rig_signal PROPERTIES LABELS "mpi;regression;reliability" PROCESSORS 2)
bad_input(rig_overfull "layers on the fill region" ${DATA}/rig_small.prm --set "Paper1 rig/tuber count=500")
add_test(NAME bad_input_sweep_needs_rig
         COMMAND bash -c "rm -rf ${WORK}/bad_sweep; ${EXE} sweep ${DATA}/rig_small.prm ${BASE} --output ${WORK}/bad_sweep 2>&1 | grep -F 'sweep runs Paper 1 rig cases' && test \${PIPESTATUS[0]} -eq 2 && test ! -e ${WORK}/bad_sweep")
set_tests_properties(bad_input_sweep_needs_rig PROPERTIES LABELS "regression;rig")

# Parallel bonds (Paper 2 agglomerate, tests/data/bond_agglomerate.prm: 294 soil spheres and a tuber
# clump bonded at t = 0.03 s, then crushed by a press). At 1, 2 and 3 ranks (with migration and
# rebalancing): bitwise-identical states and identical bond counts (formed, intact, broken per
# class) in every summary; bonds of both classes formed, some broken, none lost.
add_test(NAME mpi_bitwise_bonds
         COMMAND bash -c "bash ${CMAKE_CURRENT_SOURCE_DIR}/ranks_bitwise.sh '${MPI_CMD}' ${EXE} ${DATA}/bond_agglomerate.prm ${WORK}/bonds && python3 ${CMAKE_CURRENT_SOURCE_DIR}/json_check.py ${WORK}/bonds/np3/summary.json 'ranks == 3' 'rebalances > 0' 'particles_removed == 0' 'bonds[\"soil_soil\"][\"formed\"] > 500' 'bonds[\"potato_soil\"][\"formed\"] > 0' 'bonds[\"soil_soil\"][\"broken\"] > 0' 'all(b[\"intact\"] + b[\"broken\"] == b[\"formed\"] for b in bonds.values())' 'bonds == __import__(\"json\").load(open(\"${WORK}/bonds/np1/summary.json\"))[\"bonds\"]' 'bonds == __import__(\"json\").load(open(\"${WORK}/bonds/np2/summary.json\"))[\"bonds\"]'")
set_tests_properties(mpi_bitwise_bonds PROPERTIES LABELS "mpi;regression" PROCESSORS 2)
# Checkpoint at step 1,000 (after the bonds formed) on 2 ranks, continued on 3: bitwise-identical
# final state, and the bond counters continue from the checkpoint.
add_test(NAME restart_bitwise_bonds
         COMMAND bash -c "bash ${CMAKE_CURRENT_SOURCE_DIR}/restart_bitwise.sh '${MPI_CMD}' ${EXE} ${DATA}/bond_agglomerate.prm ${WORK}/bonds_restart 0.05 1000 && python3 ${CMAKE_CURRENT_SOURCE_DIR}/json_check.py ${WORK}/bonds_restart/restarted/summary.json 'bonds[\"soil_soil\"][\"formed\"] > 0' 'bonds == __import__(\"json\").load(open(\"${WORK}/bonds_restart/full/summary.json\"))[\"bonds\"]'")
set_tests_properties(restart_bitwise_bonds PROPERTIES LABELS "mpi;regression" PROCESSORS 2)
# The bond state lives with the pair through every neighbour-list rebuild: a different Verlet skin
# (other rebuild times, other list contents) gives the bitwise-same run.
add_test(NAME regression_bonds_skin_independent
         COMMAND bash -c "rm -rf ${WORK}/bonds_skin && ${EXE} run ${DATA}/bond_agglomerate.prm --output ${WORK}/bonds_skin/a > /dev/null && ${EXE} run ${DATA}/bond_agglomerate.prm --output ${WORK}/bonds_skin/b --set 'Neighbour search/skin=0.0013' > /dev/null && ${EXE} compare ${WORK}/bonds_skin/a/checkpoint.h5 ${WORK}/bonds_skin/b/checkpoint.h5")
set_tests_properties(regression_bonds_skin_independent PROPERTIES LABELS "regression")
bad_input(bond_negative_strength "Bonds/soil-soil/normal critical stress = -45000 is outside the allowed range (0, inf)"
          ${DATA}/bond_agglomerate.prm --set "Bonds/soil-soil/normal critical stress=-45000")
bad_input(bond_unknown_material "Bonds/soil materials = 'clay': 'clay' is not one of Materials/names (soil, potato, steel)"
          ${DATA}/bond_agglomerate.prm --set "Bonds/soil materials=clay")

# Paper 2 separator (apps/machines/paper2_separator/, `tuberflow separator`): geometry units and the
# checkpoint import; a tiny agglomerate (fixture) run through a short device at 1, 2 and 3 ranks
# (identical counts, conservation of soil and bonds); bad input.
# The Paper 1 rig's geometry (the belt slip of the validation workflow's worked example).
add_executable(rig_geometry_tests test_rig_belt.cc ${CMAKE_SOURCE_DIR}/tests/dem/test_main.cc)
target_link_libraries(rig_geometry_tests PRIVATE tuberflow_cases GTest::gtest)
target_compile_options(rig_geometry_tests PRIVATE ${TUBERFLOW_WARNINGS})
gtest_discover_tests(rig_geometry_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)

add_executable(paper2_separator_tests test_paper2_separator.cc ${CMAKE_SOURCE_DIR}/tests/dem/test_main.cc)
target_link_libraries(paper2_separator_tests PRIVATE tuberflow_cases GTest::gtest)
target_compile_options(paper2_separator_tests PRIVATE ${TUBERFLOW_WARNINGS})
gtest_discover_tests(paper2_separator_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)
set(P2_AGG ${WORK}/paper2_tiny_agglomerate)
add_test(NAME paper2_tiny_agglomerate
         COMMAND bash -c "rm -rf ${P2_AGG} && ${EXE} run ${DATA}/paper2_tiny_agglomerate.prm --output ${P2_AGG} > /dev/null")
set_tests_properties(paper2_tiny_agglomerate PROPERTIES LABELS "regression" FIXTURES_SETUP paper2_agglomerate)
add_test(NAME mpi_paper2_separator_ranks_invariants
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/paper2_separator_ranks.sh ${MPI_CMD} ${EXE} ${DATA}/paper2_tiny_separator.prm
                 ${P2_AGG}/checkpoint.h5 ${WORK}/paper2_separator ${CMAKE_CURRENT_SOURCE_DIR}/paper2_separator_invariants.txt)
set_tests_properties(mpi_paper2_separator_ranks_invariants PROPERTIES LABELS "mpi;regression" PROCESSORS 2
                     FIXTURES_REQUIRED paper2_agglomerate)
# The same with `delete removed soil = true` (DEM sinks): identical counts at 1, 2 and 3 ranks and
# the same invariants (soil and bonds conserved: the deleted soil counts as removed, its bonds as
# lost with the particles).
add_test(NAME mpi_paper2_separator_sinks_ranks_invariants
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/paper2_separator_ranks.sh ${MPI_CMD} ${EXE} ${DATA}/paper2_tiny_separator_sinks.prm
                 ${P2_AGG}/checkpoint.h5 ${WORK}/paper2_separator_sinks ${CMAKE_CURRENT_SOURCE_DIR}/paper2_separator_invariants.txt)
set_tests_properties(mpi_paper2_separator_sinks_ranks_invariants PROPERTIES LABELS "mpi;regression" PROCESSORS 2
                     FIXTURES_REQUIRED paper2_agglomerate)
# The separator continued from a checkpoint on another rank count (its start counts, removed soil
# and collection time in it): the uninterrupted run's summary and separator_timeseries.csv; with
# sinks from a periodic checkpoint and from a stop by SIGUSR1 (the run stops after a rebuild).
function(separator_restart_test name case mode)
  add_test(NAME ${name}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/restart_machine.sh ${MPI_CMD} ${EXE} separator ${DATA}/${case}.prm
                   ${WORK}/${name} ${mode} separator_timeseries.csv --set "Paper2 separator/agglomerate file=${P2_AGG}/checkpoint.h5")
  set_tests_properties(${name} PROPERTIES LABELS "mpi;regression" PROCESSORS 2 FIXTURES_REQUIRED paper2_agglomerate)
endfunction()
# Every bundled case of inputs/ reads and validates (bundled_inputs.sh: run --check; the Paper 2
# cases with the tiny agglomerate instead of the one a user generates first).
add_test(NAME bundled_inputs_valid
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/bundled_inputs.sh ${EXE} ${P2_AGG}/checkpoint.h5)
set_tests_properties(bundled_inputs_valid PROPERTIES LABELS "apps;regression" FIXTURES_REQUIRED paper2_agglomerate)
separator_restart_test(restart_separator_summary paper2_tiny_separator 0.5)
separator_restart_test(restart_separator_sinks_summary paper2_tiny_separator_sinks 0.5)
separator_restart_test(restart_separator_sinks_signal paper2_tiny_separator_sinks signal)
function(separator_bad_input name expected)
  add_test(NAME bad_input_separator_${name}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/expect_input_error.sh ${EXE} separator ${WORK}/bad_sep_${name}
                   "${expected}" ${DATA}/paper2_tiny_separator.prm --set "Paper2 separator/agglomerate file=${P2_AGG}/checkpoint.h5" ${ARGN})
  set_tests_properties(bad_input_separator_${name} PROPERTIES LABELS "regression" FIXTURES_REQUIRED paper2_agglomerate)
endfunction()
separator_bad_input(tilt "Paper2 separator/tilt angle=80: The string <80> does not match the given pattern <[Double 0...75 (inclusive)]>" --set "Paper2 separator/tilt angle=80")
separator_bad_input(missing_agglomerate "Paper2 separator/agglomerate file = 'no_such.h5': file not found"
                    --set "Paper2 separator/agglomerate file=no_such.h5")
separator_bad_input(bar_pitch "Paper2 separator/bar pitch = 0.008: must exceed the bar diameter"
                    --set "Paper2 separator/bar pitch=0.008")
separator_bad_input(rack "Paper2 separator/rack type=round: The string <round> does not match the given pattern <[Selection triangular|rectangular|oblique ]>" --set "Paper2 separator/rack type=round")
separator_bad_input(outside "lies outside the domain after the shift" --set "Paper2 separator/agglomerate start=3")
separator_bad_input(missing_blade_surface "Paper2 separator/blade surface file = 'no_such.stl': file not found"
                    --set "Paper2 separator/blade surface file=no_such.stl")
# The FEM blade of the full device does not fit the tiny one (its root at 80 mm from the axis).
separator_bad_input(blade_surface_outside_reach "Paper2 separator/blade surface file = "
                    --set "Paper2 separator/blade surface file=${CMAKE_SOURCE_DIR}/inputs/paper2/blade_surface.stl")
# Soil touching a blade at t = 0 taken out (tests/apps/separator_clear_blades.sh): conserved
# against the run that keeps it, the same at 1, 2 and 3 ranks.
add_test(NAME mpi_paper2_separator_clear_blades
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/separator_clear_blades.sh "${MPI_CMD}" ${EXE} ${DATA}/paper2_tiny_separator.prm
                 ${P2_AGG}/checkpoint.h5 ${WORK}/paper2_separator_clear)
set_tests_properties(mpi_paper2_separator_clear_blades PROPERTIES LABELS "mpi;regression" PROCESSORS 2
                     FIXTURES_REQUIRED paper2_agglomerate)

# 8 ranks (oversubscribed on a small machine) against 1: the dense colliding case (periodic
# images, migration, contact-weighted rebalancing) stays bitwise identical with many neighbours.
add_test(NAME mpi_bitwise_dense_collide_np8
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/ranks_bitwise_counts.sh ${MPI_CMD} ${EXE} ${DATA}/dense_collide.prm ${WORK}/dense_collide_np8 "1 8")
set_tests_properties(mpi_bitwise_dense_collide_np8 PROPERTIES LABELS "mpi;regression" PROCESSORS 2)

# The layers' include rules (apps/README.md): the executable includes no deal.II and no fem/
# header but fem/input_error.h; rsm/, validate/ and util/ nothing of the executable; dem/ and fem/
# nothing of the layers above them.
add_test(NAME layering_includes COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_layering.sh ${CMAKE_SOURCE_DIR})
set_tests_properties(layering_includes PROPERTIES LABELS "unit")

# The DEM-FEM coupling through `tuberflow run` (apps/coupling_case/; the scheme's physics tests are in
# tests/coupling): a small coupled case (two tubers on the pintle belt) bitwise at 1, 2 and 3 ranks
# (particle states; the coupling time series, whose loads are exact integer sums and whose FEM
# part is replicated, byte for byte), and its bad input: exit 2, the key named, nothing written.
if(TARGET tuberflow_fem_plugin)
  set(COUPLED ${DATA}/coupled_belt.prm)
  add_test(NAME coupling_run_ranks_bitwise
           COMMAND bash -c "bash ${CMAKE_CURRENT_SOURCE_DIR}/ranks_bitwise.sh '${MPI_CMD}' ${EXE} ${COUPLED} ${WORK}/coupled && for n in 2 3; do cmp <(cut -d, -f1-15,20- ${WORK}/coupled/np1/coupling.csv) <(cut -d, -f1-15,20- ${WORK}/coupled/np$n/coupling.csv) || exit 1; done && python3 ${CMAKE_CURRENT_SOURCE_DIR}/json_check.py ${WORK}/coupled/np3/summary.json 'coupling[\"coupling_windows\"] == 120' 'particles + particles_removed == 2'")
  set_tests_properties(coupling_run_ranks_bitwise PROPERTIES LABELS "coupling;mpi;regression" PROCESSORS 2)
  function(coupling_bad_input name expected)
    add_test(NAME bad_input_coupling_${name}
             COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/expect_input_error.sh ${EXE} run ${WORK}/bad_coupling_${name} "${expected}" ${COUPLED} ${ARGN})
    set_tests_properties(bad_input_coupling_${name} PROPERTIES LABELS "coupling;regression")
  endfunction()
  coupling_bad_input(not_a_mesh "Coupling/mesh wall = 'floor'" --set "Coupling/mesh wall=floor")
  coupling_bad_input(no_such_wall "Coupling/mesh wall = 'roller'" --set "Coupling/mesh wall=roller")
  coupling_bad_input(missing_part "Coupling/part file" --set "Coupling/part file=no_such_part.prm")
  coupling_bad_input(ratio_fraction "Coupling/ratio" --set "Coupling/ratio=2.5")
  # The part's modulus as a case key (issue 13): a number in (0, 1e12] Pa, for a part of one
  # material (belt_part.prm has two: rubber and rod steel).
  coupling_bad_input(part_modulus_negative "Coupling/part Young's modulus = -1 is outside the allowed range (0, 1e12] Pa"
                     --set "Coupling/part Young's modulus=-1")
  coupling_bad_input(part_modulus_text "Coupling/part Young's modulus = 'stiff' is not a finite number"
                     --set "Coupling/part Young's modulus=stiff")
  coupling_bad_input(part_modulus_two_materials "Coupling/part Young's modulus = 1e+08 is invalid: allowed empty for"
                     --set "Coupling/part Young's modulus=1e8")
  coupling_bad_input(ratio_zero "Coupling/ratio" --set "Coupling/ratio=0")
  coupling_bad_input(ratio_missing "Coupling/ratio is required" --set "Coupling/ratio=")
  coupling_bad_input(surface_mismatch "Coupling/mesh wall" --set "Walls/belt/scale=1.01")
  coupling_bad_input(overlap_at_start "overlap the FEM surface at the start"
                     --set "Insertion/tubers/lower corner=0.01, -0.1, -0.04" --set "Insertion/tubers/upper corner=0.19, 0.1, 0.05")
  coupling_bad_input(restart_without_fem_checkpoint "coupled_belt.prm.fem is missing" --restart ${COUPLED})
  # Coupled restarts (tests/apps/restart_coupled.sh): checkpointed on 2 ranks, continued on 3, the
  # same summary, time series, coupling series and FEM records as the uninterrupted run. The
  # tubers touch the belt in windows 56-60 (steps 1,120-1,220): checkpoints at step 1,150 (mid-window,
  # explicit), at 1,160 (a window's first step, iterated) and wherever a signal stops the run.
  set(RESTART_COUPLED ${CMAKE_CURRENT_SOURCE_DIR}/restart_coupled.sh)
  add_test(NAME restart_coupled_mid_window
           COMMAND bash ${RESTART_COUPLED} ${MPI_CMD} ${EXE} ${COUPLED} ${WORK}/restart_coupled 0.0575)
  add_test(NAME restart_coupled_iterated
           COMMAND bash ${RESTART_COUPLED} ${MPI_CMD} ${EXE} ${COUPLED} ${WORK}/restart_coupled_it 0.058
                   --set "Coupling/scheme=iterated")
  add_test(NAME restart_coupled_signal
           COMMAND bash ${RESTART_COUPLED} ${MPI_CMD} ${EXE} ${COUPLED} ${WORK}/restart_coupled_signal signal)
  set_tests_properties(restart_coupled_mid_window restart_coupled_iterated restart_coupled_signal
                       PROPERTIES LABELS "coupling;mpi;regression;reliability" PROCESSORS 2)
  # Several coupled parts (Coupling/parts; tests/apps/coupled_two_parts.sh): two belts, each
  # part's series as in a run coupling it alone; bad input; a checkpoint of both continued.
  add_test(NAME coupling_two_parts
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/coupled_two_parts.sh ${MPI_CMD} ${EXE} ${CMAKE_SOURCE_DIR} ${WORK}/coupled_two_parts)
  set_tests_properties(coupling_two_parts PROPERTIES LABELS "coupling;mpi;regression" PROCESSORS 2)
  # A coupled part carried by its wall's prescribed motion (a blade on its hub; tests/apps/
  # coupled_moving_wall.sh): at the end where the rigid motion puts it (theory, to 1e-6), no
  # deformation, and the coupling series bitwise at 1, 2 and 3 ranks.
  add_test(NAME coupling_moving_wall
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/coupled_moving_wall.sh "${MPI_CMD}" ${EXE} ${WORK}/coupled_moving_wall)
  set_tests_properties(coupling_moving_wall PROPERTIES LABELS "coupling;mpi;regression" PROCESSORS 2)
  coupling_bad_input(overlap_at_start_value "Coupling/overlap at start" --set "Coupling/overlap at start=maybe")
  # The Paper 1 rig's compliant belt (issue 13; inputs/paper1/compliant_belt.prm): the rods ride
  # on a coupled FEM strap. Its sag at t = 0 against beam-string theory (tests/apps/
  # compliant_sag.py: 36 and 72 cells, extrapolated, 1.5 %); 12 tubers settling on it for 0.8 s,
  # bitwise at 1, 2 and 3 ranks (the tubers, the coupling series, the rods' sag series).
  add_test(NAME rig_compliant_belt_sag
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/compliant_sag.sh ${EXE} ${WORK}/compliant_sag)
  set_tests_properties(rig_compliant_belt_sag PROPERTIES LABELS "coupling;rig;verification")
  # The same with the strap's modulus halved by the case key Coupling/part Young's modulus (the
  # validation workflow's numeric compliance parameter): the tension halves with it and the sag
  # nearly doubles (39.7 against 20.5 mm in theory); a key that did not reach the FEM part would
  # leave the sag at 20 mm, 49 % below the theory the test compares with.
  # One OpenMP thread per rank in a coupled run: the plugin loader caps the OpenMP runtime the
  # plugin brings (libgomp, with SuiteSparse) before it is loaded (fem_threads.sh: the limit
  # libgomp read, without settings, with OMP_NUM_THREADS and with the user's OMP_THREAD_LIMIT).
  add_executable(omp_limit_probe omp_limit_probe.cc)
  target_link_libraries(omp_limit_probe PRIVATE tuberflow_coupling)
  target_compile_options(omp_limit_probe PRIVATE ${TUBERFLOW_WARNINGS})
  add_test(NAME coupling_one_thread_per_rank
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/fem_threads.sh $<TARGET_FILE:omp_limit_probe>
                   $<TARGET_FILE:tuberflow_fem_plugin>)
  set_tests_properties(coupling_one_thread_per_rank PROPERTIES LABELS "coupling;regression")
  add_test(NAME rig_compliant_belt_sag_modulus
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/compliant_sag.sh ${EXE} ${WORK}/compliant_sag_modulus 5e7)
  set_tests_properties(rig_compliant_belt_sag_modulus PROPERTIES LABELS "coupling;rig;verification")
  add_test(NAME mpi_bitwise_rig_compliant_belt
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/compliant_ranks.sh "${MPI_CMD}" ${EXE} ${WORK}/rig_compliant)
  set_tests_properties(mpi_bitwise_rig_compliant_belt PROPERTIES LABELS "coupling;mpi;regression;rig" PROCESSORS 2)
  # Coupled part/Dynamics = linearised needs the static state it is linearised about.
  bad_input(rig_compliant_linearised_not_static
            "Coupled part/Dynamics = linearised is invalid: allowed nonlinear unless the part is dynamic with Time/Start from static solution = true"
            ${DATA}/rig_compliant.prm --set "Coupling/part file=${DATA}/bad/strap_linearised_not_static.prm")
  # The re-linearised strap continued from a checkpoint on another rank count (compliant_restart.sh).
  add_test(NAME restart_rig_compliant_belt
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/compliant_restart.sh "${MPI_CMD}" ${EXE} ${WORK}/restart_rig_compliant)
  set_tests_properties(restart_rig_compliant_belt PROPERTIES LABELS "coupling;mpi;regression;rig" PROCESSORS 2)
  # A rod that the strap displaces beyond the offset bound stops the run at once (exit 1, no
  # output), and the message names the key that sets the bound (the strap sags ~20 mm at t = 0).
  add_test(NAME rig_compliant_offset_bound_names_key
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/expect_input_error.sh ${EXE} run ${WORK}/compliant_offset_bound
                   "raise the bound (Paper1 rig/strap offset bound)"
                   ${DATA}/rig_compliant.prm --set "Paper1 rig/strap offset bound=1e-3")
  set_tests_properties(rig_compliant_offset_bound_names_key PROPERTIES LABELS "coupling;rig;apps"
                       ENVIRONMENT "EXPECTED_EXIT=1;OMP_THREAD_LIMIT=1")
  # The same stop inside a `validate` model run, on 2 ranks in 2 groups: the error names the
  # setting and the parameters of the run, and both ranks exit with 1 together (no MPI_Abort).
  # Group 1 has no setting: before, PETSc's initialisation on MPI_COMM_WORLD, which only the
  # rank that ran the compliant strap reached, hung the run here.
  file(WRITE ${WORK}/rig_one_setting.csv
       "belt_speed_m_per_min,head_angle_deg,base_height_mm,tuber_count,mean_tuber_mass_g,observable,value,uncertainty,n,kind\n60,20,1050,126,140.3,relative_throughput,50,3,3,mean\n")
  add_test(NAME validate_model_run_failure_names_the_run
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/expect_input_error.sh ${EXE} validate ${WORK}/validate_failure
                   "the model run at (base_height_mm=1050, belt_speed_m_per_min=60, head_angle_deg=20, mean_tuber_mass_g=140.3, tuber_count=126) with Paper1 rig/strap offset bound=0.001 failed: rod belt 'belt'"
                   compare ${DATA}/rig_compliant.prm --data ${WORK}/rig_one_setting.csv --groups 2
                   --set "Paper1 rig/strap offset bound=1e-3")
  set_tests_properties(validate_model_run_failure_names_the_run PROPERTIES LABELS "coupling;rig;apps;mpi"
                       ENVIRONMENT "EXPECTED_EXIT=1;OMP_THREAD_LIMIT=1;LAUNCHER=${MPI_CMD} -np 2;UNEXPECTED=MPI_ABORT")
  bad_input(rig_compliant_no_surface "Paper1 rig/strap surface file is empty"
            ${DATA}/rig_compliant.prm --set "Paper1 rig/strap surface file=")
  bad_input(rig_compliant_wrong_surface "must start at x = 0"
            ${DATA}/rig_compliant.prm --set "Paper1 rig/strap surface file=${CMAKE_SOURCE_DIR}/inputs/paper2/blade_surface.stl")
  # FEM part placement (Geometry/Rotation axis, Rotation angle, Offset): a rigid map of the mesh.
  add_test(NAME fem_part_rotation
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/fem_rotation.sh ${EXE} ${CMAKE_SOURCE_DIR} ${WORK}/fem_rotation)
  set_tests_properties(fem_part_rotation PROPERTIES LABELS "fem;regression")
endif()

# Nothing lost when a run is stopped (issue 17; tests/apps/stop_signal.sh): SIGTERM to tuberflow
# at 1 rank and SIGTERM or SIGUSR1 to mpirun at 2 ranks -> exit 3 (mpirun's 1 after a SIGTERM), checkpoint, series up to the stop, summary marked
# interrupted, and the printed command continues to the uninterrupted run's final state, series
# and summary; kill -9 -> every series row written is complete; a batch without a material -> exit
# 2 naming the key, nothing written.
set(STOP ${CMAKE_CURRENT_SOURCE_DIR}/stop_signal.sh)
add_test(NAME reliability_sigterm COMMAND bash ${STOP} term ${EXE} ${DATA}/dense_collide.prm ${WORK}/stop_term "${MPI_CMD}" 1)
# SIGTERM at 2 ranks goes to one rank, not through mpirun: Open MPI's forwarding of a SIGTERM races
# with its SIGKILL of the ranks (in CI the ranks were killed 1.3 s after the signal without having
# seen it, twice), which would test mpirun, not the stop. SIGUSR1 goes through mpirun.
add_test(NAME reliability_sigterm_one_rank_np2 COMMAND bash ${STOP} term ${EXE} ${DATA}/dense_collide.prm ${WORK}/stop_term2 "${MPI_CMD}" 2 TERM rank)
add_test(NAME reliability_sigusr1_mpirun_np2 COMMAND bash ${STOP} term ${EXE} ${DATA}/dense_collide.prm ${WORK}/stop_usr1 "${MPI_CMD}" 2 USR1)
add_test(NAME reliability_kill9 COMMAND bash ${STOP} kill ${EXE} ${DATA}/dense_collide.prm ${WORK}/stop_kill "${MPI_CMD}" 1)
set_tests_properties(reliability_sigterm reliability_kill9 PROPERTIES LABELS "reliability;apps")
set_tests_properties(reliability_sigterm_one_rank_np2 reliability_sigusr1_mpirun_np2 PROPERTIES LABELS "reliability;apps;mpi" PROCESSORS 2)
# One rank of a 2-rank run killed by SIGKILL: the job ends within 30 s, the newest complete
# checkpoint continues on 3 ranks to the uninterrupted run's final state (bitwise) and time series.
add_test(NAME reliability_kill9_one_rank_np2
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/kill_rank.sh ${MPI_CMD} ${EXE} ${BASE} ${WORK}/kill_rank)
set_tests_properties(reliability_kill9_one_rank_np2 PROPERTIES LABELS "reliability;apps;mpi" PROCESSORS 2)
# The disk fills during output (a 400 kB tmpfs): exit 1 naming the file and the reason, no hang
# at 2 ranks, every earlier output complete (full_disk.sh).
add_test(NAME reliability_full_disk COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/full_disk.sh ${EXE} ${BASE} ${WORK}/full_disk)
add_test(NAME reliability_full_disk_np2 COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/full_disk.sh ${EXE} ${BASE} ${WORK}/full_disk2 ${MPI_CMD})
set_tests_properties(reliability_full_disk PROPERTIES LABELS "reliability;apps")
set_tests_properties(reliability_full_disk_np2 PROPERTIES LABELS "reliability;apps;mpi" PROCESSORS 2)
add_test(NAME reliability_insertion_material_required
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/expect_input_error.sh ${EXE} run ${WORK}/bad_no_material
                 "Insertion/grains/material is not set; it is required" ${BASE} --set "Insertion/grains/material=")
add_test(NAME reliability_wall_material_required
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/expect_input_error.sh ${EXE} run ${WORK}/bad_no_wall_material
                 "Walls/floor/material is not set; it is required" ${BASE} --set "Walls/floor/material=")
set_tests_properties(reliability_insertion_material_required reliability_wall_material_required PROPERTIES LABELS "reliability;apps")
