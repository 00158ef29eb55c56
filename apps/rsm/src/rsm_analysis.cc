#include "rsm/rsm_analysis.h"
#include "util/text.h"

#include "util/input_error.h"

#include <algorithm>
#include <set>
#include <sstream>
#include <tuple>

namespace tuberflow::apps::rsm
{
std::string factor_symbol(int i)
{
  return i < 26 ? std::string(1, static_cast<char>('A' + i)) : "F" + std::to_string(i + 1);
}

std::vector<std::string> RsmAnalysis::factor_names() const
{
  std::vector<std::string> n;
  for (const auto& f : factors)
    n.push_back(f.name);
  return n;
}

Eigen::VectorXd RsmAnalysis::optimum_real() const
{
  Eigen::VectorXd x(optimum.point.size());
  for (Eigen::Index i = 0; i < x.size(); ++i)
    x(i) = factors[i].decode(optimum.point(i));
  return x;
}

namespace
{
using util::num;

void check_names(const CsvTable& t, const std::vector<std::string>& names,
                 const std::string& option)
{
  if (names.empty())
    throw InputError(option + ": at least one column is needed");
  std::set<std::string> seen;
  for (const auto& n : names)
    if (!seen.insert(n).second)
      throw InputError(option + ": column '" + n + "' is listed twice (data file " + t.file + ")");
}

std::string line_span(const CsvTable& t)
{
  return "lines " + std::to_string(t.row_lines.front()) + "-" + std::to_string(t.row_lines.back());
}

/// The response columns (default: every non-factor column); checks that the options name them.
std::vector<std::string> response_columns(const CsvTable& t, const RsmOptions& options)
{
  check_names(t, options.factors, "--factors");
  std::vector<std::string> responses = options.responses;
  if (responses.empty())
    for (const auto& h : t.header)
      if (std::find(options.factors.begin(), options.factors.end(), h) == options.factors.end())
        responses.push_back(h);
  check_names(t, responses, "--responses");
  for (const auto& r : responses)
    if (std::find(options.factors.begin(), options.factors.end(), r) != options.factors.end())
      throw InputError("column '" + r + "' cannot be both a factor and a response");
  return responses;
}

/// The per-response options name responses, and the limits are ordered.
void check_response_options(const RsmOptions& options, const std::vector<std::string>& responses)
{
  auto is_response = [&](const std::string& r)
  { return std::find(responses.begin(), responses.end(), r) != responses.end(); };
  for (const auto& [name, value] : options.importance)
    if (!is_response(name))
      throw InputError("--importance " + name + "=" + num(value) + ": '" + name +
                       "' is not a response");
  for (const auto& [name, value] : options.shape)
    if (!is_response(name))
      throw InputError("--shape " + name + "=" + num(value) + ": '" + name + "' is not a response");
  for (const auto& [name, lu] : options.limits)
  {
    if (!is_response(name))
      throw InputError("--limits " + name + "=" + num(lu.first) + ":" + num(lu.second) + ": '" +
                       name + "' is not a response");
    if (!(lu.second > lu.first))
      throw InputError("--limits " + name + "=" + num(lu.first) + ":" + num(lu.second) +
                       ": the upper limit must exceed the lower");
  }
}

/// Enough runs for the full quadratic in k factors (p = (k+1)(k+2)/2 terms).
void check_run_count(const CsvTable& t, int k)
{
  const int n = static_cast<int>(t.rows.size());
  const int p = (k + 1) * (k + 2) / 2;
  if (n == 0)
    throw InputError(t.where(t.header_line) + "no data lines after the header");
  if (n <= p)
    throw InputError(t.where(t.row_lines.back()) + "only " + std::to_string(n) + " runs (" +
                     line_span(t) + "), but the full quadratic in " + std::to_string(k) +
                     " factors has " + std::to_string(p) + " terms: at least " +
                     std::to_string(p + 1) + " runs are needed (a Box-Behnken design has " +
                     std::to_string(2 * k * (k - 1)) + " edge runs plus centre runs)");
}

/// A factor varies over at least three levels (else it cannot be coded, or its square is
/// confounded with the intercept); returns its coding.
FactorCoding factor_coding(const CsvTable& t, const std::string& name, int column,
                           const std::vector<double>& v)
{
  std::set<double> levels(v.begin(), v.end());
  const std::string col = "factor '" + name + "' (column " + std::to_string(column + 1) + ")";
  if (levels.size() == 1)
    throw InputError(t.where(t.header_line) + col + " is held constant at " + num(v.front()) +
                     " in all " + std::to_string(v.size()) + " runs (" + line_span(t) +
                     "); a factor must vary to be coded to [-1, 1]");
  if (levels.size() == 2)
    throw InputError(t.where(t.header_line) + col + " takes only the two values " +
                     num(*levels.begin()) + " and " + num(*levels.rbegin()) + " (" + line_span(t) +
                     "); its square term needs at least three levels");
  return coding_from_data(name, v);
}

/// The desirability goal of response j: maximise it within its observed range (or --limits).
DesirabilityGoal goal_of(const RsmAnalysis& a, const RsmOptions& options, std::size_t j)
{
  DesirabilityGoal g;
  g.response = a.responses[j];
  g.kind = DesirabilityGoal::Kind::maximise;
  g.lower = a.y.col(static_cast<Eigen::Index>(j)).minCoeff();
  g.upper = a.y.col(static_cast<Eigen::Index>(j)).maxCoeff();
  if (const auto lim = options.limits.find(g.response); lim != options.limits.end())
    std::tie(g.lower, g.upper) = lim->second;
  const auto imp = options.importance.find(g.response);
  g.importance = imp != options.importance.end()
                     ? imp->second
                     : (j == 0 ? primary_importance : secondary_importance);
  const auto sh = options.shape.find(g.response);
  g.shape = sh != options.shape.end() ? sh->second : 1.0;
  if (!(g.importance > 0))
    throw InputError("--importance " + g.response + "=" + num(g.importance) +
                     " is outside the allowed range (0, inf) (conventionally 1 ... 5)");
  if (!(g.shape > 0))
    throw InputError("--shape " + g.response + "=" + num(g.shape) +
                     " is outside the allowed range (0, inf)");
  return g;
}

/// The runs as matrices: factors in real and coded units, responses.
void fill_matrices(RsmAnalysis& a, const CsvTable& t, const std::vector<std::vector<double>>& fx,
                   const std::vector<std::vector<double>>& ry)
{
  const Eigen::Index n = static_cast<Eigen::Index>(t.rows.size()),
                     k = static_cast<Eigen::Index>(fx.size());
  a.run_lines = t.row_lines;
  a.real.resize(n, k);
  for (Eigen::Index r = 0; r < n; ++r)
    for (Eigen::Index i = 0; i < k; ++i)
      a.real(r, i) = fx[i][r];
  a.coded = encode(a.real, a.factors);
  a.y.resize(n, static_cast<Eigen::Index>(ry.size()));
  for (std::size_t j = 0; j < ry.size(); ++j)
    for (Eigen::Index r = 0; r < n; ++r)
      a.y(r, static_cast<Eigen::Index>(j)) = ry[j][r];
}
} // namespace

RsmAnalysis analyse(const CsvTable& t, const RsmOptions& options)
{
  RsmAnalysis a;
  a.data_file = t.file;
  // 1. Columns: factors and responses exist, are distinct and do not overlap.
  const std::vector<std::string> responses = response_columns(t, options);
  std::vector<int> fcol, rcol;
  for (const auto& f : options.factors)
    fcol.push_back(t.require_column(f, "factor"));
  for (const auto& r : responses)
    rcol.push_back(t.require_column(r, "response"));
  check_response_options(options, responses);
  a.responses = responses;
  // 2. Numbers, then enough runs for the quadratic.
  const int k = static_cast<int>(fcol.size());
  std::vector<std::vector<double>> fx, ry;
  for (int c : fcol)
    fx.push_back(t.numbers(c));
  for (int c : rcol)
    ry.push_back(t.numbers(c));
  check_run_count(t, k);
  // 3. Every factor varies over at least three levels; every response varies.
  for (int i = 0; i < k; ++i)
    a.factors.push_back(factor_coding(t, options.factors[i], fcol[i], fx[i]));
  for (std::size_t j = 0; j < responses.size(); ++j)
  {
    const auto [lo, hi] = std::minmax_element(ry[j].begin(), ry[j].end());
    if (!(*hi > *lo))
      throw InputError(t.where(t.header_line) + "response '" + responses[j] + "' is constant (" +
                       num(*lo) + " in all runs, " + line_span(t) + "): there is nothing to fit");
  }
  fill_matrices(a, t, fx, ry);
  // 4. Fits, in coded units.
  for (std::size_t j = 0; j < responses.size(); ++j)
  {
    try
    {
      a.fits.push_back(
          fit_quadratic(a.coded, a.y.col(static_cast<Eigen::Index>(j)), options.factors));
    }
    catch (const std::invalid_argument& e)
    {
      throw InputError(t.file + ": response '" + responses[j] + "': " + e.what());
    }
  }
  // 5. Desirability: maximise each response within its observed range.
  std::vector<ResponseModel> models;
  for (std::size_t j = 0; j < responses.size(); ++j)
  {
    a.goals.push_back(goal_of(a, options, j));
    const QuadraticModel m = a.fits[j].model;
    models.emplace_back([m](const Eigen::VectorXd& z) { return m(z); });
  }
  a.optimum = maximise_desirability(models, a.goals, k, options.optimiser);
  return a;
}
} // namespace tuberflow::apps::rsm
