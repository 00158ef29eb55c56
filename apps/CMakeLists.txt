# apps/: the `tuberflow` executable. The parameter layer uses deal.II's ParameterHandler; the DEM
# library itself does not include deal.II.
add_library(tuberflow_cases STATIC case_setup.cc prm_util.cc)
target_include_directories(tuberflow_cases PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(tuberflow_cases tuberflow_dem)
deal_ii_setup_target(tuberflow_cases)
target_compile_options(tuberflow_cases PRIVATE ${TUBERFLOW_WARNINGS})

add_executable(tuberflow main.cc run_command.cc compare_command.cc restitution_command.cc)
target_link_libraries(tuberflow tuberflow_cases tuberflow_dem)
target_compile_options(tuberflow PRIVATE ${TUBERFLOW_WARNINGS})
if(TARGET tuberflow_fem_app)
  target_link_libraries(tuberflow tuberflow_fem_app)
  target_compile_definitions(tuberflow PRIVATE TUBERFLOW_HAVE_FEM)
endif()
deal_ii_setup_target(tuberflow)
