#include "validate/diagnose.h"

#include "util/command.h"
#include "validate/effect_problem.h"
#include "validate/statistics.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace tuberflow::validate
{
namespace
{
std::string fmt(double v, int prec = 3)
{
  std::ostringstream o;
  o.precision(prec);
  o << v;
  return o.str();
}

std::vector<double> add(const std::vector<double>& a, const std::vector<double>& d, double t)
{
  std::vector<double> x = a;
  for (std::size_t j = 0; j < x.size(); ++j)
    x[j] += t * d[j];
  return x;
}

std::vector<double> minus(const std::vector<double>& a, const std::vector<double>& b)
{
  std::vector<double> x = a;
  for (std::size_t j = 0; j < x.size(); ++j)
    x[j] -= b[j];
  return x;
}

/// (chi2_0 - chi2) / chi2_0, with round-off around 0 shown as 0.
double share(double chi2_0, double chi2)
{
  constexpr double round_off = 1e-12;
  const double s = chi2_0 > 0 ? (chi2_0 - chi2) / chi2_0 : 0;
  return std::abs(s) < round_off ? 0 : s;
}

/// Cosines between the candidates' linear_change vectors (0 where one is zero or the terms differ).
std::vector<std::vector<double>> signature_correlation(const std::vector<CandidateResult>& c)
{
  std::vector<std::vector<double>> r(c.size(), std::vector<double>(c.size(), 0.0));
  for (std::size_t i = 0; i < c.size(); ++i)
    for (std::size_t j = 0; j < c.size(); ++j)
    {
      const auto &a = c[i].linear_change, &b = c[j].linear_change;
      if (a.size() != b.size())
        continue;
      double ab = 0, aa = 0, bb = 0;
      for (std::size_t t = 0; t < a.size(); ++t)
        ab += a[t] * b[t], aa += a[t] * a[t], bb += b[t] * b[t];
      if (aa > 0 && bb > 0)
        r[i][j] = ab / std::sqrt(aa * bb);
    }
  return r;
}

std::vector<std::vector<double>> columns(const Eigen::MatrixXd& M)
{
  std::vector<std::vector<double>> c(static_cast<std::size_t>(M.cols()));
  for (Eigen::Index j = 0; j < M.cols(); ++j)
    c[static_cast<std::size_t>(j)].assign(M.col(j).data(), M.col(j).data() + M.rows());
  return c;
}

/// Step 1: the signature J_0 at the baseline (forward differences), with its physical response
/// and the terms a probe run lacked recorded in res.
Eigen::MatrixXd signature(EffectProblem& P, const std::vector<double>& theta0, const Comparison& c0,
                          CandidateResult& res)
{
  Eigen::MatrixXd response;
  Eigen::MatrixXd J0 = P.jacobian(theta0, c0, false, &response);
  res.signature_dropped_terms = P.dropped_terms();
  res.signature_noise = P.column_noise();
  res.signature = columns(J0);
  res.response = columns(response);
  return J0;
}

/// A switch (a selection key): no derivative, no linear fit. Each alternative option is run;
/// the best (lowest chi^2 change over the common terms) is the candidate's confirmed point and
/// its own prediction (linear = confirmed). Its signature is the change of the normalised
/// residuals, (sim_alt - sim_0) / sigma, the response the change in the observables' units.
/// The criteria count the choice as one parameter (k = 1): it is selected by the data like a
/// fitted value. Nuisance parameters stay at the baseline's fitted values (not refitted).
CandidateResult evaluate_switch(EffectProblem& P, CandidateResult res, const Comparison& c0)
{
  const double N = static_cast<double>(c0.terms), k = 1;
  std::vector<double> best_x;
  Comparison best;
  for (const std::vector<double>& x : P.effect().switch_configurations())
  {
    Comparison c = P.evaluate(x, 1);
    if (best_x.empty() || chi2_change(best, c) < 0)
      best = std::move(c), best_x = x;
  }
  Eigen::VectorXd change(static_cast<Eigen::Index>(c0.residuals.size()));
  std::vector<double> response(c0.residuals.size(), 0.0);
  double noise = 0; // the share of |change|^2 that the model's scatter adds (NaN: not known)
  bool noise_known = false;
  for (std::size_t i = 0; i < c0.residuals.size(); ++i)
  {
    const Residual& t = c0.residuals[i];
    double d = 0; // a term the alternative's run lacks carries no signature
    for (const Residual& u : best.residuals)
      if (same_term(u, t))
      {
        d = u.simulated - t.simulated;
        if (const double v = paired_difference_variance(u, t); std::isfinite(v))
          noise += v / (t.sigma * t.sigma), noise_known = true;
      }
    response[i] = d;
    change[static_cast<Eigen::Index>(i)] = d / t.sigma;
  }
  res.signature_noise.assign(P.size(), 0.0);
  res.signature_noise.front() = noise_known ? noise : std::numeric_limits<double>::quiet_NaN();
  res.response = {response};
  res.signature = {std::vector<double>(change.data(), change.data() + change.size())};
  for (std::size_t j = 1; j < P.size(); ++j) // further keys, nuisances: no column of their own
    res.signature.emplace_back(c0.residuals.size(), 0.0), res.response.emplace_back(c0.residuals.size(), 0.0);
  res.linear_change = res.signature.front();
  const double delta = chi2_change(c0, best);
  res.linear_values = res.confirmed_values = best_x;
  res.linear_chi2 = res.confirmed_chi2 = best.chi2;
  res.linear_explained_share = res.explained_share = share(c0.chi2, c0.chi2 + delta);
  res.linear_delta_aic = res.delta_aic = delta + 2 * k;
  res.linear_delta_bic = res.delta_bic = delta + k * std::log(N);
  res.confirmed_p_value = best.p_value;
  res.confirmed = std::move(best);
  res.confirm_runs = P.runs();
  res.model_runs = P.runs();
  return res;
}

CandidateResult evaluate_candidate(const MeasurementSet& data, const ModelCallback& model,
                                   const Effect& effect, const Comparison& c0,
                                   const DiagnoseOptions& o, const Overrides& fixed)
{
  EffectProblem P(data, model, effect, o.compare, fixed);
  CandidateResult res;
  res.effect = effect;
  res.k = P.size();
  // the criteria count the effect's own parameters; its nuisances were fitted in c0 too
  const double N = static_cast<double>(c0.terms),
               k = static_cast<double>(res.k - effect.nuisance_parameters);
  const auto lo = P.lower(), hi = P.upper();
  const std::vector<double> theta0 = P.baseline();

  const Eigen::MatrixXd J0 = signature(P, theta0, c0, res); // 1.

  // 2. linearised bounded weighted least squares
  const Eigen::VectorXd r0 = to_eigen(residual_vector(c0));
  double chi2_lin = 0;
  const auto d = bounded_least_squares(J0, r0, minus(lo, theta0), minus(hi, theta0), &chi2_lin);
  res.linear_values = add(theta0, d, 1);
  res.linear_change = columns(J0 * to_eigen(d)).front();
  res.linear_chi2 = chi2_lin;
  res.linear_explained_share = share(c0.chi2, chi2_lin);
  res.linear_delta_aic = chi2_lin - c0.chi2 + 2 * k;
  res.linear_delta_bic = chi2_lin - c0.chi2 + k * std::log(N);

  // 3. confirm by rerunning; backtrack while worse than the baseline
  const int runs_before = P.runs();
  std::vector<double> best_x = res.linear_values;
  Comparison best = P.evaluate(best_x, res.k);
  double t = 1;
  // chi^2 differences are taken over the terms both runs have (chi2_change): a run whose sample
  // list fell below the minimum at some setting must not look better for the terms it lost
  for (int b = 0; b < o.backtracking_steps && chi2_change(c0, best) > 0; ++b)
  {
    t /= 2;
    std::vector<double> x = add(theta0, d, t);
    Comparison c = P.evaluate(x, res.k);
    if (chi2_change(best, c) < 0)
      best = std::move(c), best_x = x;
  }
  // the linear prediction at the point kept; refine while the rerun disagrees with it
  double predicted = (r0 + J0 * to_eigen(minus(best_x, theta0))).squaredNorm();
  for (int s = 0; s < o.refinement_steps &&
                  std::abs(c0.chi2 + chi2_change(c0, best) - predicted) > o.linearisation_tolerance;
       ++s)
  {
    const Eigen::MatrixXd J = P.jacobian(best_x, best, false);
    const Eigen::VectorXd r = to_eigen(residual_vector(best));
    double next_prediction = 0;
    const auto ds =
        bounded_least_squares(J, r, minus(lo, best_x), minus(hi, best_x), &next_prediction);
    const std::vector<double> x = add(best_x, ds, 1);
    if (x == best_x)
      break;
    Comparison c = P.evaluate(x, res.k);
    if (!(chi2_change(best, c) < 0))
      break;
    // the new prediction is relative to best's terms; carry it over to c0's
    predicted = next_prediction + (c0.chi2 + chi2_change(c0, best) - best.chi2);
    best = std::move(c);
    best_x = x;
  }
  res.confirm_runs = P.runs() - runs_before;
  res.confirmed_values = best_x;
  res.confirmed_chi2 = best.chi2;
  res.confirmed_p_value = best.p_value;
  const double change = chi2_change(c0, best);
  res.explained_share = share(c0.chi2, c0.chi2 + change);
  res.delta_aic = change + 2 * k;
  res.delta_bic = change + k * std::log(N);
  res.confirmed = std::move(best);
  res.model_runs = P.runs();
  return res;
}
/// The candidate's result: a switch's (evaluate_switch) or a numeric effect's.
CandidateResult candidate_result(const MeasurementSet& data, const ModelCallback& model,
                                 const Effect& effect, const Comparison& c0,
                                 const DiagnoseOptions& o, const Overrides& fixed)
{
  if (!effect.is_switch())
    return evaluate_candidate(data, model, effect, c0, o, fixed);
  EffectProblem P(data, model, effect, o.compare, fixed);
  CandidateResult res;
  res.effect = effect;
  res.k = P.size();
  return evaluate_switch(P, std::move(res), c0);
}
} // namespace

const char* to_string(Verdict v)
{
  switch (v)
  {
  case Verdict::nothing_missing:
    return "nothing_missing";
  case Verdict::effect_found:
    return "effect_found";
  case Verdict::ambiguous:
    return "ambiguous";
  case Verdict::no_candidate:
    return "no_candidate";
  }
  return "?";
}

Overrides CandidateResult::overrides(const std::vector<double>& values) const
{
  Overrides o;
  for (std::size_t j = 0; j < effect.parameters.size(); ++j)
    o.emplace_back(effect.parameters[j].key, values[j]);
  return o;
}

namespace
{
/// "; smallest changes these data detect (80 % power): a +-0.02, b +-0.3 (more than its range
/// 0.2)", over the candidates' own parameters.
std::string detectable_text(const Diagnosis& d, const DiagnoseOptions& o)
{
  std::string t;
  for (const CandidateResult& c : d.candidates)
  {
    // the effect's own parameters; its nuisances (--nuisance) are not a physical change
    const std::size_t own = c.effect.parameters.size() - c.effect.nuisance_parameters;
    if (c.effect.is_switch())
    {
      // a switch has no size to shrink: does its own change reach the non-centrality?
      std::string choice;
      for (std::size_t j = 0; j < own; ++j)
        choice += (j ? ", " : "") + c.effect.parameters[j].value_text(c.confirmed_values[j]);
      t += (t.empty() ? "" : ", ") + c.effect.name + " (" + choice + ") " +
           (c.switch_detectable ? "would be detected" : "would not be detected") + " (shift " +
           fmt(c.switch_shift, 2) +
           (!c.probe_unresolved.empty() && c.probe_unresolved.front()
                ? ": not resolved, its change is within the model's own scatter"
                : "") +
           ")";
      continue;
    }
    for (std::size_t j = 0; j < own && j < c.detectable_change.size(); ++j)
    {
      const EffectParameter& p = c.effect.parameters[j];
      const double delta = c.detectable_change[j];
      t += (t.empty() ? "" : ", ") + c.effect.name +
           (own > 1 ? "[" + p.key + "]" : "") + " +-" + fmt(delta, 2);
      if (j < c.probe_unresolved.size() && c.probe_unresolved[j])
        t += " (not resolved: its probe's change is within the model's own scatter; more "
             "realisations or a larger probe step)";
      else if (!(delta <= p.upper - p.lower))
        t += " (more than its range " + fmt(p.upper - p.lower, 2) + ")";
    }
  }
  if (t.empty())
    return t;
  return "; smallest changes these data detect (" + fmt(100 * o.power, 2) + " % power): " + t;
}
} // namespace

namespace
{
/// "; not evaluated, the verdict holds without it (a model run failed): NAME (ERROR); ..." or "".
std::string failed_text(const Diagnosis& d)
{
  std::string t;
  for (const FailedCandidate& f : d.failed)
    t += (t.empty() ? "" : "; ") + f.effect.name + " (" + f.error + ")";
  return t.empty() ? t
                   : "; not evaluated, the verdict holds without " +
                         std::string(d.failed.size() == 1 ? "it" : "them") +
                         " (a model run failed): " + t;
}

/// The power statement of one candidate at the non-centrality lambda the test needs (diagnose.h:
/// CandidateResult::detectable_change, switch_shift). The squared signature is corrected for the
/// part the model's scatter adds to it, E|J_obs|^2 = |J|^2 + noise, where that is known.
void state_power(CandidateResult& c, double lambda)
{
  c.probe_unresolved.assign(c.signature.size(), false);
  for (std::size_t j = 0; j < c.signature.size(); ++j)
  {
    double norm2 = 0;
    for (double x : c.signature[j])
      norm2 += x * x;
    const double noise = j < c.signature_noise.size() && std::isfinite(c.signature_noise[j])
                             ? c.signature_noise[j]
                             : 0.0;
    const double signal = norm2 - noise;
    c.probe_unresolved[j] = norm2 > 0 && !(signal > 0);
    if (c.effect.is_switch() && j == 0)
    {
      c.switch_shift = std::max(signal, 0.0);
      c.switch_detectable = c.switch_shift >= lambda;
    }
    c.detectable_change.push_back(signal > 0 ? std::sqrt(lambda / signal)
                                             : std::numeric_limits<double>::infinity());
  }
}

/// The verdict rules of diagnose.h over the ranked candidates.
void decide_ranked(Diagnosis& d, const DiagnoseOptions& o)
{
  const Comparison& c0 = d.baseline;
  const std::string base = "chi2/dof " + fmt(c0.chi2_per_dof()) + " (p = " + fmt(c0.p_value) + ")";
  // The threshold applies to the criterion the candidates are ranked by (BIC or AIC).
  const std::string crit = d.ranking == Criterion::bic ? "BIC" : "AIC";
  for (auto& c : d.candidates)
    c.explains = c.criterion(d.ranking) <= -o.significant_delta_bic &&
                 c.confirmed_p_value >= o.compare.fail_p_value;
  if (c0.p_value >= o.compare.pass_p_value)
  {
    d.verdict = Verdict::nothing_missing;
    d.message =
        "nothing is missing: the baseline passes, " + base + " >= " + fmt(o.compare.pass_p_value) +
        detectable_text(d, o);
    return;
  }
  if (d.candidates.empty())
  {
    d.verdict = Verdict::no_candidate;
    d.message = std::string("no candidate explains the residual: ") +
                (d.failed.empty() ? "the catalogue is empty" : "none could be evaluated") +
                "; baseline " + base;
    return;
  }
  const CandidateResult& best = d.candidates.front();
  const std::string best_text =
      best.effect.name + " (chi2/dof " + fmt(best.confirmed.chi2_per_dof()) +
      ", p = " + fmt(best.confirmed_p_value) + ", d" + crit + " = " +
      fmt(best.criterion(d.ranking)) + ")";
  if (!best.explains)
  {
    d.verdict = Verdict::no_candidate;
    if (best.criterion(d.ranking) > -o.significant_delta_bic)
      d.message = "no candidate explains the residual: none lowers " + crit + " by " +
                  fmt(o.significant_delta_bic) + " or more; best " + best_text + "; baseline " +
                  base;
    else
      d.message = "no candidate explains the residual: the best, " + best_text +
                  ", still fails (p < " + fmt(o.compare.fail_p_value) + "); baseline " + base;
    return;
  }
  if (d.candidates.size() > 1)
  {
    const CandidateResult& second = d.candidates[1];
    if (second.explains &&
        second.criterion(d.ranking) - best.criterion(d.ranking) < o.ambiguity_delta_bic)
    {
      d.verdict = Verdict::ambiguous;
      const double corr =
          d.signature_correlation.size() > 1 ? d.signature_correlation[0][1] : 0.0;
      d.message = "ambiguous: " + best.effect.name + " and " + second.effect.name +
                  " explain the residual equally well (" + crit + " " +
                  fmt(best.criterion(d.ranking)) + " and " + fmt(second.criterion(d.ranking)) +
                  ", within " + fmt(o.ambiguity_delta_bic) + "; signature correlation " +
                  fmt(corr, 2) +
                  "); more or other settings are needed to tell them apart; baseline " + base;
      return;
    }
  }
  d.verdict = Verdict::effect_found;
  d.message = "effect found: " + best_text + "; baseline " + base;
}
} // namespace

void decide(Diagnosis& d, const DiagnoseOptions& o)
{
  decide_ranked(d, o);
  d.message += failed_text(d);
}

Diagnosis diagnose(const MeasurementSet& data, const ModelCallback& model,
                   const EffectCatalogue& catalogue, const Comparison& baseline,
                   const DiagnoseOptions& options, const Overrides& fixed)
{
  check_catalogue(catalogue);
  Diagnosis d;
  d.baseline = baseline;
  d.ranking = options.ranking;
  // counts every run, also those of a candidate that failed part way
  const ModelCallback counted = [&](const std::vector<Setting>& s, const Overrides& o)
  {
    ++d.model_runs;
    return model(s, o);
  };
  for (const Effect& e : catalogue)
  {
    try
    {
      d.candidates.push_back(candidate_result(data, counted, e, baseline, options, fixed));
    }
    catch (const apps::RunInterrupted&)
    {
      throw; // stopped by a signal: the whole diagnosis ends
    }
    catch (const std::runtime_error& err)
    {
      // thrown on every rank together (DistributedModel), so every rank goes on alike
      d.failed.push_back({e, err.what()});
    }
  }
  const double lambda =
      stats::noncentrality_for_power(baseline.dof(), options.compare.pass_p_value, options.power);
  for (CandidateResult& c : d.candidates)
    state_power(c, lambda);
  std::stable_sort(d.candidates.begin(), d.candidates.end(),
                   [&](const CandidateResult& a, const CandidateResult& b)
                   { return a.criterion(options.ranking) < b.criterion(options.ranking); });
  d.signature_correlation = signature_correlation(d.candidates);
  decide(d, options);
  return d;
}
} // namespace tuberflow::validate
