# coupling/: the DEM-FEM exchange layer (coupling/README.md).
#
# The deal.II-free core (the DEM side: surface wall, load mapping in fixed point, the coupling
# observer with its explicit and iterated schemes, parameters, output, plugin loading). It links
# dem/ only; the FEM side (coupling/fem_part.h implemented over fem/) lives in the FEM plugin.
add_library(tuberflow_coupling STATIC
  src/aitken.cc
  src/coupling_checkpoint.cc
  src/coupling_observer.cc
  src/coupling_output.cc
  src/coupling_parameters.cc
  src/face_shape.cc
  src/fem_plugin_loader.cc
  src/fixed_point.cc
  src/load_accumulator.cc
  src/rigid_fit.cc
  src/surface_wall.cc)
target_include_directories(tuberflow_coupling PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(tuberflow_coupling PUBLIC tuberflow_dem ${CMAKE_DL_LIBS} PRIVATE Eigen3::Eigen)
target_compile_options(tuberflow_coupling PRIVATE ${TUBERFLOW_WARNINGS})
# The interface header alone (no dem/, no sources), for the FEM plugin's side of the interface.
add_library(tuberflow_coupling_interface INTERFACE)
target_include_directories(tuberflow_coupling_interface INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)

# --- FEM side of the coupling -------------------------------------------------------------------
# tuberflow_coupling_fem: coupling::FemPart over fem/ (deal.II). It is linked only into the FEM
# plugin (apps/fem_plugin.cc exports tuberflow_create_fem_part) and its tests, never into the DEM
# executable; so position-independent. fem/ does not include coupling/, and the deal.II-free core
# above does not include these sources.
if(TARGET tuberflow_fem)
  add_library(tuberflow_coupling_fem STATIC
    src/fem_dirichlet.cc
    src/fem_part_factory.cc
    src/fem_part_integrated.cc
    src/fem_part_setup.cc
    src/fem_surface_builder.cc)
  target_include_directories(tuberflow_coupling_fem PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                             PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
  target_link_libraries(tuberflow_coupling_fem tuberflow_fem Eigen3::Eigen)
  set_target_properties(tuberflow_coupling_fem PROPERTIES POSITION_INDEPENDENT_CODE ON)
  DEAL_II_SETUP_TARGET(tuberflow_coupling_fem)
  target_compile_options(tuberflow_coupling_fem PRIVATE ${TUBERFLOW_WARNINGS})
endif()
