# apps/: the `tuberflow` executable. It does not link deal.II: DEM cases are read with a reader of
# deal.II's .prm format (prm_reader.h explains why), and the FEM subcommand is a plugin module
# loaded only when it is used.
add_library(tuberflow_cases STATIC case_setup.cc paper1_rig.cc paper2_agglomerate.cc paper2_separator.cc prm_reader.cc
            prm_util.cc)
target_include_directories(tuberflow_cases PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(tuberflow_cases PUBLIC tuberflow_dem)
target_compile_options(tuberflow_cases PRIVATE ${TUBERFLOW_WARNINGS})

add_subdirectory(rsm)
add_subdirectory(validate)

add_executable(tuberflow main.cc run_command.cc sweep_command.cc rig_model.cc compare_command.cc restitution_command.cc
               agglomerate_command.cc separator_command.cc)
target_link_libraries(tuberflow PRIVATE tuberflow_cases tuberflow_dem tuberflow_rsm tuberflow_validate ${CMAKE_DL_LIBS})
target_compile_options(tuberflow PRIVATE ${TUBERFLOW_WARNINGS})

if(TARGET tuberflow_fem_app)
  set_target_properties(tuberflow_fem tuberflow_fem_app PROPERTIES POSITION_INDEPENDENT_CODE ON)
  add_library(tuberflow_fem_plugin MODULE fem_plugin.cc)
  target_include_directories(tuberflow_fem_plugin PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(tuberflow_fem_plugin tuberflow_fem_app tuberflow_fem tuberflow_coupling_fem)
  deal_ii_setup_target(tuberflow_fem_plugin)
  set_target_properties(tuberflow_fem_plugin PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  target_compile_definitions(tuberflow PRIVATE TUBERFLOW_HAVE_FEM)
  add_dependencies(tuberflow tuberflow_fem_plugin)
endif()
