# apps/: the `tuberflow` executable. It does not link deal.II: DEM cases are read with a reader of
# deal.II's .prm format (util/prm_reader.h explains why), and the FEM subcommand is a plugin module
# loaded only when it is used. Layout (apps/README.md):
#   util/      what every part shares (.prm reader, JSON, CSV, Nelder-Mead, InputError, ...)
#   case/      the sections of a DEM case, the case components, the one case runner
#   machines/  one folder per machine (case component), registered below
#   coupling_case/  the DEM-FEM coupling's case component (section `Coupling`)
#   commands/  one file per subcommand; main.cc dispatches
#   rsm/, validate/  the response-surface and validation libraries
#   fem/       the FEM subcommand (deal.II), built into the plugin fem_plugin.cc
add_subdirectory(util)
add_subdirectory(rsm)
add_subdirectory(validate)

add_library(tuberflow_cases STATIC
  case/bond_spec.cc
  case/case_model.cc
  case/case_names.cc
  case/case_run.cc
  case/case_setup.cc
  case/domain_spec.cc
  case/generic_case.cc
  case/insertion_spec.cc
  case/interaction_spec.cc
  case/material_spec.cc
  case/motion_spec.cc
  case/output_spec.cc
  case/progress.cc
  case/section.cc
  case/series_file.cc
  case/simulation_spec.cc
  case/solver_spec.cc
  case/standard_outputs.cc
  case/stop_signal.cc
  case/wall_spec.cc
  ${CMAKE_CURRENT_BINARY_DIR}/components.cc)
target_include_directories(tuberflow_cases PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(tuberflow_cases PUBLIC tuberflow_dem tuberflow_util tuberflow_validate)
target_compile_options(tuberflow_cases PRIVATE ${TUBERFLOW_WARNINGS})

# Case components (machines and others), in their registration order: each folder's
# CMakeLists.txt calls tuberflow_case_component(NAME SOURCES...), whose sources define
# std::shared_ptr<CaseComponent> make_NAME(); its add_subdirectory() line here is its registration.
function(tuberflow_case_component name)
  target_sources(tuberflow_cases PRIVATE ${ARGN})
  set_property(GLOBAL APPEND PROPERTY TUBERFLOW_CASE_COMPONENTS ${name})
endfunction()
add_subdirectory(machines/paper1_rig)
add_subdirectory(machines/paper2_agglomerate)
add_subdirectory(machines/paper2_separator)
# The DEM-FEM coupling (section `Coupling`): a component that is not a machine.
add_subdirectory(coupling_case)
# The registry of case/components.h, generated from those folders.
get_property(components GLOBAL PROPERTY TUBERFLOW_CASE_COMPONENTS)
set(TUBERFLOW_COMPONENT_DECLARATIONS "")
set(factories "")
foreach(c ${components})
  string(APPEND TUBERFLOW_COMPONENT_DECLARATIONS "std::shared_ptr<CaseComponent> make_${c}();\n")
  list(APPEND factories "make_${c}()")
endforeach()
string(REPLACE ";" ", " TUBERFLOW_COMPONENT_FACTORIES "${factories}")
configure_file(case/components.cc.in ${CMAKE_CURRENT_BINARY_DIR}/components.cc @ONLY)

add_executable(tuberflow main.cc
  commands/agglomerate.cc
  commands/compare.cc
  commands/fem.cc
  commands/fem_surface.cc
  commands/restitution.cc
  commands/run.cc
  commands/separator.cc
  commands/sweep.cc
  commands/validate.cc)
target_link_libraries(tuberflow PRIVATE tuberflow_cases tuberflow_coupling tuberflow_dem tuberflow_rsm tuberflow_validate ${CMAKE_DL_LIBS})
target_compile_options(tuberflow PRIVATE ${TUBERFLOW_WARNINGS})

# The FEM side (deal.II), only with fem/: the `tuberflow fem` subcommand (fem/fem_command.cc,
# also used by tests/fem) and the plugin module that carries it (fem_plugin.cc), loaded by
# commands/fem.cc only when `tuberflow fem` runs.
if(TARGET tuberflow_fem)
  add_library(tuberflow_fem_app STATIC fem/fem_command.cc)
  target_link_libraries(tuberflow_fem_app tuberflow_fem)
  DEAL_II_SETUP_TARGET(tuberflow_fem_app)
  target_compile_options(tuberflow_fem_app PRIVATE ${TUBERFLOW_WARNINGS})
  set_target_properties(tuberflow_fem tuberflow_fem_app tuberflow_util PROPERTIES POSITION_INDEPENDENT_CODE ON)
  add_library(tuberflow_fem_plugin MODULE fem_plugin.cc)
  target_include_directories(tuberflow_fem_plugin PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/commands ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(tuberflow_fem_plugin tuberflow_fem_app tuberflow_fem tuberflow_util tuberflow_coupling_fem)
  deal_ii_setup_target(tuberflow_fem_plugin)
  set_target_properties(tuberflow_fem_plugin PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  target_compile_definitions(tuberflow PRIVATE TUBERFLOW_HAVE_FEM)
  add_dependencies(tuberflow tuberflow_fem_plugin)
endif()
