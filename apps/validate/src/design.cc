#include "validate/design.h"

#include "util/input_error.h"
#include "validate/effect_problem.h"
#include "validate/measurement_csv.h"
#include "validate/statistics.h"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>

namespace tuberflow::validate
{
namespace
{
/// n evenly spaced quantiles, at probabilities (i + 1/2) / n, of the sorted samples (linear
/// interpolation between order statistics, Hyndman & Fan 1996 type 5).
std::vector<double> quantiles(std::vector<double> x, std::size_t n)
{
  std::sort(x.begin(), x.end());
  std::vector<double> q(n);
  const double m = static_cast<double>(x.size());
  for (std::size_t i = 0; i < n; ++i)
  {
    const double pos = std::clamp((static_cast<double>(i) + 0.5) / static_cast<double>(n) * m -
                                      0.5,
                                  0.0, m - 1);
    const auto lo = static_cast<std::size_t>(std::floor(pos));
    const std::size_t hi = std::min(lo + 1, x.size() - 1);
    q[i] = x[lo] + (pos - static_cast<double>(lo)) * (x[hi] - x[lo]);
  }
  return q;
}

/// The samples the planned measurement would give on average: n quantiles of the model's
/// samples, moved to the model's mean and scaled to its spread widened by the relative error e of
/// one measured sample, s_eff^2 = s^2 + e^2 mean(x^2) (as compare widens the model's spread).
std::vector<double> expected_samples(const std::vector<double>& pool, std::size_t n, double e)
{
  std::vector<double> q = quantiles(pool, n);
  double mean_sq = 0;
  for (double x : pool)
    mean_sq += x * x / static_cast<double>(pool.size());
  const double s = stats::sample_std(pool);
  const double s_eff = std::sqrt(s * s + e * e * mean_sq);
  const double mq = stats::mean(q), sq = stats::sample_std(q);
  const double mu = stats::mean(pool);
  for (double& x : q)
    x = mu + (sq > 0 ? (x - mq) * s_eff / sq : 0.0);
  return q;
}

Overrides hypothesis_overrides(const Overrides& fixed, const Hypothesis& h)
{
  Overrides o = fixed;
  for (std::size_t j = 0; j < h.values.size(); ++j)
    o.emplace_back(h.effect.parameters[j].key, h.values[j]);
  return o;
}

/// The rival's linearised problem on the present data plus the truth's expected data at the grid.
struct PairProblem
{
  std::string truth, rival;
  Eigen::MatrixXd J;
  Eigen::VectorXd r;
  std::vector<std::size_t> setting;  ///< per row: index in the combined set
  std::vector<double> noise;         ///< per row: 2 se_W^2 / sigma^2 (grid rows only)
  std::vector<double> lo, hi;        ///< bounds of the step d
  double data_minimum = 0;           ///< min_d |r_D + J_D d|^2 over the present data's rows
  std::size_t data_settings = 0;

  /// The minimum over the data rows and the rows of the grid settings in `chosen`.
  double minimum(const std::set<std::size_t>& chosen) const
  {
    std::vector<Eigen::Index> rows;
    for (std::size_t i = 0; i < setting.size(); ++i)
      if (setting[i] < data_settings || chosen.count(setting[i] - data_settings))
        rows.push_back(static_cast<Eigen::Index>(i));
    Eigen::MatrixXd Js(static_cast<Eigen::Index>(rows.size()), J.cols());
    Eigen::VectorXd rs(static_cast<Eigen::Index>(rows.size()));
    for (std::size_t i = 0; i < rows.size(); ++i)
    {
      Js.row(static_cast<Eigen::Index>(i)) = J.row(rows[i]);
      rs[static_cast<Eigen::Index>(i)] = r[rows[i]];
    }
    double chi2 = 0;
    bounded_least_squares(Js, rs, lo, hi, &chi2);
    return chi2;
  }

  PairGain gain(const std::set<std::size_t>& chosen) const
  {
    PairGain g;
    g.truth = truth;
    g.rival = rival;
    g.gain = std::max(0.0, minimum(chosen) - data_minimum);
    for (std::size_t i = 0; i < setting.size(); ++i)
      if (setting[i] >= data_settings && chosen.count(setting[i] - data_settings))
        g.noise_floor += noise[i];
    return g;
  }
};

/// The present data and, appended, the truth's expected data at every grid setting (setting
/// data.settings.size() + g is grid setting g; only observables the data measure).
MeasurementSet combined_data(const MeasurementSet& data, const std::vector<ModelOutput>& truth,
                             const std::vector<Setting>& grid, const NoiseSpec& noise)
{
  MeasurementSet c = data;
  c.source = data.source + " + expected data at the grid";
  for (std::size_t g = 0; g < grid.size(); ++g)
  {
    MeasuredSetting ms = expected_measurement(truth[g], grid[g], noise);
    for (auto it = ms.means.begin(); it != ms.means.end();)
      it = data.observables.count(it->first) ? std::next(it) : ms.means.erase(it);
    for (auto it = ms.samples.begin(); it != ms.samples.end();)
      it = data.observables.count(it->first) &&
                   data.observables.at(it->first) == Kind::sample
               ? std::next(it)
               : ms.samples.erase(it);
    c.settings.push_back(std::move(ms));
  }
  return c;
}

PairProblem pair_problem(const MeasurementSet& data, const ModelCallback& model,
                         const Hypothesis& truth, const std::vector<ModelOutput>& truth_at_grid,
                         const Hypothesis& rival, const std::vector<Setting>& grid,
                         const DesignOptions& o, const Overrides& fixed, int& runs)
{
  const MeasurementSet combined = combined_data(data, truth_at_grid, grid, o.noise);
  EffectProblem P(combined, model, rival.effect, o.compare, fixed);
  const Comparison at = P.evaluate(rival.values, P.size());
  PairProblem p;
  p.truth = truth.effect.name;
  p.rival = rival.effect.name;
  p.J = P.jacobian(rival.values, at, false);
  runs += P.runs();
  p.r = to_eigen(residual_vector(at));
  p.data_settings = data.settings.size();
  for (const Residual& t : at.residuals)
  {
    p.setting.push_back(t.setting);
    p.noise.push_back(t.setting >= p.data_settings
                          ? 2 * t.simulated_sigma * t.simulated_sigma / (t.sigma * t.sigma)
                          : 0.0);
  }
  const auto lo = P.lower(), hi = P.upper();
  for (std::size_t j = 0; j < rival.values.size(); ++j)
  {
    p.lo.push_back(lo[j] - rival.values[j]);
    p.hi.push_back(hi[j] - rival.values[j]);
  }
  p.data_minimum = p.minimum({});
  return p;
}

/// The smallest gain over the pairs beyond its noise floor: what the settings would show even if
/// the model's noise did not cancel between the two hypotheses' runs.
double worst(const std::vector<PairGain>& g)
{
  double w = std::numeric_limits<double>::infinity();
  for (const auto& x : g)
    w = std::min(w, x.gain - x.noise_floor);
  return w;
}

std::vector<PairGain> gains(const std::vector<PairProblem>& pairs,
                            const std::set<std::size_t>& chosen)
{
  std::vector<PairGain> g;
  for (const auto& p : pairs)
    g.push_back(p.gain(chosen));
  return g;
}
} // namespace

MeasuredSetting expected_measurement(const ModelOutput& out, const Setting& setting,
                                     const NoiseSpec& noise)
{
  MeasuredSetting ms;
  ms.setting = setting;
  ms.setting.variables.erase(noise.repetitions_column);
  const int R = tests_per_setting(setting, noise);
  for (const auto& [name, x] : out.scalars)
  {
    MeanMeasurement m;
    m.n = R;
    m.value = x.value;
    if (is_binomial(noise, name))
    {
      const double trials =
          static_cast<double>(whole_number(setting, noise.tubers_column, "tubers per test")) * R;
      m.uncertainty = binomial_standard_error(trials * std::clamp(x.value / 100, 0.0, 1.0), trials);
    }
    else
      m.uncertainty = noise.scalar_relative_error * std::abs(x.value) / std::sqrt(double(R));
    if (!(m.uncertainty > 0))
      throw InputError("design: observable '" + name + "' at setting (" + setting.label() +
                       ") would get zero uncertainty (value 0 or scalar relative error 0)");
    ms.means[name] = m;
  }
  const auto n = static_cast<std::size_t>(R) * static_cast<std::size_t>(noise.samples_per_test);
  for (const auto& [name, pool] : out.samples)
    if (pool.size() >= minimum_samples_per_setting && n >= minimum_samples_per_setting)
      ms.samples[name] = expected_samples(pool, n, noise.sample_relative_error);
  return ms;
}

Design propose_design(const MeasurementSet& data, const ModelCallback& model,
                      const std::vector<Hypothesis>& hypotheses, const std::vector<Setting>& grid,
                      const DesignOptions& o, const Overrides& fixed)
{
  if (hypotheses.size() < 2)
    throw InputError("design: needs at least two candidate effects to tell apart, got " +
                     std::to_string(hypotheses.size()));
  if (grid.empty())
    throw InputError("design: the grid of feasible settings is empty");
  Design d;
  d.hypotheses = hypotheses;
  // each hypothesis at the grid: the expected data if it were true
  std::vector<std::vector<ModelOutput>> at_grid;
  for (const Hypothesis& h : hypotheses)
  {
    at_grid.push_back(model(grid, hypothesis_overrides(fixed, h)));
    ++d.model_runs;
    if (at_grid.back().size() != grid.size())
      throw std::runtime_error("design: the model returned " +
                               std::to_string(at_grid.back().size()) + " outputs for " +
                               std::to_string(grid.size()) + " grid settings");
  }
  std::vector<PairProblem> pairs;
  for (std::size_t t = 0; t < hypotheses.size(); ++t)
    for (std::size_t w = 0; w < hypotheses.size(); ++w)
      if (t != w)
        pairs.push_back(pair_problem(data, model, hypotheses[t], at_grid[t], hypotheses[w], grid,
                                     o, fixed, d.model_runs));
  for (std::size_t g = 0; g < grid.size(); ++g)
  {
    GridPoint p;
    p.setting = grid[g];
    p.line = g + 1;
    p.alone = gains(pairs, {g});
    p.worst_gain_alone = worst(p.alone);
    d.grid.push_back(std::move(p));
  }
  // greedy: add the setting that raises the smallest gain over the pairs most
  std::set<std::size_t> chosen;
  while (chosen.size() < std::min(o.proposals, grid.size()))
  {
    std::size_t best = grid.size();
    double best_worst = -1;
    for (std::size_t g = 0; g < grid.size(); ++g)
    {
      if (chosen.count(g))
        continue;
      std::set<std::size_t> trial = chosen;
      trial.insert(g);
      const double w = worst(gains(pairs, trial));
      if (w > best_worst)
        best_worst = w, best = g;
    }
    chosen.insert(best);
    ProposedSetting ps;
    ps.grid_index = best;
    ps.cumulative = gains(pairs, chosen);
    ps.worst_gain = worst(ps.cumulative);
    d.proposed.push_back(std::move(ps));
  }
  return d;
}
} // namespace tuberflow::validate
