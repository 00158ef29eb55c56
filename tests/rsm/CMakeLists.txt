# Tests of `tuberflow rsm` (apps/rsm): unit tests of the pieces (F distribution, Box-Behnken design,
# quadratic fit and ANOVA, desirability), the command's handling of bad data through its C++ entry
# point, and a regression run on Paper 2's Table 7. Labels: unit;rsm and regression;rsm.
# When the tuberflow executable is a target (TUBERFLOW_EXE = $<TARGET_FILE:tuberflow>), the same
# is also checked through the executable: exit codes, messages, rsm.json values, plots.
include(GoogleTest)
# Every test here also carries the label rsm (gtest_discover_tests cannot pass a list of labels).
set_property(DIRECTORY PROPERTY LABELS rsm)
set(RSM_TEST_WORK ${CMAKE_CURRENT_BINARY_DIR}/work)
file(MAKE_DIRECTORY ${RSM_TEST_WORK})
set(RSM_TABLE7 ${CMAKE_CURRENT_SOURCE_DIR}/../../inputs/paper2/table7.csv)
set(RSM_DATA ${CMAKE_CURRENT_SOURCE_DIR}/data)

add_executable(rsm_unit_tests test_f_distribution.cc test_box_behnken.cc test_quadratic_fit.cc
                              test_desirability.cc)
target_link_libraries(rsm_unit_tests PRIVATE tuberflow_rsm GTest::gtest_main)
target_compile_options(rsm_unit_tests PRIVATE ${TUBERFLOW_WARNINGS})
gtest_discover_tests(rsm_unit_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)

foreach(suite command table7)
  add_executable(rsm_${suite}_tests test_rsm_${suite}.cc mpi_environment.cc)
  target_link_libraries(rsm_${suite}_tests PRIVATE tuberflow_rsm GTest::gtest_main)
  target_compile_options(rsm_${suite}_tests PRIVATE ${TUBERFLOW_WARNINGS})
  target_compile_definitions(rsm_${suite}_tests PRIVATE TUBERFLOW_RSM_TEST_DATA="${RSM_DATA}"
                             TUBERFLOW_RSM_TEST_WORK="${RSM_TEST_WORK}" TUBERFLOW_RSM_TABLE7="${RSM_TABLE7}")
endforeach()
gtest_discover_tests(rsm_command_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)
gtest_discover_tests(rsm_table7_tests PROPERTIES LABELS regression DISCOVERY_TIMEOUT 60)

if(DEFINED TUBERFLOW_EXE)
  # Bad data through the executable: exit code 2, FILE:LINE and the problem in the message, no output.
  function(rsm_bad_input name file expected)
    add_test(NAME rsm_bad_input_${name}
             COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/expect_rsm_input_error.sh ${TUBERFLOW_EXE}
                     ${RSM_TEST_WORK}/exe_bad_${name} "${expected}" --data ${file} ${ARGN})
    set_tests_properties(rsm_bad_input_${name} PROPERTIES LABELS regression)
  endfunction()
  rsm_bad_input(misnamed_column ${RSM_DATA}/misnamed_column.csv "misnamed_column.csv:2: no factor column 'blade_speed_m_s'")
  rsm_bad_input(non_numeric ${RSM_DATA}/non_numeric.csv "non_numeric.csv:7: column 'debris_removal_rate': '9x.1' is not a finite number")
  rsm_bad_input(too_few_runs ${RSM_DATA}/too_few_runs.csv "too_few_runs.csv:11: only 10 runs")
  rsm_bad_input(constant_factor ${RSM_DATA}/constant_factor.csv "constant_factor.csv:1: factor 'chain_speed_m_s' (column 3) is held constant")
  rsm_bad_input(duplicate_header ${RSM_DATA}/duplicate_header.csv "duplicate_header.csv:1: duplicate column name 'tilt_angle_deg'")
  rsm_bad_input(unknown_option ${RSM_TABLE7} "unknown argument '--frobnicate'" --frobnicate)

  # Table 7 through the executable: rsm.json values (json_check.py of tests/apps).
  set(JSON_CHECK ${CMAKE_CURRENT_SOURCE_DIR}/../apps/json_check.py)
  add_test(NAME regression_rsm_table7
           COMMAND bash -c "rm -rf ${RSM_TEST_WORK}/exe_table7 && ${TUBERFLOW_EXE} rsm --data ${RSM_TABLE7} --output ${RSM_TEST_WORK}/exe_table7 --no-plots && python3 ${JSON_CHECK} ${RSM_TEST_WORK}/exe_table7/rsm.json \"runs == 17\" \"abs(fits['debris_removal_rate']['r_squared'] - 0.8858093) < 1e-6\" \"all(0.5 < f['r_squared'] <= 1 and f['predicted_r_squared'] < f['adjusted_r_squared'] < f['r_squared'] for f in fits.values())\" \"30 <= optimum['tilt_angle_deg'] <= 60\" \"0.4 <= optimum['blade_speed_m_s'] <= 0.8\" \"0.151 <= optimum['chain_speed_m_s'] <= 0.453\" \"0.9 < optimum['desirability'] <= 1\" \"fits['debris_removal_rate']['anova']['pure_error']['df'] == 4\"")
  set_tests_properties(regression_rsm_table7 PROPERTIES LABELS regression)

  # The plots, when Debian's python3 with matplotlib is there (otherwise the test is skipped).
  add_test(NAME regression_rsm_table7_plots
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_rsm_plots.sh ${TUBERFLOW_EXE} ${RSM_TABLE7} ${RSM_TEST_WORK}/exe_table7_plots)
  set_tests_properties(regression_rsm_table7_plots PROPERTIES LABELS regression SKIP_RETURN_CODE 77)
endif()
