# apps/rsm/: `tuberflow rsm`, response-surface analysis (Box-Behnken design, quadratic fits with
# ANOVA, Derringer-Suich desirability optimum, plots through rsm_plots.py). A static library the
# tuberflow executable links; the command is rsm_command() in rsm_command.h.
add_library(tuberflow_rsm STATIC
  anova.cc
  box_behnken.cc
  csv_table.cc
  desirability.cc
  f_distribution.cc
  factor_coding.cc
  least_squares.cc
  nelder_mead.cc
  quadratic_model.cc
  rsm_analysis.cc
  rsm_command.cc
  rsm_report.cc)
# apps/rsm for our headers, apps/ for cli.h, commands.h and json_writer.h.
target_include_directories(tuberflow_rsm PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(tuberflow_rsm PUBLIC tuberflow_util Eigen3::Eigen MPI::MPI_CXX)
target_compile_options(tuberflow_rsm PRIVATE ${TUBERFLOW_WARNINGS})
target_compile_features(tuberflow_rsm PUBLIC cxx_std_17)
# The plot script is run from the source tree.
target_compile_definitions(tuberflow_rsm PRIVATE
  TUBERFLOW_RSM_PLOT_SCRIPT="${CMAKE_CURRENT_SOURCE_DIR}/rsm_plots.py")
