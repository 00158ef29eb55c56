# DEM tests: unit (laws, geometry, maps) and verification (analytic solutions) as GoogleTest
# executables; mpi and regression tests run the tuberflow executable (see ../apps).
include(GoogleTest)
foreach(suite unit verification)
  add_executable(dem_${suite}_tests test_main.cc)
  target_link_libraries(dem_${suite}_tests PRIVATE tuberflow_dem GTest::gtest)
  target_compile_options(dem_${suite}_tests PRIVATE ${TUBERFLOW_WARNINGS})
endforeach()
target_sources(dem_unit_tests PRIVATE test_units.cc test_observers.cc test_wall_bounds.cc test_bond_reach.cc test_fixed_point_sum.cc test_history_records.cc)
target_sources(dem_verification_tests PRIVATE test_chung_ooi.cc test_rolling.cc test_walls.cc test_rigid_body.cc test_adaptive.cc test_tuber.cc test_clump_drop.cc)
gtest_discover_tests(dem_unit_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)
gtest_discover_tests(dem_verification_tests PROPERTIES LABELS verification DISCOVERY_TIMEOUT 60)

# Parallel bonds: kernel unit tests (BondUnit.*) and solver verification (BondVerification.*).
add_executable(dem_bond_tests test_main.cc test_bonds.cc test_bond_filter.cc)
target_link_libraries(dem_bond_tests PRIVATE tuberflow_dem GTest::gtest)
target_compile_options(dem_bond_tests PRIVATE ${TUBERFLOW_WARNINGS})
gtest_discover_tests(dem_bond_tests TEST_FILTER "BondUnit.*" PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)
gtest_discover_tests(dem_bond_tests TEST_FILTER "BondVerification.*" PROPERTIES LABELS verification DISCOVERY_TIMEOUT 60)

# Halo: a rank talks only to its geometric neighbours (PMPI interception; 8 ranks, oversubscribed).
add_executable(dem_halo_tests test_main.cc test_halo_neighbours.cc)
target_link_libraries(dem_halo_tests PRIVATE tuberflow_dem GTest::gtest)
target_compile_options(dem_halo_tests PRIVATE ${TUBERFLOW_WARNINGS})
add_test(NAME mpi_halo_neighbour_only_np8
         COMMAND ${TUBERFLOW_MPIEXEC} -np 8 $<TARGET_FILE:dem_halo_tests>)
set_tests_properties(mpi_halo_neighbour_only_np8 PROPERTIES LABELS mpi TIMEOUT 300)

# DEM sinks (SolverParameters::sinks): removal at the next rebuild, counts per sink, free-flight
# predictions (verification, 1 rank), and the same tests on 3 ranks, which also compare the final
# states of 1, 2 and 3 ranks bitwise (mpi).
add_executable(dem_sink_tests test_main.cc test_sinks.cc)
target_link_libraries(dem_sink_tests PRIVATE tuberflow_dem GTest::gtest)
target_compile_options(dem_sink_tests PRIVATE ${TUBERFLOW_WARNINGS})
gtest_discover_tests(dem_sink_tests PROPERTIES LABELS verification DISCOVERY_TIMEOUT 60)
add_test(NAME mpi_sinks_ranks_bitwise_np3
         COMMAND ${TUBERFLOW_MPIEXEC} -np 3 $<TARGET_FILE:dem_sink_tests>)
set_tests_properties(mpi_sinks_ranks_bitwise_np3 PROPERTIES LABELS mpi PROCESSORS 2 TIMEOUT 120)
