#include "rsm/anova.h"

#include "rsm/f_distribution.h"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace tuberflow::apps::rsm
{
namespace
{
constexpr double nan = std::numeric_limits<double>::quiet_NaN();

/// F = (SS / df) / ms_error and its upper-tail p value (0/0 gives NaN for both).
AnovaRow tested_row(const std::string& source, double ss, int df, double ms_error, int df_error)
{
  AnovaRow r{source, ss, df, ss / df, nan, nan};
  if (df_error > 0)
  {
    r.F = r.mean_square / ms_error; // an exact fit (ms_error = 0) gives inf and p = 0
    r.p_value = f_survival(r.F, df, df_error);
  }
  return r;
}
} // namespace

PureError pure_error(const Eigen::MatrixXd& points, const Eigen::VectorXd& y, double tolerance)
{
  const Eigen::Index n = points.rows();
  std::vector<int> group(n, -1);
  PureError pe;
  for (Eigen::Index i = 0; i < n; ++i)
  {
    if (group[i] >= 0)
      continue;
    group[i] = pe.distinct_settings;
    std::vector<Eigen::Index> members{i};
    for (Eigen::Index j = i + 1; j < n; ++j)
      if (group[j] < 0 && (points.row(j) - points.row(i)).cwiseAbs().maxCoeff() <= tolerance)
      {
        group[j] = pe.distinct_settings;
        members.push_back(j);
      }
    double mean = 0;
    for (auto m : members)
      mean += y(m);
    mean /= static_cast<double>(members.size());
    for (auto m : members)
      pe.sum_of_squares += (y(m) - mean) * (y(m) - mean);
    ++pe.distinct_settings;
  }
  pe.df = static_cast<int>(n) - pe.distinct_settings;
  return pe;
}

const AnovaRow& QuadraticFit::row(const std::string& source) const
{
  for (const auto& r : anova)
    if (r.source == source)
      return r;
  throw std::out_of_range("no ANOVA row '" + source + "'");
}

bool QuadraticFit::has_row(const std::string& source) const
{
  for (const auto& r : anova)
    if (r.source == source)
      return true;
  return false;
}

QuadraticFit fit_quadratic(const Eigen::MatrixXd& points, const Eigen::VectorXd& y,
                           const std::vector<std::string>& factor_names)
{
  const int k = static_cast<int>(points.cols());
  if (static_cast<int>(factor_names.size()) != k)
    throw std::invalid_argument("fit_quadratic: " + std::to_string(k) + " factor columns but " +
                                std::to_string(factor_names.size()) + " names");
  const std::vector<Term> terms = quadratic_terms(k);
  const int n = static_cast<int>(points.rows()), p = static_cast<int>(terms.size());
  if (n <= p)
    throw std::invalid_argument(std::to_string(n) + " runs are too few for the full quadratic in " +
                                std::to_string(k) + " factors: it has " + std::to_string(p) +
                                " terms, so at least " + std::to_string(p + 1) +
                                " runs are needed");
  QuadraticFit f;
  for (const auto& t : terms)
    f.term_names.push_back(term_name(t, factor_names));
  f.ls = least_squares(model_matrix(terms, points), y);
  f.model = QuadraticModel(k, f.ls.coefficients);

  f.mean = y.mean();
  const double ss_total = (y.array() - f.mean).square().sum();
  const double sse = f.ls.sse;
  const int df_res = n - p;
  const double ms_res = sse / df_res;
  f.std_dev = std::sqrt(ms_res);
  f.cv_percent = 100.0 * f.std_dev / std::abs(f.mean);
  f.standard_errors = (ms_res * f.ls.xtx_inverse.diagonal().array()).sqrt();

  f.anova.push_back(tested_row("model", ss_total - sse, p - 1, ms_res, df_res));
  // Partial (type III) sum of squares of term j: the increase of SSE when j alone is dropped,
  // which for one coefficient is b_j^2 / [(X'X)^-1]_jj.
  for (int t = 1; t < p; ++t)
  {
    const double bj = f.ls.coefficients(t);
    f.anova.push_back(
        tested_row(f.term_names[t], bj * bj / f.ls.xtx_inverse(t, t), 1, ms_res, df_res));
  }
  f.anova.push_back({"residual", sse, df_res, ms_res, nan, nan});
  const PureError pe = pure_error(points, y);
  if (pe.df > 0)
  {
    const int df_lof = df_res - pe.df;
    if (df_lof > 0)
      f.anova.push_back(tested_row("lack_of_fit", sse - pe.sum_of_squares, df_lof,
                                   pe.sum_of_squares / pe.df, pe.df));
    f.anova.push_back(
        {"pure_error", pe.sum_of_squares, pe.df, pe.sum_of_squares / pe.df, nan, nan});
  }
  f.anova.push_back({"total", ss_total, n - 1, nan, nan, nan});

  f.r_squared = 1.0 - sse / ss_total;
  f.adjusted_r_squared = 1.0 - ms_res / (ss_total / (n - 1));
  f.press = 0;
  for (int i = 0; i < n; ++i)
  {
    const double one_minus_h = 1.0 - f.ls.leverage(i);
    if (one_minus_h < 1e-12)
    {
      f.press = nan;
      break;
    }
    f.press += std::pow(f.ls.residuals(i) / one_minus_h, 2);
  }
  f.predicted_r_squared = 1.0 - f.press / ss_total;
  f.adequate_precision = (f.ls.fitted.maxCoeff() - f.ls.fitted.minCoeff()) /
                         std::sqrt(static_cast<double>(p) * ms_res / n);
  return f;
}
} // namespace tuberflow::apps::rsm
