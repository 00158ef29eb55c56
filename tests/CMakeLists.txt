# ctest suites, mirroring the libraries. Labels: unit, verification, mpi, regression, fem, fuzz.
find_package(GTest REQUIRED)
set(TUBERFLOW_EXE $<TARGET_FILE:tuberflow>)
set(TUBERFLOW_MPIEXEC ${MPIEXEC_EXECUTABLE} --allow-run-as-root --oversubscribe)

add_subdirectory(dem)
add_subdirectory(coupling)
add_subdirectory(apps)
add_subdirectory(rsm)
add_subdirectory(validation)
add_subdirectory(paper2_agglomerate)
add_subdirectory(benchmarks) # helper executables of the benchmarks (no tests)
# Fuzzing of the readers (.prm, CSV, STL, checkpoint): tests/fuzz/ is its own project, built with
# clang + ASan/UBSan + libFuzzer by run_fuzz.sh, each harness a fixed number of executions.
add_test(NAME fuzz_readers COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/run_fuzz.sh ${CMAKE_CURRENT_BINARY_DIR}/fuzz)
set_tests_properties(fuzz_readers PROPERTIES LABELS fuzz TIMEOUT 1200)
if(TUBERFLOW_WITH_FEM AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/fem/CMakeLists.txt)
  add_subdirectory(fem)
endif()
if(TARGET tuberflow_coupling_fem AND TARGET tuberflow_fem_test_main)
  add_subdirectory(coupling_fem)
endif()
