# ctest suites, mirroring the libraries. Labels: unit, verification, mpi, regression, fem.
find_package(GTest REQUIRED)
set(TUBERFLOW_EXE $<TARGET_FILE:tuberflow>)
set(TUBERFLOW_MPIEXEC ${MPIEXEC_EXECUTABLE} --allow-run-as-root --oversubscribe)

add_subdirectory(dem)
add_subdirectory(coupling)
add_subdirectory(apps)
add_subdirectory(rsm)
add_subdirectory(validation)
add_subdirectory(paper2_agglomerate)
if(TUBERFLOW_WITH_FEM AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/fem/CMakeLists.txt)
  add_subdirectory(fem)
endif()
