# tuberflow_fem: deal.II elastodynamics of deformable machine parts (rubber blades, pintle belts).
add_library(tuberflow_fem STATIC
  src/boundary_conditions.cc
  src/cell_kernels.cc
  src/elastic_solver.cc
  src/elastic_solver_newton.cc
  src/fem_case.cc
  src/frequency_estimate.cc
  src/linear_solver.cc
  src/material.cc
  src/modal_model.cc
  src/neo_hookean.cc
  src/newton_solver.cc
  src/output_writer.cc
  src/part_geometry.cc
  src/part_solver.cc
  src/point_loads.cc
  src/point_locator.cc
  src/replicated_solver.cc
  src/sparse_cholesky.cc
  src/surface_mesh.cc
  src/time_integrator.cc
)
target_include_directories(tuberflow_fem PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
DEAL_II_SETUP_TARGET(tuberflow_fem)
target_compile_options(tuberflow_fem PRIVATE ${TUBERFLOW_WARNINGS})
