# apps/rsm/: `tuberflow rsm`, response-surface analysis (Box-Behnken design, quadratic fits with
# ANOVA, Derringer-Suich desirability optimum, plots through rsm_plots.py). A static library the
# tuberflow executable links; the command is rsm_command() in include/rsm/rsm_command.h.
add_library(tuberflow_rsm STATIC
  src/anova.cc
  src/box_behnken.cc
  src/csv_table.cc
  src/desirability.cc
  src/f_distribution.cc
  src/factor_coding.cc
  src/least_squares.cc
  src/nelder_mead.cc
  src/quadratic_model.cc
  src/rsm_analysis.cc
  src/rsm_command.cc
  src/rsm_report.cc)
target_include_directories(tuberflow_rsm PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
# Special functions (incomplete beta / gamma) from Boost.Math, header-only.
find_package(Boost 1.74 REQUIRED)
target_link_libraries(tuberflow_rsm PRIVATE Boost::headers)
target_link_libraries(tuberflow_rsm PUBLIC tuberflow_util Eigen3::Eigen MPI::MPI_CXX)
target_compile_options(tuberflow_rsm PRIVATE ${TUBERFLOW_WARNINGS})
target_compile_features(tuberflow_rsm PUBLIC cxx_std_17)
# The plot script is run from the source tree.
target_compile_definitions(tuberflow_rsm PRIVATE
  TUBERFLOW_RSM_PLOT_SCRIPT="${CMAKE_CURRENT_SOURCE_DIR}/rsm_plots.py")
