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

tuberflow_coupling_test(coupling_unit_tests test_mapping.cc test_setup.cc)
target_compile_definitions(coupling_unit_tests PRIVATE TUBERFLOW_TEST_PLUGIN="$<TARGET_FILE:coupling_test_plugin>")
add_dependencies(coupling_unit_tests coupling_test_plugin)
tuberflow_coupling_test(coupling_physics_tests test_physics.cc)

gtest_discover_tests(coupling_unit_tests TEST_PREFIX "coupling." PROPERTIES LABELS coupling DISCOVERY_TIMEOUT 60)
gtest_discover_tests(coupling_physics_tests TEST_PREFIX "coupling." PROPERTIES LABELS coupling DISCOVERY_TIMEOUT 60 TIMEOUT 300)
