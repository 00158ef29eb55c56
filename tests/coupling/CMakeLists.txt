# Coupling tests (label `coupling`; the multi-rank ones also `mpi`): the DEM side of the DEM-FEM
# coupling with a test-only FEM part (spring_plate_part.h, plain C++), physics checked against
# formulas and invariants. See coupling/README.md for what each shows.
include(GoogleTest)

# The test-only FEM plugin (for the plugin loader): a module with the C entry point.
add_library(coupling_test_plugin MODULE test_part_plugin.cc)
target_link_libraries(coupling_test_plugin PRIVATE tuberflow_coupling_interface MPI::MPI_CXX)
target_compile_options(coupling_test_plugin PRIVATE ${TUBERFLOW_WARNINGS})

function(tuberflow_coupling_test name)
  add_executable(${name} ../dem/test_main.cc ${ARGN})
  target_link_libraries(${name} PRIVATE tuberflow_coupling GTest::gtest)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/../dem)
  target_compile_options(${name} PRIVATE ${TUBERFLOW_WARNINGS})
endfunction()

tuberflow_coupling_test(coupling_unit_tests test_mapping.cc test_rigid_fit.cc test_setup.cc)
target_compile_definitions(coupling_unit_tests PRIVATE TUBERFLOW_TEST_PLUGIN="$<TARGET_FILE:coupling_test_plugin>")
add_dependencies(coupling_unit_tests coupling_test_plugin)
tuberflow_coupling_test(coupling_physics_tests test_physics.cc)

tuberflow_coupling_test(coupling_mpi_tests test_ranks.cc)

gtest_discover_tests(coupling_unit_tests TEST_PREFIX "coupling." PROPERTIES LABELS coupling DISCOVERY_TIMEOUT 60)
gtest_discover_tests(coupling_physics_tests TEST_PREFIX "coupling." PROPERTIES LABELS coupling DISCOVERY_TIMEOUT 60 TIMEOUT 300)

# Multi-rank: 1, 2, 3 ranks bitwise (one run on 3 ranks compares sub-communicators of 1, 2, 3),
# the momentum balance and the 128-bit MPI sum on 2 and 3 ranks.
add_test(NAME coupling.ranks_1_2_3_bitwise COMMAND ${TUBERFLOW_MPIEXEC} -np 3 $<TARGET_FILE:coupling_mpi_tests>)
foreach(np 2 3)
  add_test(NAME coupling.momentum_${np}ranks
           COMMAND ${TUBERFLOW_MPIEXEC} -np ${np} $<TARGET_FILE:coupling_physics_tests> --gtest_filter=CouplingMomentum.*)
  add_test(NAME coupling.fixed_sum_${np}ranks
           COMMAND ${TUBERFLOW_MPIEXEC} -np ${np} $<TARGET_FILE:coupling_unit_tests> --gtest_filter=FixedPoint.*)
  set_tests_properties(coupling.momentum_${np}ranks coupling.fixed_sum_${np}ranks
                       PROPERTIES LABELS "coupling;mpi" TIMEOUT 300 PROCESSORS 2)
endforeach()
set_tests_properties(coupling.ranks_1_2_3_bitwise PROPERTIES LABELS "coupling;mpi" TIMEOUT 300 PROCESSORS 2)

# The coupling with the real FEM part, loaded from the FEM plugin as a coupled run loads it (the
# test itself stays deal.II-free).
if(TARGET tuberflow_fem_plugin)
  tuberflow_coupling_test(coupling_real_fem_tests test_real_fem.cc)
  target_compile_definitions(coupling_real_fem_tests PRIVATE
    TUBERFLOW_FEM_PLUGIN="$<TARGET_FILE:tuberflow_fem_plugin>"
    TUBERFLOW_COUPLING_WORK_DIR="${CMAKE_CURRENT_BINARY_DIR}")
  add_dependencies(coupling_real_fem_tests tuberflow_fem_plugin)
  gtest_discover_tests(coupling_real_fem_tests TEST_PREFIX "coupling." PROPERTIES LABELS "coupling;fem"
                       DISCOVERY_TIMEOUT 60 TIMEOUT 600)
endif()

# Benchmark driver (not a test): tests/benchmarks/coupling.sh.
add_executable(coupling_benchmark benchmark_coupling.cc)
target_link_libraries(coupling_benchmark PRIVATE tuberflow_coupling)
target_include_directories(coupling_benchmark PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/../dem)
target_compile_options(coupling_benchmark PRIVATE ${TUBERFLOW_WARNINGS})
