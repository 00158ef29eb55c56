#pragma once
// The fitting problem of one candidate effect: parameter vector theta -> model run -> normalised
// residuals r(theta), and its finite-difference Jacobian. Shared by diagnose and calibrate.
#include "validate/compare.h"
#include "validate/validation.h"

#include <Eigen/Dense>

#include <utility>
#include <vector>

namespace tuberflow::validate
{
class EffectProblem
{
public:
  /// fixed: overrides applied in every run before the effect's own parameters. data must
  /// outlive the problem.
  EffectProblem(const MeasurementSet& data, const ModelCallback& model, const Effect& effect,
                const CompareOptions& options, Overrides fixed = {});

  std::size_t size() const { return effect_.parameters.size(); }
  const Effect& effect() const { return effect_; }
  std::vector<double> baseline() const;
  std::vector<double> lower() const;
  std::vector<double> upper() const;
  std::vector<double> clamp(std::vector<double> theta) const;

  /// fixed overrides + (key, theta_j) for every parameter.
  Overrides overrides(const std::vector<double>& theta) const;
  /// Runs the model at theta and compares (fitted_parameters sets the degrees of freedom).
  Comparison evaluate(const std::vector<double>& theta, std::size_t fitted_parameters);

  /// Jacobian J_ij = d r_i / d theta_j of the normalised residuals at theta with the combined
  /// sigma_i frozen at `at` (the comparison at theta): Gauss-Newton on chi^2 = |r|^2 with
  /// iteratively re-weighted sigma. Finite differences with the parameters' probe steps,
  ///   central: (sim(theta + h e_j) - sim(theta - h e_j)) / (2 h sigma_i)   (2 runs per column)
  ///   forward: (sim(theta + h e_j) - sim(theta)) / (h sigma_i)            (1 run per column)
  /// falling back to one-sided differences at a bound. response (optional) receives the
  /// derivatives of the simulated statistics in physical units, d sim_i / d theta_j.
  /// The rows are the terms of `at`, matched by (setting, observable, statistic) in every probe
  /// run. A term that any run of this Jacobian lacks (a sample list with fewer than
  /// minimum_samples_per_setting samples there) is dropped from the Jacobian: its row is zero in
  /// every column (see dropped_terms()); terms a probe run has beyond `at` are ignored. The
  /// column of a selection parameter (a switch) is zero, without a run: a choice has no
  /// derivative, so Gauss-Newton steps and bounded least squares leave it where it is.
  Eigen::MatrixXd jacobian(const std::vector<double>& theta, const Comparison& at, bool central,
                           Eigen::MatrixXd* response = nullptr);

  /// Per column of the last Jacobian: the expected |J_j|^2 that the model's own scatter adds,
  /// sum_i Var(a_i - b_i) / ((hi - lo) sigma_i)^2 with the variance of each probe difference
  /// from its paired realisations (compare.h: paired_difference_variance). NaN when no term had
  /// realisations (one run per evaluation: the scatter of a difference is not known); 0 for a
  /// selection column.
  const std::vector<double>& column_noise() const { return column_noise_; }

  int runs() const { return runs_; }
  /// Terms dropped from the last Jacobian because a probe run lacked them.
  std::size_t dropped_terms() const { return dropped_terms_; }

private:
  const MeasurementSet& data_;
  ModelCallback model_;
  Effect effect_;
  CompareOptions options_;
  Overrides fixed_;
  std::vector<Setting> settings_;
  int runs_ = 0;
  std::size_t dropped_terms_ = 0;
  std::vector<double> column_noise_;
};

/// Solves min |r + J d|^2 subject to lo <= d <= hi exactly, by enumerating which parameters sit
/// at which bound (3^k faces, k <= max_bounded_lsq_parameters); rank-deficient directions get the
/// minimum-norm solution. Returns d; *chi2 receives the minimum.
std::vector<double> bounded_least_squares(const Eigen::MatrixXd& J, const Eigen::VectorXd& r,
                                          const std::vector<double>& lo,
                                          const std::vector<double>& hi, double* chi2);

/// Limit of the exact bounded solver (3^10 = 59,049 faces).
constexpr std::size_t max_bounded_lsq_parameters = 10;

Eigen::VectorXd to_eigen(const std::vector<double>& v);

/// The two points (lo, hi) of a finite difference in parameter p at t: central (t - |h|,
/// t + |h|) when asked for and inside the bounds; else one-sided, to t + h (h = probe_step: a
/// negative step probes toward the lower bound), else to t - h, else from t to the farther
/// bound.
std::pair<double, double> probe_points(const EffectParameter& p, double t, bool central);
} // namespace tuberflow::validate
