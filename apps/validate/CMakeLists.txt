# apps/validate/: the model-independent validation workflow of DESIGN.md section 5 as a library
# (compare, diagnose, calibrate, synthesize, report; apps/validate/README.md) and the driver of
# `tuberflow validate ...` (validate_command.h). The model comes in through a ModelFactory.
# The include directory ${CMAKE_CURRENT_SOURCE_DIR}/.. is apps/ (cli.h, commands.h); it is
# spelled relative to this directory so that the library also builds inside other projects.

# plot_report.py is compiled in (report.cc writes it out next to report.json and runs it), so the
# executable needs no installed copy; editing the script re-runs the configure step.
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/plot_report.py PLOT_REPORT_PY)
configure_file(plot_script.h.in ${CMAKE_CURRENT_BINARY_DIR}/plot_script.h @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/plot_report.py)

add_library(tuberflow_validate STATIC
  validation.cc
  statistics.cc
  measurement_csv.cc
  compare.cc
  effect_problem.cc
  diagnose.cc
  calibrate.cc
  synthesize.cc
  prm_fragment.cc
  distributed_model.cc
  analytic_model.cc
  json.cc
  report.cc
  validate_command.cc)
target_include_directories(tuberflow_validate
  PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/..
  PRIVATE ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(tuberflow_validate PUBLIC tuberflow_util MPI::MPI_CXX Eigen3::Eigen)
target_compile_features(tuberflow_validate PUBLIC cxx_std_17)
target_compile_options(tuberflow_validate PRIVATE ${TUBERFLOW_WARNINGS})
