# coupling/: the DEM-FEM exchange layer (coupling/README.md).
#
# The deal.II-free core (the DEM side: surface wall, load mapping in fixed point, the coupling
# observer with its explicit and iterated schemes, parameters, output, plugin loading). It links
# dem/ only; the FEM side (coupling/fem_part.h implemented over fem/) lives in the FEM plugin.
add_library(tuberflow_coupling STATIC
  src/aitken.cc
  src/coupling_observer.cc
  src/coupling_output.cc
  src/coupling_parameters.cc
  src/face_shape.cc
  src/fem_plugin_loader.cc
  src/fixed_point.cc
  src/load_accumulator.cc
  src/surface_wall.cc)
target_include_directories(tuberflow_coupling PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(tuberflow_coupling PUBLIC tuberflow_dem ${CMAKE_DL_LIBS})
target_compile_options(tuberflow_coupling PRIVATE ${TUBERFLOW_WARNINGS})
# The interface header alone (no dem/, no sources), for the FEM plugin's side of the interface.
add_library(tuberflow_coupling_interface INTERFACE)
target_include_directories(tuberflow_coupling_interface INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
