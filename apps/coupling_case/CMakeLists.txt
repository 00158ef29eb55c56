# The DEM-FEM coupling as a case component (section `Coupling`, coupling_component.h): the
# deal.II-free coupling core (coupling/) drives a mesh wall from an FEM part loaded from the plugin.
tuberflow_case_component(coupling coupling_component.cc)
target_link_libraries(tuberflow_cases PUBLIC tuberflow_coupling)
