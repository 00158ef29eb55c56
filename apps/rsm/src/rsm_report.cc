#include "rsm/rsm_report.h"

#include "util/json.h"

#include <cmath>
#include <iomanip>
#include <sstream>

namespace tuberflow::apps::rsm
{
namespace
{
std::vector<double> to_vector(const Eigen::VectorXd& v)
{
  return {v.data(), v.data() + v.size()};
}

util::Json anova_json(const QuadraticFit& f)
{
  util::Json t = util::Json::object();
  for (const auto& r : f.anova)
  {
    util::Json row = util::Json::object();
    row["sum_of_squares"] = r.sum_of_squares;
    row["df"] = r.df;
    row["mean_square"] = r.mean_square;
    row["F"] = r.F;
    row["p_value"] = r.p_value;
    t[r.source] = row;
  }
  return t;
}

util::Json coefficients_json(const QuadraticModel& m, const std::vector<std::string>& names)
{
  util::Json c = util::Json::object();
  for (std::size_t t = 0; t < names.size(); ++t)
    c[names[t]] = m.coefficients()(static_cast<Eigen::Index>(t));
  return c;
}

/// The coded model in array form for the plot script: intercept, linear[k], square[k] and the
/// symmetric k x k interaction matrix (row-major, zero diagonal), so that
///   y = intercept + sum_i linear_i z_i + sum_i square_i z_i^2 + sum_{i<j} interaction[i][j] z_i
///   z_j.
util::Json model_arrays(const QuadraticModel& m)
{
  const int k = m.factors();
  std::vector<double> lin, sq, inter(static_cast<std::size_t>(k * k), 0.0);
  for (int i = 0; i < k; ++i)
  {
    lin.push_back(m.linear(i));
    sq.push_back(m.square(i));
    for (int j = 0; j < k; ++j)
      if (j != i)
        inter[static_cast<std::size_t>(i * k + j)] = m.interaction(i, j);
  }
  util::Json o = util::Json::object();
  o["intercept"] = m.intercept();
  o["linear"] = lin;
  o["square"] = sq;
  o["interaction"] = inter;
  return o;
}

std::string fmt(double x, int precision = 4)
{
  if (!std::isfinite(x))
    return std::isnan(x) ? "-" : "inf";
  std::ostringstream o;
  o << std::setprecision(precision) << x;
  return o.str();
}

std::string p_text(double p)
{
  if (std::isnan(p))
    return "-";
  std::ostringstream o;
  if (p < 1e-4)
    o << "< 0.0001";
  else
    o << std::fixed << std::setprecision(4) << p;
  return o.str() + (p < 0.01 ? "  **" : p < 0.05 ? "  *" : "");
}
} // namespace

namespace
{
util::Json factors_json(const RsmAnalysis& a)
{
  util::Json factors = util::Json::object();
  for (std::size_t i = 0; i < a.factors.size(); ++i)
  {
    const auto& f = a.factors[i];
    factors[f.name] = {{"symbol", factor_symbol(static_cast<int>(i))},
                       {"low", f.low},
                       {"high", f.high},
                       {"centre", f.centre()},
                       {"half_range", f.half_range()}};
  }
  return factors;
}

util::Json fit_json(const RsmAnalysis& a, std::size_t j)
{
  const QuadraticFit& f = a.fits[j];
  util::Json o = util::Json::object();
  o["coefficients"] = coefficients_json(f.model, f.term_names);
  util::Json se = util::Json::object();
  for (std::size_t t = 0; t < f.term_names.size(); ++t)
    se[f.term_names[t]] = f.standard_errors(static_cast<Eigen::Index>(t));
  o["standard_errors"] = se;
  o["coefficients_real_units"] = coefficients_json(f.model.in_real_units(a.factors), f.term_names);
  o["coded_model"] = model_arrays(f.model);
  o["r_squared"] = f.r_squared;
  o["adjusted_r_squared"] = f.adjusted_r_squared;
  o["predicted_r_squared"] = f.predicted_r_squared;
  o["press"] = f.press;
  o["std_dev"] = f.std_dev;
  o["mean"] = f.mean;
  o["cv_percent"] = f.cv_percent;
  o["adequate_precision"] = f.adequate_precision;
  o["anova"] = anova_json(f);
  o["observed"] = to_vector(a.y.col(static_cast<Eigen::Index>(j)));
  o["fitted"] = to_vector(f.ls.fitted);
  o["residuals"] = to_vector(f.ls.residuals);
  o["leverage"] = to_vector(f.ls.leverage);
  return o;
}

util::Json goals_json(const RsmAnalysis& a)
{
  util::Json goals = util::Json::object();
  for (const auto& g : a.goals)
    goals[g.response] = {
        {"goal", g.kind == DesirabilityGoal::Kind::maximise ? "maximise" : "minimise"},
        {"lower", g.lower},
        {"upper", g.upper},
        {"shape", g.shape},
        {"importance", g.importance}};
  return goals;
}

util::Json optimum_json(const RsmAnalysis& a)
{
  const auto names = a.factor_names();
  util::Json opt = util::Json::object();
  const Eigen::VectorXd x = a.optimum_real();
  for (std::size_t i = 0; i < a.factors.size(); ++i)
    opt[names[i]] = x(static_cast<Eigen::Index>(i));
  util::Json coded = util::Json::object(), predicted = util::Json::object(), individual = util::Json::object();
  for (std::size_t i = 0; i < a.factors.size(); ++i)
    coded[names[i]] = a.optimum.point(static_cast<Eigen::Index>(i));
  for (std::size_t j = 0; j < a.responses.size(); ++j)
  {
    predicted[a.responses[j]] = a.optimum.predicted[j];
    individual[a.responses[j]] = a.optimum.individual[j];
  }
  opt["coded"] = coded;
  opt["predicted"] = predicted;
  opt["desirability"] = a.optimum.desirability;
  opt["individual_desirability"] = individual;
  opt["search"] = {{"grid_points", a.optimum.grid_points},
                   {"nelder_mead_starts", a.optimum.starts},
                   {"plateau_fraction", a.optimum.plateau_fraction}};
  return opt;
}

util::Json data_json(const RsmAnalysis& a)
{
  const auto names = a.factor_names();
  util::Json data = util::Json::object();
  data["line"] = std::vector<double>(a.run_lines.begin(), a.run_lines.end());
  for (std::size_t i = 0; i < a.factors.size(); ++i)
    data[names[i]] = to_vector(a.real.col(static_cast<Eigen::Index>(i)));
  for (std::size_t j = 0; j < a.responses.size(); ++j)
    data[a.responses[j]] = to_vector(a.y.col(static_cast<Eigen::Index>(j)));
  return data;
}
} // namespace

std::string rsm_json(const RsmAnalysis& a)
{
  util::Json root = util::Json::object();
  root["tool"] = "tuberflow rsm";
  root["data"] = a.data_file;
  root["runs"] = static_cast<int>(a.real.rows());
  root["model"] =
      "full quadratic (intercept, linear, two-factor interactions, squares), least "
      "squares by column-pivoted QR, coefficients in coded units z = (x - centre) / half_range";
  root["factors"] = factors_json(a);
  util::Json fits = util::Json::object();
  for (std::size_t j = 0; j < a.responses.size(); ++j)
    fits[a.responses[j]] = fit_json(a, j);
  root["fits"] = fits;
  root["desirability_goals"] = goals_json(a);
  root["optimum"] = optimum_json(a);
  root["data_table"] = data_json(a);
  return util::json_text(root) + "\n";
}

std::string rsm_text(const RsmAnalysis& a)
{
  std::ostringstream o;
  const auto names = a.factor_names();
  o << "Response-surface analysis of " << a.data_file << ": " << a.real.rows() << " runs, "
    << a.factors.size() << " factors, full quadratic in coded units\n";
  for (std::size_t i = 0; i < a.factors.size(); ++i)
    o << "  " << factor_symbol(static_cast<int>(i)) << " = " << names[i]
      << ": -1 = " << a.factors[i].low << ", 0 = " << a.factors[i].centre()
      << ", +1 = " << a.factors[i].high << "\n";
  std::vector<std::string> symbols;
  for (std::size_t i = 0; i < a.factors.size(); ++i)
    symbols.push_back(factor_symbol(static_cast<int>(i)));
  const std::vector<Term> terms = quadratic_terms(static_cast<int>(a.factors.size()));

  for (std::size_t j = 0; j < a.responses.size(); ++j)
  {
    const QuadraticFit& f = a.fits[j];
    o << "\n" << a.responses[j] << " =";
    for (std::size_t t = 0; t < terms.size(); ++t)
    {
      const double b = f.model.coefficients()(static_cast<Eigen::Index>(t));
      const std::string s = term_name(terms[t], symbols);
      o << (t == 0 ? " " : (b < 0 ? " - " : " + ")) << fmt(t == 0 ? b : std::abs(b), 5)
        << (t == 0 ? "" : " " + s);
    }
    o << "\n\n  " << std::left << std::setw(44) << "source" << std::right << std::setw(12) << "SS"
      << std::setw(5) << "df" << std::setw(12) << "MS" << std::setw(11) << "F"
      << "   p\n";
    for (const auto& r : f.anova)
    {
      std::string label = r.source;
      for (std::size_t t = 1; t < terms.size(); ++t)
        if (f.term_names[t] == r.source)
          label = term_name(terms[t], symbols) + ": " + r.source;
      o << "  " << std::left << std::setw(44) << label << std::right << std::setw(12)
        << fmt(r.sum_of_squares) << std::setw(5) << r.df << std::setw(12) << fmt(r.mean_square)
        << std::setw(11) << fmt(r.F) << "   " << p_text(r.p_value) << "\n";
    }
    o << "  R^2 = " << fmt(f.r_squared) << ", adjusted R^2 = " << fmt(f.adjusted_r_squared)
      << ", predicted R^2 = " << fmt(f.predicted_r_squared) << " (PRESS " << fmt(f.press)
      << "), std. dev. " << fmt(f.std_dev) << ", C.V. " << fmt(f.cv_percent, 3)
      << " %, adequate precision " << fmt(f.adequate_precision, 3) << "\n";
  }

  o << "\nDesirability (Derringer-Suich), maximising every response within its observed range:\n";
  for (const auto& g : a.goals)
    o << "  " << g.response << ": d = 0 at " << g.lower << ", 1 at " << g.upper << ", shape "
      << g.shape << ", importance " << g.importance << "\n";
  const Eigen::VectorXd x = a.optimum_real();
  o << "Optimum (D = " << fmt(a.optimum.desirability) << "):\n";
  for (std::size_t i = 0; i < a.factors.size(); ++i)
    o << "  " << names[i] << " = " << fmt(x(static_cast<Eigen::Index>(i)), 5) << "  (coded "
      << fmt(a.optimum.point(static_cast<Eigen::Index>(i)), 4) << ")\n";
  if (a.optimum.plateau_fraction > 0)
    o << "  note: D reaches this value on " << fmt(100 * a.optimum.plateau_fraction, 3)
      << " % of the search grid; the optimum is not unique (narrow the limits or add responses)\n";
  for (std::size_t j = 0; j < a.responses.size(); ++j)
    o << "  predicted " << a.responses[j] << " = " << fmt(a.optimum.predicted[j], 5)
      << "  (d = " << fmt(a.optimum.individual[j]) << ")\n";
  return o.str();
}
} // namespace tuberflow::apps::rsm
