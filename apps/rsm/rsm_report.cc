#include "rsm_report.h"

#include "json_writer.h"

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

JsonObject anova_json(const QuadraticFit& f)
{
  JsonObject t;
  for (const auto& r : f.anova)
  {
    JsonObject row;
    row.add("sum_of_squares", r.sum_of_squares).add("df", r.df).add("mean_square", r.mean_square);
    row.add("F", r.F).add("p_value", r.p_value);
    t.add(r.source, row);
  }
  return t;
}

JsonObject coefficients_json(const QuadraticModel& m, const std::vector<std::string>& names)
{
  JsonObject c;
  for (std::size_t t = 0; t < names.size(); ++t)
    c.add(names[t], m.coefficients()(static_cast<Eigen::Index>(t)));
  return c;
}

/// The coded model in array form for the plot script: intercept, linear[k], square[k] and the
/// symmetric k x k interaction matrix (row-major, zero diagonal), so that
///   y = intercept + sum_i linear_i z_i + sum_i square_i z_i^2 + sum_{i<j} interaction[i][j] z_i
///   z_j.
JsonObject model_arrays(const QuadraticModel& m)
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
  JsonObject o;
  o.add("intercept", m.intercept()).add("linear", lin).add("square", sq).add("interaction", inter);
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

std::string rsm_json(const RsmAnalysis& a)
{
  const auto names = a.factor_names();
  JsonObject root;
  root.add("tool", "tuberflow rsm")
      .add("data", a.data_file)
      .add("runs", static_cast<int>(a.real.rows()));
  root.add(
      "model",
      "full quadratic (intercept, linear, two-factor interactions, squares), least "
      "squares by column-pivoted QR, coefficients in coded units z = (x - centre) / half_range");

  JsonObject factors;
  for (std::size_t i = 0; i < a.factors.size(); ++i)
  {
    const auto& f = a.factors[i];
    JsonObject o;
    o.add("symbol", factor_symbol(static_cast<int>(i))).add("low", f.low).add("high", f.high);
    o.add("centre", f.centre()).add("half_range", f.half_range());
    factors.add(f.name, o);
  }
  root.add("factors", factors);

  JsonObject fits;
  for (std::size_t j = 0; j < a.responses.size(); ++j)
  {
    const QuadraticFit& f = a.fits[j];
    JsonObject o;
    o.add("coefficients", coefficients_json(f.model, f.term_names));
    JsonObject se;
    for (std::size_t t = 0; t < f.term_names.size(); ++t)
      se.add(f.term_names[t], f.standard_errors(static_cast<Eigen::Index>(t)));
    o.add("standard_errors", se);
    o.add("coefficients_real_units",
          coefficients_json(f.model.in_real_units(a.factors), f.term_names));
    o.add("coded_model", model_arrays(f.model));
    o.add("r_squared", f.r_squared).add("adjusted_r_squared", f.adjusted_r_squared);
    o.add("predicted_r_squared", f.predicted_r_squared).add("press", f.press);
    o.add("std_dev", f.std_dev).add("mean", f.mean).add("cv_percent", f.cv_percent);
    o.add("adequate_precision", f.adequate_precision);
    o.add("anova", anova_json(f));
    o.add("observed", to_vector(a.y.col(static_cast<Eigen::Index>(j))));
    o.add("fitted", to_vector(f.ls.fitted)).add("residuals", to_vector(f.ls.residuals));
    o.add("leverage", to_vector(f.ls.leverage));
    fits.add(a.responses[j], o);
  }
  root.add("fits", fits);

  JsonObject goals;
  for (const auto& g : a.goals)
  {
    JsonObject o;
    o.add("goal", g.kind == DesirabilityGoal::Kind::maximise ? "maximise" : "minimise");
    o.add("lower", g.lower)
        .add("upper", g.upper)
        .add("shape", g.shape)
        .add("importance", g.importance);
    goals.add(g.response, o);
  }
  root.add("desirability_goals", goals);

  JsonObject opt;
  const Eigen::VectorXd x = a.optimum_real();
  for (std::size_t i = 0; i < a.factors.size(); ++i)
    opt.add(names[i], x(static_cast<Eigen::Index>(i)));
  JsonObject coded, predicted, individual;
  for (std::size_t i = 0; i < a.factors.size(); ++i)
    coded.add(names[i], a.optimum.point(static_cast<Eigen::Index>(i)));
  for (std::size_t j = 0; j < a.responses.size(); ++j)
  {
    predicted.add(a.responses[j], a.optimum.predicted[j]);
    individual.add(a.responses[j], a.optimum.individual[j]);
  }
  opt.add("coded", coded).add("predicted", predicted).add("desirability", a.optimum.desirability);
  opt.add("individual_desirability", individual);
  opt.add("search", JsonObject()
                        .add("grid_points", a.optimum.grid_points)
                        .add("nelder_mead_starts", a.optimum.starts)
                        .add("plateau_fraction", a.optimum.plateau_fraction));
  root.add("optimum", opt);

  JsonObject data;
  data.add("line", std::vector<double>(a.run_lines.begin(), a.run_lines.end()));
  for (std::size_t i = 0; i < a.factors.size(); ++i)
    data.add(names[i], to_vector(a.real.col(static_cast<Eigen::Index>(i))));
  for (std::size_t j = 0; j < a.responses.size(); ++j)
    data.add(a.responses[j], to_vector(a.y.col(static_cast<Eigen::Index>(j))));
  root.add("data_table", data);
  return root.str() + "\n";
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
