#include "validate/calibrate.h"

#include "util/input_error.h"
#include "util/nelder_mead.h"
#include "validate/effect_problem.h"
#include "validate/measurement_csv.h"
#include "validate/statistics.h"

#include <algorithm>
#include <map>
#include <set>
#include <cmath>
#include <limits>

namespace tuberflow::validate
{
namespace
{
constexpr double nan = std::numeric_limits<double>::quiet_NaN();
/// A parameter within this fraction of its range from a bound counts as at the bound.
constexpr double bound_tolerance = 1e-9;
/// Damping floor for a parameter whose Jacobian column vanishes (no response).
constexpr double min_curvature = 1e-12;

bool at_bound(double v, double lo, double hi)
{
  const double tol = bound_tolerance * (hi - lo);
  return v <= lo + tol || v >= hi - tol;
}

/// Fills standard errors and covariance from the Jacobian at the optimum.
void uncertainties(EffectProblem& P, Calibration& cal, const CalibrateOptions& o)
{
  const std::vector<double> theta = cal.values();
  const Eigen::MatrixXd J = P.jacobian(theta, cal.final, o.central_differences);
  const Eigen::MatrixXd A = J.transpose() * J;
  const double dof = cal.final.dof();
  cal.error_scale = o.scale_errors_by_chi2 && dof > 0 ? std::max(1.0, cal.final.chi2 / dof) : 1.0;
  const auto k = A.rows();
  cal.covariance.assign(static_cast<std::size_t>(k),
                        std::vector<double>(static_cast<std::size_t>(k), nan));
  Eigen::FullPivLU<Eigen::MatrixXd> lu(A);
  if (lu.isInvertible())
  {
    const Eigen::MatrixXd C = lu.inverse() * cal.error_scale;
    for (Eigen::Index i = 0; i < k; ++i)
      for (Eigen::Index j = 0; j < k; ++j)
        cal.covariance[static_cast<std::size_t>(i)][static_cast<std::size_t>(j)] = C(i, j);
  }
  for (std::size_t j = 0; j < cal.parameters.size(); ++j)
  {
    const double var = cal.covariance[j][j];
    cal.parameters[j].standard_error = var >= 0 ? std::sqrt(var) : nan;
  }
}

/// The damped normal equations of one Levenberg-Marquardt iteration on the free parameters: a
/// parameter at a bound whose descent direction -g points outside stays put (active set).
struct DampedSystem
{
  std::vector<Eigen::Index> free;
  Eigen::MatrixXd Af;
  Eigen::VectorXd gf;
  double max_diag = 0;

  DampedSystem(const Eigen::MatrixXd& A, const Eigen::VectorXd& g, const std::vector<double>& theta,
               const std::vector<double>& lo, const std::vector<double>& hi)
  {
    for (std::size_t j = 0; j < theta.size(); ++j)
    {
      const auto jj = static_cast<Eigen::Index>(j);
      const bool pinned = (theta[j] <= lo[j] && g[jj] > 0) || (theta[j] >= hi[j] && g[jj] < 0);
      if (!pinned)
        free.push_back(jj);
    }
    const auto nf = static_cast<Eigen::Index>(free.size());
    Af.resize(nf, nf);
    gf.resize(nf);
    for (Eigen::Index a = 0; a < nf; ++a)
    {
      gf[a] = g[free[static_cast<std::size_t>(a)]];
      for (Eigen::Index b = 0; b < nf; ++b)
        Af(a, b) = A(free[static_cast<std::size_t>(a)], free[static_cast<std::size_t>(b)]);
    }
    if (nf > 0)
      max_diag = std::max(Af.diagonal().maxCoeff(), min_curvature);
  }
  /// (A_f + lambda D) d = -g_f, D = diag(A_f) floored; theta + d projected onto the bounds.
  std::vector<double> trial_point(const EffectProblem& P, const std::vector<double>& theta,
                                  double damping) const
  {
    const auto nf = static_cast<Eigen::Index>(free.size());
    Eigen::MatrixXd M = Af;
    for (Eigen::Index a = 0; a < nf; ++a)
      M(a, a) += damping * std::max(Af(a, a), min_curvature * max_diag);
    const Eigen::VectorXd d = M.ldlt().solve(-gf);
    std::vector<double> trial = theta;
    for (Eigen::Index a = 0; a < nf; ++a)
      trial[static_cast<std::size_t>(free[static_cast<std::size_t>(a)])] += d[a];
    return P.clamp(trial);
  }
};

/// Converged when even the (projected) Gauss-Newton step promises almost nothing: with
/// chi^2(theta + d) ~ |r + J d|^2 the predicted decrease is -(2 g.d + d.A d); no model run.
bool gauss_newton_converged(const EffectProblem& P, const DampedSystem& S,
                            const std::vector<double>& theta, const Eigen::VectorXd& g,
                            const Eigen::MatrixXd& A, double chi2, const CalibrateOptions& o)
{
  const std::vector<double> gn = S.trial_point(P, theta, o.min_lambda);
  Eigen::VectorXd d(static_cast<Eigen::Index>(theta.size()));
  for (std::size_t j = 0; j < theta.size(); ++j)
    d[static_cast<Eigen::Index>(j)] = gn[j] - theta[j];
  const double predicted = -(2 * g.dot(d) + d.dot(A * d));
  return predicted < std::max(o.chi2_relative_tolerance * chi2, o.chi2_absolute_tolerance);
}

/// One iteration's trial steps, raising lambda until chi^2 falls (over the terms both runs have:
/// a run that lost a sample term must not win by it). Returns whether a step was accepted; sets
/// cal.converged and the reason when the accepted step was small enough to stop.
bool lm_step(EffectProblem& P, Calibration& cal, const DampedSystem& S, std::vector<double>& theta,
             Comparison& c, double& lambda, int iteration, const CalibrateOptions& o)
{
  const std::size_t k = P.size();
  for (int rejected = 0; rejected <= o.max_rejected_steps && lambda <= o.max_lambda; ++rejected)
  {
    const std::vector<double> trial = S.trial_point(P, theta, lambda);
    if (trial == theta)
    {
      lambda *= o.lambda_factor;
      continue;
    }
    Comparison ct = P.evaluate(trial, k);
    const double change = chi2_change(c, ct);
    if (!(change < 0))
    {
      lambda *= o.lambda_factor;
      continue;
    }
    bool small_step = true;
    for (std::size_t j = 0; j < k; ++j)
      small_step =
          small_step && std::abs(trial[j] - theta[j]) <
                            o.step_tolerance * std::abs(P.effect().parameters[j].probe_step);
    const double decrease = -change;
    theta = trial;
    c = std::move(ct);
    lambda = std::max(lambda / o.lambda_factor, o.min_lambda);
    cal.history.push_back({iteration, c.chi2, lambda, theta, P.runs()});
    if (decrease < std::max(o.chi2_relative_tolerance * c.chi2, o.chi2_absolute_tolerance) ||
        small_step)
    {
      cal.converged = true;
      cal.stop_reason = small_step ? "step below step_tolerance of the probe steps"
                                   : "chi^2 decrease below the tolerance";
    }
    return true;
  }
  return false;
}

void levenberg_marquardt(EffectProblem& P, Calibration& cal, std::vector<double> theta,
                         const CalibrateOptions& o)
{
  const auto lo = P.lower(), hi = P.upper();
  Comparison c = cal.initial;
  double lambda = o.initial_lambda;
  for (int it = 1; it <= o.max_iterations; ++it)
  {
    const Eigen::MatrixXd J = P.jacobian(theta, c, o.central_differences);
    const Eigen::VectorXd r = to_eigen(residual_vector(c));
    const Eigen::VectorXd g = J.transpose() * r;
    const Eigen::MatrixXd A = J.transpose() * J;
    const DampedSystem S(A, g, theta, lo, hi);
    if (S.free.empty())
    {
      cal.converged = true;
      cal.stop_reason = "every parameter at a bound with chi^2 decreasing outwards";
      return;
    }
    if (gauss_newton_converged(P, S, theta, g, A, c.chi2, o))
    {
      cal.converged = true;
      cal.stop_reason = "predicted chi^2 decrease below the tolerance";
      cal.final = c;
      return;
    }
    const bool accepted = lm_step(P, cal, S, theta, c, lambda, it, o);
    cal.final = c;
    if (cal.converged)
      return;
    if (!accepted)
    {
      cal.converged = true;
      cal.stop_reason =
          "no step lowers chi^2 (max_rejected_steps or max_lambda reached): at the minimum";
      return;
    }
  }
  cal.final = c;
  cal.converged = false;
  cal.stop_reason = "max_iterations reached";
}

/// The fit by Nelder-Mead (util/nelder_mead.h) within the effect's bounds: the probe steps span
/// the initial simplex and are the units of its size.
void nelder_mead(EffectProblem& P, Calibration& cal, const std::vector<double>& theta, const CalibrateOptions& o)
{
  // The simplex compares every vertex with every other, so a pairwise chi^2 over common terms
  // (chi2_change) would not give an ordering; a vertex whose run lost sample terms is scored by
  // its chi^2 per term times the start's term count instead.
  const double n0 = static_cast<double>(cal.initial.terms);
  auto score = [&](const Comparison& c) {
    return c.terms == cal.initial.terms || c.terms == 0 ? c.chi2 : c.chi2 * n0 / static_cast<double>(c.terms);
  };
  std::map<std::vector<double>, Comparison> seen; // every vertex evaluated, by its point
  seen[P.clamp(theta)] = cal.initial;
  util::NelderMeadOptions nm;
  nm.lower = P.lower();
  nm.upper = P.upper();
  for (const auto& p : P.effect().parameters)
    nm.step.push_back(std::abs(p.probe_step)); // a simplex's size (the sign is the probe's)
  nm.scale = nm.step;
  nm.f_tolerance = o.simplex_chi2_tolerance;
  nm.size_tolerance = o.simplex_size_tolerance;
  nm.max_evaluations = o.max_evaluations - P.runs(); // o.max_evaluations counts the runs so far
  const util::NelderMeadResult r = util::nelder_mead(
      [&](const std::vector<double>& x) {
        Comparison& c = seen[x] = P.evaluate(x, P.size());
        return score(c);
      },
      theta, nm, score(cal.initial),
      [&](int iteration, const std::vector<double>& best, double) {
        cal.history.push_back({iteration, seen.at(best).chi2, 0.0, best, P.runs()});
      });
  cal.converged = r.converged;
  cal.stop_reason = r.converged ? "simplex collapsed within the tolerances" : "max_evaluations reached";
  cal.final = seen.at(r.x);
  for (std::size_t j = 0; j < r.x.size(); ++j)
    cal.parameters[j].value = r.x[j];
}
} // namespace

const char* to_string(CalibrationMethod m)
{
  return m == CalibrationMethod::levenberg_marquardt ? "levenberg-marquardt" : "nelder-mead";
}

CalibrationMethod parse_calibration_method(const std::string& s)
{
  if (s == "lm" || s == "levenberg-marquardt")
    return CalibrationMethod::levenberg_marquardt;
  if (s == "nm" || s == "nelder-mead")
    return CalibrationMethod::nelder_mead;
  throw InputError("calibration method '" + s + "': use lm (Levenberg-Marquardt) or nelder-mead");
}

std::string CalibratedParameter::value_text() const
{
  return options.empty() ? format_number(value) : option_text(key, options, value);
}

Overrides Calibration::overrides() const
{
  Overrides o;
  for (const auto& p : parameters)
    o.emplace_back(p.key, p.value);
  return o;
}

std::vector<double> Calibration::values() const
{
  std::vector<double> v;
  for (const auto& p : parameters)
    v.push_back(p.value);
  return v;
}

std::vector<std::vector<double>> Calibration::correlation() const
{
  const std::size_t k = covariance.size();
  std::vector<std::vector<double>> r(k, std::vector<double>(k));
  for (std::size_t i = 0; i < k; ++i)
    for (std::size_t j = 0; j < k; ++j)
    {
      const double v = covariance[i][i] * covariance[j][j];
      r[i][j] = v > 0 ? covariance[i][j] / std::sqrt(v) : std::numeric_limits<double>::quiet_NaN();
    }
  return r;
}

namespace
{
/// The fit of an effect whose parameters are all numeric.
Calibration calibrate_numeric(const MeasurementSet& data, const ModelCallback& model,
                              const Effect& effect, const std::vector<double>& initial,
                              const CalibrateOptions& options, const Overrides& fixed)
{
  EffectProblem P(data, model, effect, options.compare, fixed);
  Calibration cal;
  cal.effect = effect.name;
  cal.method = options.method;
  const std::vector<double> theta = P.clamp(initial);
  for (std::size_t j = 0; j < theta.size(); ++j)
  {
    const auto& p = effect.parameters[j];
    cal.parameters.push_back({p.key, theta[j], theta[j], nan, p.lower, p.upper, false, {}});
  }
  cal.initial = P.evaluate(theta, P.size());
  cal.final = cal.initial;
  cal.history.push_back({0, cal.initial.chi2, options.initial_lambda, theta, P.runs()});
  if (options.method == CalibrationMethod::levenberg_marquardt)
  {
    levenberg_marquardt(P, cal, theta, options);
    const auto& last = cal.history.back().values;
    for (std::size_t j = 0; j < theta.size(); ++j)
      cal.parameters[j].value = last[j];
  }
  else
  {
    cal.history.clear();
    nelder_mead(P, cal, theta, options);
  }
  for (auto& p : cal.parameters)
    p.at_bound = at_bound(p.value, p.lower, p.upper);
  uncertainties(P, cal, options);
  cal.model_runs = P.runs();
  return cal;
}

/// The comparison with `more` fitted parameters than it was made with (held choices count).
void count_fitted(Comparison& c, std::size_t more)
{
  c.fitted_parameters += more;
  c.p_value = c.dof() > 0 ? stats::chi2_p_value(c.chi2, c.dof()) : nan;
}

/// cal (of the numeric parameters of `effect`) with the selection parameters put back in their
/// places, held at their initial values: no standard error (NaN), NaN rows in the covariance.
void merge_held(Calibration& cal, const Effect& effect, const std::vector<double>& initial,
                const std::vector<bool>& held, std::size_t nheld)
{
  const std::size_t k = effect.parameters.size();
  std::vector<CalibratedParameter> params;
  std::vector<std::size_t> numeric; // position in cal of each numeric parameter of effect
  for (std::size_t j = 0, q = 0; j < k; ++j)
  {
    const EffectParameter& p = effect.parameters[j];
    if (held[j])
      params.push_back({p.key, initial[j], initial[j], nan, p.lower, p.upper, false, p.options});
    else
      params.push_back(cal.parameters[q]), numeric.push_back(j), ++q;
  }
  std::vector<std::vector<double>> cov(k, std::vector<double>(k, nan));
  for (std::size_t a = 0; a < numeric.size() && a < cal.covariance.size(); ++a)
    for (std::size_t b = 0; b < numeric.size(); ++b)
      cov[numeric[a]][numeric[b]] = cal.covariance[a][b];
  for (auto& h : cal.history)
  {
    std::vector<double> v = initial;
    for (std::size_t a = 0; a < numeric.size(); ++a)
      v[numeric[a]] = h.values[a];
    h.values = v;
  }
  cal.parameters = std::move(params);
  cal.covariance = std::move(cov);
  cal.effect = effect.name;
  count_fitted(cal.initial, nheld);
  count_fitted(cal.final, nheld);
}
} // namespace

Calibration calibrate(const MeasurementSet& data, const ModelCallback& model, const Effect& effect,
                      const std::vector<double>& initial, const CalibrateOptions& options,
                      const Overrides& fixed)
{
  if (initial.size() != effect.parameters.size())
    throw InputError("calibrate '" + effect.name + "': " + std::to_string(initial.size()) +
                     " initial values for " + std::to_string(effect.parameters.size()) +
                     " parameters");
  // A selection parameter (a switch) has no derivative: it is held at its initial choice (the
  // diagnosis picked it) and the numeric parameters are fitted with it fixed.
  Effect numeric = effect;
  numeric.parameters.clear();
  Overrides with_held = fixed;
  std::vector<double> numeric_initial;
  std::vector<bool> held;
  std::set<std::string> switches; // the keys of one switch are one choice in the dof
  for (std::size_t j = 0; j < effect.parameters.size(); ++j)
  {
    const EffectParameter& p = effect.parameters[j];
    held.push_back(p.is_selection());
    if (p.is_selection())
    {
      p.value_text(initial[j]); // an option number (throws otherwise)
      with_held.emplace_back(p.key, initial[j]);
      switches.insert(p.switch_name.empty() ? p.key : p.switch_name);
    }
    else
      numeric.parameters.push_back(p), numeric_initial.push_back(initial[j]);
  }
  const std::size_t nheld = switches.size();
  if (nheld == 0)
    return calibrate_numeric(data, model, effect, initial, options, fixed);
  Calibration cal;
  if (numeric.parameters.empty())
  {
    EffectProblem P(data, model, numeric, options.compare, with_held);
    cal.method = options.method;
    cal.initial = cal.final = P.evaluate({}, 0);
    cal.converged = true;
    cal.stop_reason = "nothing to fit: the choice is held";
    cal.history.push_back({0, cal.final.chi2, 0.0, {}, P.runs()});
    cal.model_runs = P.runs();
  }
  else
    cal = calibrate_numeric(data, model, numeric, numeric_initial, options, with_held);
  merge_held(cal, effect, initial, held, nheld);
  return cal;
}
} // namespace tuberflow::validate
