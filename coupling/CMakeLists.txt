# coupling/: the DEM–FEM contact-force exchange layer (not yet implemented; see the coupling
# issue). The DEM side's entry point already exists: dem::Wall::set_vertices() and
# dem::Wall::reduce_vertex_forces().
add_library(tuberflow_coupling INTERFACE)
target_include_directories(tuberflow_coupling INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)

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
  target_link_libraries(tuberflow_coupling_fem tuberflow_fem)
  set_target_properties(tuberflow_coupling_fem PROPERTIES POSITION_INDEPENDENT_CODE ON)
  DEAL_II_SETUP_TARGET(tuberflow_coupling_fem)
  target_compile_options(tuberflow_coupling_fem PRIVATE ${TUBERFLOW_WARNINGS})
endif()
