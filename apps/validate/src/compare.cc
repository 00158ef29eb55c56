#include "validate/compare.h"

#include "util/input_error.h"
#include "validate/measurement_csv.h"
#include "validate/statistics.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <sstream>
#include <tuple>

namespace tuberflow::validate
{
namespace
{
std::string known_keys(const ModelOutput& o, bool samples)
{
  std::string s;
  if (samples)
    for (const auto& [k, v] : o.samples)
      s += (s.empty() ? "" : ", ") + k;
  else
    for (const auto& [k, v] : o.scalars)
      s += (s.empty() ? "" : ", ") + k;
  return s.empty() ? "none" : s;
}

std::string fmt(double v)
{
  std::ostringstream o;
  o.precision(3);
  o << v;
  return o.str();
}
} // namespace

const char* to_string(Statistic s)
{
  switch (s)
  {
  case Statistic::value:
    return "value";
  case Statistic::mean:
    return "mean";
  case Statistic::std:
    return "std";
  case Statistic::median:
    return "median";
  case Statistic::spread:
    return "spread";
  }
  return "?";
}

namespace
{
/// The simulated spread widened by the known relative error eps of each measured sample,
///   s_eff = sqrt(s_sim^2 + eps^2 mean(x_sim^2)),  as Var(x (1 + eps z)) = Var(x) + eps^2 E[x^2].
double widened_spread(double s_sim, const std::vector<double>& sim, double eps)
{
  const double ns = static_cast<double>(sim.size());
  double mean_sq = 0;
  for (double x : sim)
    mean_sq += x * x / ns;
  return std::sqrt(s_sim * s_sim + eps * eps * mean_sq);
}

/// The pooled spread of two samples, sqrt(((n_a - 1) s_a^2 + (n_b - 1) s_b^2) / (n_a + n_b - 2)).
double pooled_spread(double s_a, std::size_t n_a, double s_b, std::size_t n_b)
{
  const double na = static_cast<double>(n_a), nb = static_cast<double>(n_b);
  return std::sqrt(((na - 1) * s_a * s_a + (nb - 1) * s_b * s_b) / (na + nb - 2));
}

/// Builds one Comparison: the residual terms, the distributions, the flags.
class Comparer
{
public:
  Comparer(const MeasurementSet& data, const CompareOptions& options, std::size_t fitted)
      : data_(data), o_(options)
  {
    c_.fitted_parameters = fitted;
  }
  void setting(std::size_t i, const ModelOutput& out)
  {
    const MeasuredSetting& ms = data_.settings[i];
    for (const auto& [obs, m] : ms.means)
      mean_term(i, obs, m, out);
    for (const auto& [obs, meas] : ms.samples)
      samples(i, obs, meas, out);
  }
  Comparison result();

private:
  void flag(std::size_t s, const std::string& obs, const std::string& why)
  {
    std::string& r = reasons_[{s, obs}];
    r += (r.empty() ? "" : "; ") + why;
  }
  void add(Residual r);
  void mean_term(std::size_t i, const std::string& obs, const MeanMeasurement& m,
                 const ModelOutput& out);
  void samples(std::size_t i, const std::string& obs, const std::vector<double>& meas,
               const ModelOutput& out);
  void std_term(const DistributionComparison& d);
  void moment_terms(const DistributionComparison& d);
  void robust_terms(const DistributionComparison& d);

  const MeasurementSet& data_;
  const CompareOptions& o_;
  Comparison c_;
  /// reasons per (setting, observable), in insertion order
  std::map<std::pair<std::size_t, std::string>, std::string> reasons_;
};

void Comparer::add(Residual r)
{
  r.sigma = std::hypot(r.measured_sigma, r.simulated_sigma);
  if (!(r.sigma > 0) || !std::isfinite(r.sigma))
  {
    flag(r.setting, r.observable,
         std::string("zero combined uncertainty of the ") + to_string(r.statistic) +
             ": term left out of chi^2");
    return;
  }
  r.r = (r.simulated - r.measured) / r.sigma;
  if (std::abs(r.r) > o_.residual_threshold)
    flag(r.setting, r.observable,
         "|r| = " + fmt(std::abs(r.r)) + " > " + fmt(o_.residual_threshold) + " (" +
             to_string(r.statistic) + ")");
  c_.residuals.push_back(std::move(r));
}

void Comparer::mean_term(std::size_t i, const std::string& obs, const MeanMeasurement& m,
                         const ModelOutput& out)
{
  const auto it = out.scalars.find(obs);
  if (it == out.scalars.end())
    throw InputError(data_.source + ":" + std::to_string(m.line) +
                     ": the model gives no scalar observable '" + obs + "' at setting (" +
                     data_.settings[i].setting.label() + "); it gives: " + known_keys(out, false));
  Residual r;
  r.setting = i;
  r.observable = obs;
  r.statistic = Statistic::value;
  r.measured = m.value;
  r.measured_sigma = m.uncertainty;
  r.simulated = it->second.value;
  r.simulated_sigma = it->second.standard_error;
  add(r);
}

void Comparer::samples(std::size_t i, const std::string& obs, const std::vector<double>& meas,
                       const ModelOutput& out)
{
  const auto it = out.samples.find(obs);
  if (it == out.samples.end())
    throw InputError(data_.source + ": the model gives no sample list '" + obs + "' at setting (" +
                     data_.settings[i].setting.label() + "); it gives: " + known_keys(out, true));
  const std::vector<double>& sim = it->second;
  for (const auto& [who, n] :
       {std::pair<const char*, std::size_t>{"the data have ", meas.size()},
        std::pair<const char*, std::size_t>{"the model produced ", sim.size()}})
    if (n < minimum_samples_per_setting)
      return flag(i, obs,
                  who + std::to_string(n) + " samples (needs >= " +
                      std::to_string(minimum_samples_per_setting) + "): left out of chi^2");
  DistributionComparison d;
  d.setting = i;
  d.observable = obs;
  d.n_measured = meas.size();
  d.n_simulated = sim.size();
  d.mean_measured = stats::mean(meas);
  d.std_measured = stats::sample_std(meas);
  d.mean_simulated = stats::mean(sim);
  d.std_simulated = stats::sample_std(sim);
  const auto ks = stats::ks_two_sample(meas, sim);
  d.ks_d = ks.d;
  d.ks_p = ks.p;
  d.w1 = stats::wasserstein1(meas, sim);
  d.measured = meas;
  d.simulated = sim;
  if (o_.robust_samples)
    robust_terms(d);
  else
    moment_terms(d);
  if (d.ks_p < o_.ks_p_threshold)
    flag(i, obs,
         "KS p = " + fmt(d.ks_p) + " < " + fmt(o_.ks_p_threshold) + " (D = " + fmt(d.ks_d) + ")");
  c_.distributions.push_back(std::move(d));
}

/// The mean's term, and the standard deviation's (std_term).
void Comparer::moment_terms(const DistributionComparison& d)
{
  const std::vector<double>& meas = d.measured;
  const std::vector<double>& sim = d.simulated;
  Residual rm;
  rm.setting = d.setting;
  rm.observable = d.observable;
  rm.statistic = Statistic::mean;
  rm.measured = d.mean_measured;
  rm.measured_sigma = d.std_measured / std::sqrt(static_cast<double>(meas.size()));
  rm.simulated = d.mean_simulated;
  rm.simulated_sigma = d.std_simulated / std::sqrt(static_cast<double>(sim.size()));
  add(rm);
  if (o_.compare_sample_std)
    std_term(d);
}

/// The median's and the robust scale's terms (compare.h). The simulated scale is widened by the
/// known error of each measured sample as in std_term; both standard errors use the pooled scale
/// of the two samples, for the reason given there.
void Comparer::robust_terms(const DistributionComparison& d)
{
  const std::vector<double>& meas = d.measured;
  const std::vector<double>& sim = d.simulated;
  const double sm = stats::mad_sigma(meas), ss = stats::mad_sigma(sim);
  const double s_eff = widened_spread(ss, sim, o_.sample_relative_error);
  const double s_pool = pooled_spread(sm, meas.size(), s_eff, sim.size());
  Residual rm;
  rm.setting = d.setting;
  rm.observable = d.observable;
  rm.statistic = Statistic::median;
  rm.measured = stats::median(meas);
  rm.measured_sigma = stats::std_error_of_median(s_pool, meas.size());
  rm.simulated = stats::median(sim);
  rm.simulated_sigma = stats::std_error_of_median(s_pool, sim.size());
  add(rm);
  if (!o_.compare_sample_std)
    return;
  Residual rs = rm;
  rs.statistic = Statistic::spread;
  rs.measured = sm;
  rs.measured_sigma = stats::std_error_of_mad_sigma(s_pool, meas.size());
  rs.simulated = s_eff;
  // delta method: d s_eff / d s_sim = s_sim / s_eff
  rs.simulated_sigma =
      stats::std_error_of_mad_sigma(s_pool, sim.size()) * (s_eff > 0 ? ss / s_eff : 1.0);
  add(rs);
}

/// The standard deviation's term, the simulated spread widened by the known measurement error of
/// each sample: s_eff = sqrt(s_sim^2 + e^2 mean(x_sim^2)).
void Comparer::std_term(const DistributionComparison& d)
{
  const std::vector<double>& meas = d.measured;
  const std::vector<double>& sim = d.simulated;
  const double s_eff = widened_spread(d.std_simulated, sim, o_.sample_relative_error);
  const double kappa = stats::pooled_kurtosis(meas, sim);
  // Both standard errors from the pooled spread (the best estimate of the common sigma if
  // the distributions agree), not each sample's own: weights 1/SE^2 that depend on the
  // measured s itself favour the settings where s came out low and bias a fit of the
  // spread downwards (Neyman's versus Pearson's chi^2).
  const double s_pool = pooled_spread(d.std_measured, meas.size(), s_eff, sim.size());
  Residual rs;
  rs.setting = d.setting;
  rs.observable = d.observable;
  rs.statistic = Statistic::std;
  rs.measured = d.std_measured;
  rs.measured_sigma = stats::std_error_of_std(s_pool, meas.size(), kappa);
  rs.simulated = s_eff;
  // delta method: d s_eff / d s_sim = s_sim / s_eff
  rs.simulated_sigma = stats::std_error_of_std(s_pool, sim.size(), kappa) *
                       (s_eff > 0 ? d.std_simulated / s_eff : 1.0);
  add(rs);
}

Comparison Comparer::result()
{
  std::map<std::string, ObservableChi2> per;
  for (const auto& r : c_.residuals)
  {
    auto& o = per[r.observable];
    o.observable = r.observable;
    o.kind = data_.observables.at(r.observable);
    o.chi2 += r.r * r.r;
    o.terms += 1;
    c_.chi2 += r.r * r.r;
  }
  for (auto& [name, o] : per)
  {
    o.p_value = stats::chi2_p_value(o.chi2, static_cast<double>(o.terms));
    c_.observables.push_back(o);
  }
  c_.terms = c_.residuals.size();
  c_.p_value = c_.dof() > 0 ? stats::chi2_p_value(c_.chi2, c_.dof()) : std::nan("");
  c_.passes = c_.p_value >= o_.pass_p_value;
  for (const auto& [key, why] : reasons_)
    c_.flags.push_back({key.first, key.second, why});
  return c_;
}
} // namespace

namespace
{
/// Residual::simulated_realisations of every term of c: the outputs of each realisation compared
/// alone (same data, same options), matched by term. Nothing when the outputs carry fewer than
/// 2 realisations or not the same number at every setting.
void attach_realisations(Comparison& c, const MeasurementSet& data,
                         const std::vector<ModelOutput>& outputs, const CompareOptions& options)
{
  const std::size_t R = outputs.empty() ? 0 : outputs.front().realisations.size();
  if (R < 2)
    return;
  for (const ModelOutput& o : outputs)
    if (o.realisations.size() != R)
      return;
  std::map<std::tuple<std::size_t, std::string, Statistic>, Residual*> term;
  for (Residual& t : c.residuals)
  {
    t.simulated_realisations.assign(R, std::numeric_limits<double>::quiet_NaN());
    term[{t.setting, t.observable, t.statistic}] = &t;
  }
  std::vector<ModelOutput> one(outputs.size());
  for (std::size_t r = 0; r < R; ++r)
  {
    for (std::size_t i = 0; i < outputs.size(); ++i)
      one[i] = outputs[i].realisations[r];
    Comparison cr;
    try
    {
      cr = compare(data, one, options);
    }
    catch (const InputError&)
    {
      // a realisation without a sample list the pooled run has (it produced none): its terms
      // stay NaN; the pooled comparison, which did not throw, is the one that counts
      continue;
    }
    for (const Residual& t : cr.residuals)
      if (const auto it = term.find({t.setting, t.observable, t.statistic}); it != term.end())
        it->second->simulated_realisations[r] = t.simulated;
  }
}
} // namespace

Comparison compare(const MeasurementSet& data, const std::vector<ModelOutput>& outputs,
                   const CompareOptions& options, std::size_t fitted_parameters)
{
  if (outputs.size() != data.settings.size())
    throw std::runtime_error("the model returned " + std::to_string(outputs.size()) +
                             " outputs for " + std::to_string(data.settings.size()) + " settings");
  Comparer c(data, options, fitted_parameters);
  for (std::size_t i = 0; i < data.settings.size(); ++i)
    c.setting(i, outputs[i]);
  Comparison result = c.result();
  attach_realisations(result, data, outputs, options);
  return result;
}

std::vector<ResidualTrend> residual_trends(const Comparison& c, const MeasurementSet& data)
{
  constexpr std::size_t min_points = 3;
  std::map<std::pair<std::string, Statistic>, std::vector<const Residual*>> groups;
  for (const auto& r : c.residuals)
    groups[{r.observable, r.statistic}].push_back(&r);
  std::vector<ResidualTrend> trends;
  for (const auto& [key, rs] : groups)
    for (const auto& var : data.variables)
    {
      if (rs.size() < min_points)
        continue;
      const double n = static_cast<double>(rs.size());
      double mx = 0, my = 0;
      for (const Residual* r : rs)
        mx += data.settings[r->setting].setting.get(var) / n, my += r->r / n;
      double sxx = 0, syy = 0, sxy = 0;
      for (const Residual* r : rs)
      {
        const double dx = data.settings[r->setting].setting.get(var) - mx, dy = r->r - my;
        sxx += dx * dx, syy += dy * dy, sxy += dx * dy;
      }
      if (!(sxx > 0 && syy > 0))
        continue;
      trends.push_back({key.first, key.second, var, sxy / std::sqrt(sxx * syy), rs.size()});
    }
  std::stable_sort(trends.begin(), trends.end(),
                   [](const ResidualTrend& a, const ResidualTrend& b)
                   { return std::abs(a.correlation) > std::abs(b.correlation); });
  return trends;
}

bool same_term(const Residual& a, const Residual& b)
{
  return a.setting == b.setting && a.statistic == b.statistic && a.observable == b.observable;
}

double paired_difference_variance(const Residual& a, const Residual& b)
{
  const std::size_t R = a.simulated_realisations.size();
  if (R < 2 || b.simulated_realisations.size() != R)
    return std::numeric_limits<double>::quiet_NaN();
  std::vector<double> d;
  for (std::size_t r = 0; r < R; ++r)
    if (const double x = a.simulated_realisations[r] - b.simulated_realisations[r];
        std::isfinite(x))
      d.push_back(x);
  if (d.size() < 2)
    return std::numeric_limits<double>::quiet_NaN();
  const double s = stats::sample_std(d);
  return s * s / static_cast<double>(d.size());
}

double chi2_change(const Comparison& from, const Comparison& to, std::size_t* common)
{
  bool identical = from.residuals.size() == to.residuals.size();
  for (std::size_t i = 0; identical && i < from.residuals.size(); ++i)
    identical = same_term(from.residuals[i], to.residuals[i]);
  if (identical)
  {
    if (common)
      *common = from.residuals.size();
    return to.chi2 - from.chi2;
  }
  // both lists are in term order (setting, then observable): match them by key
  std::map<std::tuple<std::size_t, std::string, Statistic>, double> r_from;
  for (const auto& r : from.residuals)
    r_from[{r.setting, r.observable, r.statistic}] = r.r;
  double a = 0, b = 0;
  std::size_t n = 0;
  for (const auto& r : to.residuals)
  {
    const auto it = r_from.find({r.setting, r.observable, r.statistic});
    if (it == r_from.end())
      continue;
    a += it->second * it->second;
    b += r.r * r.r;
    ++n;
  }
  if (common)
    *common = n;
  return b - a;
}

std::vector<ErrorBudget> error_budget(const Comparison& c)
{
  std::map<std::pair<std::string, Statistic>, ErrorBudget> per;
  std::map<std::pair<std::string, Statistic>, double> total;
  for (const auto& r : c.residuals)
  {
    ErrorBudget& b = per[{r.observable, r.statistic}];
    b.observable = r.observable;
    b.statistic = r.statistic;
    ++b.terms;
    b.rms_measured_sigma += r.measured_sigma * r.measured_sigma;
    b.rms_simulated_sigma += r.simulated_sigma * r.simulated_sigma;
    total[{r.observable, r.statistic}] += r.sigma * r.sigma;
  }
  std::vector<ErrorBudget> out;
  for (auto& [key, b] : per)
  {
    b.model_share = total[key] > 0 ? b.rms_simulated_sigma / total[key] : 0.0;
    b.rms_measured_sigma = std::sqrt(b.rms_measured_sigma / static_cast<double>(b.terms));
    b.rms_simulated_sigma = std::sqrt(b.rms_simulated_sigma / static_cast<double>(b.terms));
    out.push_back(b);
  }
  return out;
}

namespace
{
/// The delta >= 0 with sum d_i^2 / (sigma_i^2 + delta^2) = target (ModelFormError); 0 when the
/// sum at delta = 0 is already at or below the target. The sum falls monotonically in delta, so
/// bisection on [0, hi] with hi doubled until the sum is below the target.
double excess_sigma(const std::vector<std::pair<double, double>>& d_sigma, double target)
{
  auto q = [&](double delta)
  {
    double sum = 0;
    for (const auto& [d, sigma] : d_sigma)
      sum += d * d / (sigma * sigma + delta * delta);
    return sum;
  };
  if (!(target > 0) || q(0) <= target)
    return 0.0;
  double hi = 0;
  for (const auto& [d, sigma] : d_sigma)
    hi = std::max({hi, std::abs(d), sigma});
  while (q(hi) > target)
    hi *= 2;
  double lo = 0;
  for (int i = 0; i < 200 && hi - lo > 1e-12 * hi; ++i)
  {
    const double mid = 0.5 * (lo + hi);
    (q(mid) > target ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}
} // namespace

std::vector<ModelFormError> model_form_error(const Comparison& c, double level)
{
  std::map<std::pair<std::string, Statistic>, std::vector<std::pair<double, double>>> terms;
  for (const auto& r : c.residuals)
    terms[{r.observable, r.statistic}].push_back({r.simulated - r.measured, r.sigma});
  const double alpha = 1.0 - level;
  std::vector<ModelFormError> out;
  for (const auto& [key, d_sigma] : terms)
  {
    ModelFormError e;
    e.observable = key.first;
    e.statistic = key.second;
    e.terms = d_sigma.size();
    const double n = static_cast<double>(e.terms);
    for (const auto& [d, sigma] : d_sigma)
      e.chi2 += d * d / (sigma * sigma);
    e.delta = excess_sigma(d_sigma, n);
    e.lower = excess_sigma(d_sigma, stats::chi2_critical(0.5 * alpha, n));
    const double lower_critical = stats::chi2_critical(1.0 - 0.5 * alpha, n);
    e.upper = excess_sigma(d_sigma, lower_critical);
    e.below_chance = e.chi2 < lower_critical;
    out.push_back(e);
  }
  return out;
}

std::vector<double> residual_vector(const Comparison& c)
{
  std::vector<double> r;
  r.reserve(c.residuals.size());
  for (const auto& x : c.residuals)
    r.push_back(x.r);
  return r;
}
} // namespace tuberflow::validate
