# Tests of the FEM side of the coupling (coupling::FemPart over fem/): labels `coupling` and
# `fem`, multi-rank ones also `mpi`. GoogleTest; the main of tests/fem (deal.II/PETSc/SLEPc).
set(_work ${CMAKE_CURRENT_BINARY_DIR}/work)
file(MAKE_DIRECTORY ${_work})

function(tuberflow_coupling_fem_test source)
  set(name coupling_fem_${source})
  add_executable(${name} ${source}.cc)
  target_link_libraries(${name} tuberflow_coupling_fem tuberflow_fem tuberflow_fem_test_main GTest::gtest)
  DEAL_II_SETUP_TARGET(${name})
  target_compile_options(${name} PRIVATE ${TUBERFLOW_WARNINGS})
  target_compile_definitions(${name} PRIVATE TUBERFLOW_COUPLING_FEM_WORK_DIR="${_work}"
                                             TUBERFLOW_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
endfunction()

foreach(t test_fem_surface test_fem_part test_fem_part_ranks)
  tuberflow_coupling_fem_test(${t})
endforeach()

set(_mpirun ${MPIEXEC_EXECUTABLE} --allow-run-as-root --oversubscribe)
add_test(NAME coupling_fem.surface COMMAND coupling_fem_test_fem_surface)
add_test(NAME coupling_fem.surface_3ranks COMMAND ${_mpirun} -np 3 $<TARGET_FILE:coupling_fem_test_fem_surface>)
add_test(NAME coupling_fem.part COMMAND coupling_fem_test_fem_part)
add_test(NAME coupling_fem.ranks_2 COMMAND ${_mpirun} -np 2 $<TARGET_FILE:coupling_fem_test_fem_part_ranks>)
add_test(NAME coupling_fem.ranks_3 COMMAND ${_mpirun} -np 3 $<TARGET_FILE:coupling_fem_test_fem_part_ranks>)
set_tests_properties(coupling_fem.surface coupling_fem.part PROPERTIES LABELS "coupling;fem" TIMEOUT 300)
set_tests_properties(coupling_fem.surface_3ranks coupling_fem.ranks_2 coupling_fem.ranks_3
                     PROPERTIES LABELS "coupling;fem;mpi" TIMEOUT 300 PROCESSORS 2)
# One thread per rank, as the FEM plugin loader sets for the executable (these link deal.II
# directly; CHOLMOD would run its compiled-in 4 OpenMP threads per rank).
set_tests_properties(coupling_fem.surface coupling_fem.surface_3ranks coupling_fem.part
                     coupling_fem.ranks_2 coupling_fem.ranks_3 PROPERTIES ENVIRONMENT "OMP_THREAD_LIMIT=1")

# Benchmark driver of tests/benchmarks/fem_belt.sh (not a test): per-step cost of a FemPart.
add_executable(tuberflow_fem_part_bench fem_part_bench.cc)
target_link_libraries(tuberflow_fem_part_bench tuberflow_coupling_fem tuberflow_fem)
DEAL_II_SETUP_TARGET(tuberflow_fem_part_bench)
target_compile_options(tuberflow_fem_part_bench PRIVATE ${TUBERFLOW_WARNINGS})

# The plugin entry as the DEM executable uses it: a program without deal.II dlopen()s the plugin.
if(TARGET tuberflow_fem_plugin)
  add_executable(coupling_fem_plugin_entry plugin_entry.cc)
  target_include_directories(coupling_fem_plugin_entry PRIVATE ${CMAKE_SOURCE_DIR}/coupling/include)
  target_link_libraries(coupling_fem_plugin_entry MPI::MPI_CXX ${CMAKE_DL_LIBS})
  target_compile_options(coupling_fem_plugin_entry PRIVATE ${TUBERFLOW_WARNINGS})
  add_dependencies(coupling_fem_plugin_entry tuberflow_fem_plugin)
  # One directory per test: both write plugin_entry.prm, and ctest -j may run them together.
  file(MAKE_DIRECTORY ${_work}/plugin_np1 ${_work}/plugin_np2)
  add_test(NAME coupling_fem.plugin_entry
           COMMAND coupling_fem_plugin_entry $<TARGET_FILE:tuberflow_fem_plugin> ${_work}/plugin_np1)
  add_test(NAME coupling_fem.plugin_entry_2ranks
           COMMAND ${_mpirun} -np 2 $<TARGET_FILE:coupling_fem_plugin_entry>
                   $<TARGET_FILE:tuberflow_fem_plugin> ${_work}/plugin_np2)
  set_tests_properties(coupling_fem.plugin_entry PROPERTIES LABELS "coupling;fem" TIMEOUT 120)
  set_tests_properties(coupling_fem.plugin_entry_2ranks PROPERTIES LABELS "coupling;fem;mpi"
                       TIMEOUT 120 PROCESSORS 2)
endif()
