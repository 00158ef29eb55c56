# coupling/: the DEM–FEM contact-force exchange layer (not yet implemented; see the coupling
# issue). The DEM side's entry point already exists: dem::Wall::set_vertices() and
# dem::Wall::reduce_vertex_forces().
add_library(tuberflow_coupling INTERFACE)
target_include_directories(tuberflow_coupling INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
