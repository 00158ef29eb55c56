# FEM verification tests (label `fem`; multi-rank ones also `mpi`). Each checks a theory value
# with a stated tolerance; see the comments in the sources and fem/README.md.
find_package(GTest REQUIRED)

add_library(tuberflow_fem_test_main STATIC test_main.cc)
target_link_libraries(tuberflow_fem_test_main GTest::gtest)
DEAL_II_SETUP_TARGET(tuberflow_fem_test_main)

# Executables are named fem_<source> to stay clear of the other suites' target names.
function(tuberflow_fem_test source)
  set(name fem_${source})
  add_executable(${name} ${source}.cc)
  target_link_libraries(${name} tuberflow_fem_app tuberflow_fem tuberflow_fem_test_main GTest::gtest)
  DEAL_II_SETUP_TARGET(${name})
  target_compile_options(${name} PRIVATE ${TUBERFLOW_WARNINGS})
  target_compile_definitions(${name} PRIVATE
    TUBERFLOW_FEM_INPUTS="${CMAKE_CURRENT_SOURCE_DIR}/../../inputs/fem"
    TUBERFLOW_FEM_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
endfunction()

foreach(t test_cantilever_static test_cantilever_dynamics test_surface_interface test_parameters
          test_parallel test_hyperelastic test_linearised test_newton_monitor
          test_cell_kernels test_sparse_cholesky)
  tuberflow_fem_test(${t})
endforeach()
target_link_libraries(fem_test_newton_monitor Eigen3::Eigen)

set(_fem_mpirun ${MPIEXEC_EXECUTABLE} --allow-run-as-root --oversubscribe -np 2)

add_test(NAME fem.cantilever_static COMMAND fem_test_cantilever_static)
add_test(NAME fem.cantilever_dynamics COMMAND fem_test_cantilever_dynamics)
add_test(NAME fem.surface_interface COMMAND fem_test_surface_interface)
add_test(NAME fem.parameters COMMAND fem_test_parameters)
add_test(NAME fem.hyperelastic COMMAND fem_test_hyperelastic)
add_test(NAME fem.linearised COMMAND fem_test_linearised)
add_test(NAME fem.newton_monitor COMMAND fem_test_newton_monitor)
add_test(NAME fem.cell_kernels COMMAND fem_test_cell_kernels)
add_test(NAME fem.sparse_cholesky COMMAND fem_test_sparse_cholesky)
add_test(NAME fem.surface_interface_2ranks COMMAND ${_fem_mpirun} $<TARGET_FILE:fem_test_surface_interface>)
add_test(NAME fem.parallel_1_vs_2_ranks COMMAND ${_fem_mpirun} $<TARGET_FILE:fem_test_parallel>)
add_test(NAME fem.parallel_1_vs_3_ranks
         COMMAND ${MPIEXEC_EXECUTABLE} --allow-run-as-root --oversubscribe -np 3 $<TARGET_FILE:fem_test_parallel>)

set_tests_properties(fem.cantilever_static fem.cantilever_dynamics fem.surface_interface
                     fem.parameters fem.hyperelastic fem.linearised fem.newton_monitor
                     fem.cell_kernels fem.sparse_cholesky PROPERTIES LABELS "fem" TIMEOUT 120)

# Bad value of Material model/Model through the driver: exit code 2, the message names the key
# (with its subsection) and the allowed values, and nothing is written.
set(_fem_bad_dir ${CMAKE_CURRENT_BINARY_DIR}/bad_material_model_output)
add_test(NAME fem.bad_material_model_exits_2
         COMMAND bash -c "rm -rf ${_fem_bad_dir}; out=$($<TARGET_FILE:tuberflow_fem_run> ${CMAKE_CURRENT_SOURCE_DIR}/data/bad_material_model.prm --output ${_fem_bad_dir} 2>&1); rc=$?; echo \"$out\"; test $rc -eq 2 && echo \"$out\" | grep -qF 'Material model/Model' && echo \"$out\" | grep -qF 'neo-hooke' && echo \"$out\" | grep -qF 'linear|neo-Hookean' && test ! -e ${_fem_bad_dir}")
set_tests_properties(fem.bad_material_model_exits_2 PROPERTIES LABELS "fem" TIMEOUT 60)
set_tests_properties(fem.surface_interface_2ranks fem.parallel_1_vs_2_ranks fem.parallel_1_vs_3_ranks
                     PROPERTIES LABELS "fem;mpi" TIMEOUT 120 PROCESSORS 2)

# Driver for the benchmark script (not a test).
add_executable(tuberflow_fem_run fem_run.cc)
target_link_libraries(tuberflow_fem_run tuberflow_fem_app tuberflow_fem)
DEAL_II_SETUP_TARGET(tuberflow_fem_run)
target_compile_options(tuberflow_fem_run PRIVATE ${TUBERFLOW_WARNINGS})

# One thread per rank, as the FEM plugin loader sets for the executable (coupling/
# fem_plugin_loader.h): these tests link deal.II directly, and CHOLMOD would otherwise factorise on
# its compiled-in 4 OpenMP threads per rank (12 threads on 2 cores for the 3-rank test).
set_tests_properties(fem.cantilever_static fem.cantilever_dynamics fem.surface_interface
                     fem.parameters fem.hyperelastic fem.linearised fem.surface_interface_2ranks
                     fem.parallel_1_vs_2_ranks fem.parallel_1_vs_3_ranks
                     PROPERTIES ENVIRONMENT "OMP_THREAD_LIMIT=1")
