# apps/validate/: the model-independent validation workflow as a library (compare, diagnose,
# calibrate, synthesize, report; apps/validate/README.md) and the driver of `tuberflow validate
# ...` (include/validate/validate_command.h). The model comes in through a ModelFactory (the
# Paper 1 rig: apps/machines/paper1_rig/rig_model.h; the tests' analytic stand-in:
# tests/validation/analytic_model.h). It needs only apps/util, nothing of the executable.

# plot_report.py is compiled in (report.cc writes it out next to report.json and runs it), so the
# executable needs no installed copy; editing the script re-runs the configure step.
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/plot_report.py PLOT_REPORT_PY)
configure_file(plot_script.h.in ${CMAKE_CURRENT_BINARY_DIR}/plot_script.h @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/plot_report.py)

add_library(tuberflow_validate STATIC
  src/validation.cc
  src/catalogue_file.cc
  src/nuisance.cc
  src/realisations.cc
  src/statistics.cc
  src/measurement_csv.cc
  src/compare.cc
  src/effect_problem.cc
  src/diagnose.cc
  src/design.cc
  src/calibrate.cc
  src/synthesize.cc
  src/prm_fragment.cc
  src/distributed_model.cc
  src/report.cc
  src/validate_command.cc)
target_include_directories(tuberflow_validate
  PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
  PRIVATE ${CMAKE_CURRENT_BINARY_DIR})
# Special functions (incomplete beta / gamma) from Boost.Math, header-only.
find_package(Boost 1.74 REQUIRED)
target_link_libraries(tuberflow_validate PRIVATE Boost::headers)
target_link_libraries(tuberflow_validate PUBLIC tuberflow_util MPI::MPI_CXX Eigen3::Eigen)
target_compile_features(tuberflow_validate PUBLIC cxx_std_17)
target_compile_options(tuberflow_validate PRIVATE ${TUBERFLOW_WARNINGS})
