#include "validate/effect_problem.h"

#include "util/input_error.h"
#include "validate/measurement_csv.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>

namespace tuberflow::validate
{
namespace
{
/// Feasibility slack of the bounded solver, relative to the width of the box.
constexpr double feasibility_slack = 1e-12;

/// The term of c that matches each term of `at` (nullptr where c lacks it: a sample list that
/// has too few samples in that run).
std::vector<const Residual*> matching_terms(const Comparison& at, const Comparison& c)
{
  std::vector<const Residual*> m(at.residuals.size(), nullptr);
  std::size_t j = 0; // both lists are in the same term order; c may lack or add terms
  for (std::size_t i = 0; i < at.residuals.size(); ++i)
  {
    const Residual& t = at.residuals[i];
    if (j < c.residuals.size() && same_term(c.residuals[j], t))
      m[i] = &c.residuals[j++];
    else
      for (std::size_t q = 0; q < c.residuals.size(); ++q)
        if (same_term(c.residuals[q], t))
        {
          m[i] = &c.residuals[q];
          j = q + 1;
          break;
        }
  }
  return m;
}

/// The simulated statistic of the matched terms; NaN where a term is missing.
Eigen::VectorXd simulated(const std::vector<const Residual*>& terms)
{
  Eigen::VectorXd s(static_cast<Eigen::Index>(terms.size()));
  for (std::size_t i = 0; i < terms.size(); ++i)
    s[static_cast<Eigen::Index>(i)] =
        terms[i] ? terms[i]->simulated : std::numeric_limits<double>::quiet_NaN();
  return s;
}

} // namespace

Eigen::VectorXd to_eigen(const std::vector<double>& v)
{
  return Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
}

std::pair<double, double> probe_points(const EffectParameter& p, double t, bool central)
{
  const double h = std::abs(p.probe_step);
  if (central && t - h >= p.lower && t + h <= p.upper)
    return {t - h, t + h};
  // the one-sided probe: toward the step's sign, else the other way, else the farther bound
  const double forward = t + p.probe_step, backward = t - p.probe_step;
  for (const double x : {forward, backward})
    if (x >= p.lower && x <= p.upper)
      return {std::min(t, x), std::max(t, x)};
  if (p.upper - t >= t - p.lower)
    return {t, p.upper};
  return {p.lower, t};
}

EffectProblem::EffectProblem(const MeasurementSet& data, const ModelCallback& model,
                             const Effect& effect, const CompareOptions& options, Overrides fixed)
    : data_(data), model_(model), effect_(effect), options_(options), fixed_(std::move(fixed)),
      settings_(data.setting_list())
{
}

std::vector<double> EffectProblem::baseline() const
{
  std::vector<double> v;
  for (const auto& p : effect_.parameters)
    v.push_back(p.baseline);
  return v;
}
std::vector<double> EffectProblem::lower() const
{
  std::vector<double> v;
  for (const auto& p : effect_.parameters)
    v.push_back(p.lower);
  return v;
}
std::vector<double> EffectProblem::upper() const
{
  std::vector<double> v;
  for (const auto& p : effect_.parameters)
    v.push_back(p.upper);
  return v;
}
std::vector<double> EffectProblem::clamp(std::vector<double> theta) const
{
  for (std::size_t j = 0; j < theta.size(); ++j)
    theta[j] = std::clamp(theta[j], effect_.parameters[j].lower, effect_.parameters[j].upper);
  return theta;
}

Overrides EffectProblem::overrides(const std::vector<double>& theta) const
{
  if (theta.size() != size())
    throw std::logic_error("EffectProblem: parameter vector of the wrong size");
  Overrides o = fixed_;
  for (std::size_t j = 0; j < theta.size(); ++j)
    o.emplace_back(effect_.parameters[j].key, theta[j]);
  return o;
}

Comparison EffectProblem::evaluate(const std::vector<double>& theta, std::size_t fitted)
{
  ++runs_;
  return compare(data_, model_(settings_, overrides(theta)), options_, fitted);
}

Eigen::MatrixXd EffectProblem::jacobian(const std::vector<double>& theta, const Comparison& at,
                                        bool central, Eigen::MatrixXd* response)
{
  const auto n = static_cast<Eigen::Index>(at.residuals.size());
  const auto k = static_cast<Eigen::Index>(size());
  Eigen::MatrixXd J(n, k);
  // per term and column: the variance of J_ij from the model's scatter (NaN: not known)
  Eigen::MatrixXd noise = Eigen::MatrixXd::Constant(n, k, std::numeric_limits<double>::quiet_NaN());
  if (response)
    response->resize(n, k);
  Eigen::VectorXd sigma(n);
  for (Eigen::Index i = 0; i < n; ++i)
    sigma[i] = at.residuals[static_cast<std::size_t>(i)].sigma;
  const std::vector<const Residual*> terms0 = matching_terms(at, at);

  for (Eigen::Index j = 0; j < k; ++j)
  {
    const EffectParameter& p = effect_.parameters[static_cast<std::size_t>(j)];
    if (p.is_selection()) // a choice has no derivative: a fit leaves it where it is
    {
      J.col(j).setZero();
      noise.col(j).setZero();
      if (response)
        response->col(j).setZero();
      continue;
    }
    const auto [lo, hi] = probe_points(p, theta[static_cast<std::size_t>(j)], central);
    auto run_at = [&](double v)
    {
      std::vector<double> th = theta;
      th[static_cast<std::size_t>(j)] = v;
      return evaluate(th, 0);
    };
    const double t = theta[static_cast<std::size_t>(j)];
    const Comparison c_hi = hi == t ? Comparison{} : run_at(hi);
    const Comparison c_lo = lo == t ? Comparison{} : run_at(lo);
    const auto terms_hi = hi == t ? terms0 : matching_terms(at, c_hi);
    const auto terms_lo = lo == t ? terms0 : matching_terms(at, c_lo);
    const Eigen::VectorXd d = (simulated(terms_hi) - simulated(terms_lo)) / (hi - lo);
    J.col(j) = d.cwiseQuotient(sigma);
    if (response)
      response->col(j) = d;
    for (Eigen::Index i = 0; i < n; ++i)
      if (const Residual* a = terms_hi[static_cast<std::size_t>(i)],
          *b = terms_lo[static_cast<std::size_t>(i)];
          a && b)
        noise(i, j) =
            paired_difference_variance(*a, *b) / ((hi - lo) * (hi - lo) * sigma[i] * sigma[i]);
  }
  // A term that some run of this Jacobian lacks (its sample list fell below the minimum) is
  // dropped from the whole Jacobian: its row is zero in every column, so it adds only the
  // constant r_i^2 to |r + J d|^2 and steers no step, and it carries no information into J^T J.
  dropped_terms_ = 0;
  for (Eigen::Index i = 0; i < n; ++i)
    if (!J.row(i).allFinite())
    {
      J.row(i).setZero();
      noise.row(i).setZero();
      if (response)
        response->row(i).setZero();
      ++dropped_terms_;
    }
  column_noise_.assign(static_cast<std::size_t>(k), std::numeric_limits<double>::quiet_NaN());
  for (Eigen::Index j = 0; j < k; ++j)
  {
    double sum = 0;
    bool known = false; // terms without realisations count no noise
    for (Eigen::Index i = 0; i < n; ++i)
      if (std::isfinite(noise(i, j)))
        sum += noise(i, j), known = true;
    if (known)
      column_noise_[static_cast<std::size_t>(j)] = sum;
  }
  return J;
}

std::vector<double> bounded_least_squares(const Eigen::MatrixXd& J, const Eigen::VectorXd& r,
                                          const std::vector<double>& lo,
                                          const std::vector<double>& hi, double* chi2)
{
  const std::size_t k = static_cast<std::size_t>(J.cols());
  if (k > max_bounded_lsq_parameters)
    throw InputError("an effect with " + std::to_string(k) +
                     " parameters: the bounded fit "
                     "handles at most " +
                     std::to_string(max_bounded_lsq_parameters));
  std::size_t faces = 1;
  for (std::size_t j = 0; j < k; ++j)
    faces *= 3;
  double best = std::numeric_limits<double>::infinity();
  std::vector<double> best_d(k, 0.0);
  std::vector<int> state(k); // 0 free, 1 at lower, 2 at upper
  for (std::size_t f = 0; f < faces; ++f)
  {
    std::size_t code = f;
    std::vector<Eigen::Index> free;
    Eigen::VectorXd d = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(k));
    for (std::size_t j = 0; j < k; ++j)
    {
      state[j] = static_cast<int>(code % 3);
      code /= 3;
      if (state[j] == 0)
        free.push_back(static_cast<Eigen::Index>(j));
      else
        d[static_cast<Eigen::Index>(j)] = state[j] == 1 ? lo[j] : hi[j];
    }
    const Eigen::VectorXd rf = r + J * d;
    if (!free.empty())
    {
      Eigen::MatrixXd Jf(J.rows(), static_cast<Eigen::Index>(free.size()));
      for (std::size_t q = 0; q < free.size(); ++q)
        Jf.col(static_cast<Eigen::Index>(q)) = J.col(free[q]);
      const Eigen::VectorXd x = Jf.completeOrthogonalDecomposition().solve(-rf);
      bool feasible = true;
      for (std::size_t q = 0; q < free.size(); ++q)
      {
        const auto j = static_cast<std::size_t>(free[q]);
        const double slack = feasibility_slack * (hi[j] - lo[j]);
        feasible = feasible && x[static_cast<Eigen::Index>(q)] >= lo[j] - slack &&
                   x[static_cast<Eigen::Index>(q)] <= hi[j] + slack;
        d[free[q]] = std::clamp(x[static_cast<Eigen::Index>(q)], lo[j], hi[j]);
      }
      if (!feasible)
        continue;
    }
    const double c = (r + J * d).squaredNorm();
    if (c < best)
    {
      best = c;
      best_d.assign(d.data(), d.data() + d.size());
    }
  }
  // a zero column (a selection parameter, a parameter the data do not see) changes nothing: the
  // minimum-norm solution leaves it at 0, whichever face happened to be found first
  for (std::size_t j = 0; j < k; ++j)
    if (J.col(static_cast<Eigen::Index>(j)).isZero(0.0))
      best_d[j] = 0;
  if (chi2)
    *chi2 = best;
  return best_d;
}
} // namespace tuberflow::validate
