# dem/: the discrete element library. Plain C++17 + MPI (+ HDF5 for output); no deal.II here, so
# the hot loop compiles in seconds and is optimised on its own terms.
add_library(tuberflow_dem
  src/bodies.cc
  src/bonds.cc
  src/contact_law.cc
  src/impact_law.cc
  src/domain.cc
  src/halo.cc
  src/history.cc
  src/insertion.cc
  src/kinematics.cc
  src/material.cc
  src/neighbor_list.cc
  src/output.cc
  src/particles.cc
  src/restitution.cc
  src/sensors.cc
  src/rigid_body.cc
  src/rod_carriers.cc
  src/solver.cc
  src/tuber.cc
  src/walls.cc
)
target_include_directories(tuberflow_dem PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_include_directories(tuberflow_dem SYSTEM PUBLIC ${HDF5_INCLUDE_DIRS})
target_link_libraries(tuberflow_dem PUBLIC MPI::MPI_CXX ${HDF5_C_LIBRARIES})
target_compile_options(tuberflow_dem PRIVATE ${TUBERFLOW_WARNINGS})
target_compile_features(tuberflow_dem PUBLIC cxx_std_17)
# The pair loop: std::sqrt without errno (its argument is never negative there), so that the
# compiler emits the bare square-root instruction without a branch to the libm error path. The
# values are the same bits (IEEE sqrt is correctly rounded either way).
set_source_files_properties(src/solver.cc PROPERTIES COMPILE_OPTIONS -fno-math-errno)

# Writes src/beta_table_data.h (the exact restitution map's stored table): run it after changing
# the contact ODE or the table's grid (the test Adaptive.StoredBetaTableIsTheIntegratedOne).
add_executable(tuberflow_generate_beta_table tools/generate_beta_table.cc)
target_link_libraries(tuberflow_generate_beta_table PRIVATE tuberflow_dem)
target_compile_options(tuberflow_generate_beta_table PRIVATE ${TUBERFLOW_WARNINGS})
