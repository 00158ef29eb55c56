#pragma once
// Fit of the full quadratic to one response and its analysis of variance, as Design-Expert
// reports it: partial (type III) sums of squares per term, model F test, lack of fit against the
// pure error of replicated runs, R^2, adjusted R^2 and predicted R^2 (from PRESS).
#include "rsm/least_squares.h"
#include "rsm/quadratic_model.h"

#include <Eigen/Dense>

#include <string>
#include <vector>

namespace tuberflow::apps::rsm
{
/// One line of an ANOVA table. F and p_value are NaN where they do not apply (residual, pure
/// error, total) or cannot be formed (no pure-error degrees of freedom).
struct AnovaRow
{
  std::string source;
  double sum_of_squares = 0;
  int df = 0;
  double mean_square = 0;
  double F = 0;
  double p_value = 0;
};

/// Pure error from replicated settings: runs whose factor settings agree (to `tolerance` in every
/// coded coordinate) form a group; SS_pe = sum over groups of sum (y - group mean)^2,
/// df_pe = n - number of distinct settings.
struct PureError
{
  double sum_of_squares = 0;
  int df = 0;
  int distinct_settings = 0;
};
PureError pure_error(const Eigen::MatrixXd& points, const Eigen::VectorXd& y,
                     double tolerance = 1e-9);

struct QuadraticFit
{
  std::vector<std::string> term_names; ///< in model term order (intercept first)
  QuadraticModel model;                ///< coefficients in the units of the fitted points (coded)
  Eigen::VectorXd standard_errors;     ///< sqrt(MS_residual (X'X)^-1_jj)
  LeastSquaresFit ls;                  ///< fitted values, residuals, leverages
  /// "model", one row per non-intercept term (by term name), "residual", "lack_of_fit",
  /// "pure_error", "total" (corrected). Lack of fit and pure error are absent without replicates.
  std::vector<AnovaRow> anova;
  double r_squared = 0;
  double adjusted_r_squared = 0;
  double predicted_r_squared = 0; ///< 1 - PRESS / SS_total; NaN if some run has leverage 1
  double press = 0;               ///< sum (e_i / (1 - h_ii))^2, the leave-one-out residuals
  double std_dev = 0;             ///< sqrt(MS_residual)
  double mean = 0;
  double cv_percent = 0;
  double adequate_precision = 0; ///< range of predictions / sqrt(p MS_residual / n)

  const AnovaRow& row(const std::string& source) const; ///< throws std::out_of_range
  bool has_row(const std::string& source) const;
};

/// Fits the full quadratic to (points, y) and builds its ANOVA. Throws std::invalid_argument when
/// there are not more runs than terms or the design does not determine the model.
QuadraticFit fit_quadratic(const Eigen::MatrixXd& points, const Eigen::VectorXd& y,
                           const std::vector<std::string>& factor_names);
} // namespace tuberflow::apps::rsm
