#pragma once
// Compare: measurements against model outputs at every setting.
//
// Every comparison is a list of residual terms. A `mean` observable gives one term per setting,
//   r = (sim - meas) / sigma,   sigma^2 = u_meas^2 + se_sim^2,
// with u_meas the measured standard error and se_sim the model's own standard error. A `sample`
// observable gives two terms per setting, for the mean and for the standard deviation of the
// samples:
//   mean: sigma^2 = s_meas^2 / n_meas + s_sim^2 / n_sim
//   std:  sigma^2 = SE(s_pool; n_meas)^2 + SE(s_pool; n_sim)^2
//         (stats::std_error_of_std with the pooled spread s_pool and pooled kurtosis: weights
//         that depended on each measured s would bias a fit of the spread low)
// With robust_samples (gross errors among the samples: a half turn counted as a whole one) the
// two terms are the median and the MAD scale sigma_hat = 1.4826 MAD instead of mean and s:
//   median: sigma^2 = (pi/2) sigma_pool^2 (1/n_meas + 1/n_sim)
//   spread: sigma^2 = 1.1664^2 sigma_pool^2 (1/n_meas + 1/n_sim)
//         (normal-theory asymptotic standard errors, stats::std_error_of_median/_of_mad_sigma,
//         with the pooled robust scale sigma_pool of both samples)
// plus the two-sample Kolmogorov-Smirnov statistic with its p-value and the 1-Wasserstein
// distance, which are reported but not summed into chi^2 (they are not Gaussian terms).
//   chi^2 = sum r^2,  dof = terms - fitted parameters,  p = P(chi^2_dof >= chi^2).
// The terms are independent only if the settings are; repeated use of the same potato set across
// settings correlates them slightly (not modelled).
#include "validate/validation.h"

#include <string>
#include <vector>

namespace tuberflow::validate
{
/// Thresholds of the comparison, all documented in apps/validate/README.md.
struct CompareOptions
{
  /// A setting is flagged when any of its residuals has |r| above this (3 sigma: 0.27 % of
  /// Gaussian residuals exceed it by chance).
  double residual_threshold = 3.0;
  /// A setting is flagged when the KS p-value of a sampled observable falls below this.
  double ks_p_threshold = 0.01;
  /// The model passes when the chi^2 p-value is at least this ("nothing is missing").
  double pass_p_value = 0.05;
  /// The model fails clearly when the chi^2 p-value is below this (diagnose: "still fails").
  double fail_p_value = 0.01;
  /// Known relative error of each measured sample (e.g. 0.05 for manual timing of a half turn in
  /// a high-speed video). The simulated standard deviation is widened accordingly before it is
  /// compared: s_eff^2 = s_sim^2 + eps^2 mean(x_sim^2), as Var(x (1 + eps z)) = Var(x) + eps^2
  /// E[x^2].
  double sample_relative_error = 0.0;
  /// Compare the standard deviation of sampled observables as a chi^2 term (besides the mean).
  bool compare_sample_std = true;
  /// Compare sampled observables by median and MAD scale (robust to gross errors among the
  /// samples: up to half of them) instead of mean and standard deviation.
  bool robust_samples = false;
};

enum class Statistic
{
  value, ///< a mean observable
  mean,   ///< mean of a sampled observable
  std,    ///< standard deviation of a sampled observable
  median, ///< median of a sampled observable (CompareOptions::robust_samples)
  spread  ///< robust scale 1.4826 MAD of a sampled observable (robust_samples)
};
const char* to_string(Statistic s);

struct Residual
{
  std::size_t setting = 0; ///< index into MeasurementSet::settings
  std::string observable;
  Statistic statistic = Statistic::value;
  double measured = 0, measured_sigma = 0;
  double simulated = 0, simulated_sigma = 0;
  double sigma = 0; ///< combined, sqrt(measured_sigma^2 + simulated_sigma^2)
  double r = 0;     ///< (simulated - measured) / sigma
  /// The simulated statistic of each realisation alone, when the outputs carry R >= 2
  /// (ModelOutput::realisations); NaN for a realisation that lacks the term (too few samples in
  /// it). Empty with one realisation.
  std::vector<double> simulated_realisations;
};

struct DistributionComparison
{
  std::size_t setting = 0;
  std::string observable;
  std::size_t n_measured = 0, n_simulated = 0;
  double mean_measured = 0, std_measured = 0, mean_simulated = 0, std_simulated = 0;
  double ks_d = 0, ks_p = 1, w1 = 0;
  std::vector<double> measured, simulated;
};

/// A failing setting and why.
struct Flag
{
  std::size_t setting = 0;
  std::string observable;
  std::string reason;
};

struct ObservableChi2
{
  std::string observable;
  Kind kind = Kind::mean;
  double chi2 = 0;
  std::size_t terms = 0;
  double p_value = 1; ///< with dof = terms
};

struct Comparison
{
  std::vector<Residual> residuals;
  std::vector<DistributionComparison> distributions;
  std::vector<ObservableChi2> observables;
  std::vector<Flag> flags;
  double chi2 = 0;
  std::size_t terms = 0;
  std::size_t fitted_parameters = 0;
  double p_value = 1;
  bool passes = true; ///< p_value >= pass_p_value

  double dof() const { return static_cast<double>(terms) - static_cast<double>(fitted_parameters); }
  double chi2_per_dof() const { return chi2 / dof(); }
};

/// Compares; outputs[i] belongs to data.settings[i]. A measured observable the model does not
/// give at a setting is an InputError. The sample terms (mean, std) of a sampled observable at a
/// setting enter only where both the data and the model have at least
/// minimum_samples_per_setting (2) samples; otherwise the setting is flagged and the terms are
/// left out (a DEM rig setting where no tuber reaches the plate gives an empty list: physics, not
/// an error). The degrees of freedom follow the terms used: dof = terms - fitted_parameters.
Comparison compare(const MeasurementSet& data, const std::vector<ModelOutput>& outputs,
                   const CompareOptions& options, std::size_t fitted_parameters = 0);

/// A trend of the residuals of one statistic with one setting variable: a hint at what a model
/// lacks when no candidate explains the residual.
struct ResidualTrend
{
  std::string observable;
  Statistic statistic = Statistic::value;
  std::string variable;
  double correlation = 0; ///< Pearson correlation coefficient of r with the variable
  std::size_t points = 0;
};

/// Pearson correlations of the residuals of every (observable, statistic) with every setting
/// variable (at least 3 points, spread in both), strongest |correlation| first.
std::vector<ResidualTrend> residual_trends(const Comparison& c, const MeasurementSet& data);

/// The error budget of one statistic of one observable over its terms: the root-mean-square
/// measured and simulated sigma, and the model's share of the combined variance,
/// sum se_sim^2 / sum sigma^2. A share above 1/2 means the model's own scatter, not the
/// measurement, limits what the data can tell (more realisations per setting lower it).
struct ErrorBudget
{
  std::string observable;
  Statistic statistic = Statistic::value;
  std::size_t terms = 0;
  double rms_measured_sigma = 0, rms_simulated_sigma = 0, model_share = 0;
};
std::vector<ErrorBudget> error_budget(const Comparison& c);

/// The model-form error of one statistic of one observable: the discrepancy delta, in the
/// observable's own unit, that the terms need beside their stated sigmas for their chi^2 to be
/// what chance gives. With d_i = sim_i - meas_i over the n terms,
///   Q(delta) = sum_i d_i^2 / (sigma_i^2 + delta^2),
/// delta solves Q(delta) = n (0 when Q(0) <= n: the stated errors cover the residual). This is
/// the method-of-moments (Paule-Mandel) estimate of an extra variance component, with the mean
/// known (the model's prediction) rather than fitted, hence n, not n - 1 (R. C. Paule and
/// J. Mandel, J. Res. Natl. Bur. Stand. 87 (1982) 377). The interval inverts the chi^2 test
/// (the Q-profile, W. Viechtbauer, Stat. Med. 26 (2007) 37): Q(lower) = chi2_critical(a/2, n) and
/// Q(upper) = chi2_critical(1 - a/2, n), a = 1 - level; a bound is 0 where Q(0) lies below it.
/// A fitted parameter's degree of freedom is not subtracted per observable (the chi^2 of a fit
/// of p parameters to N terms is low by about p of N, so delta is slightly low).
struct ModelFormError
{
  std::string observable;
  Statistic statistic = Statistic::value;
  std::size_t terms = 0;
  double chi2 = 0;                      ///< Q(0), the statistic's share of the comparison's chi^2
  double delta = 0, lower = 0, upper = 0; ///< [the observable's unit]
  /// Q(0) below the lower critical value: the residuals scatter less than the stated sigmas
  /// allow by chance, so the interval is {0} and the sigmas look too large (Viechtbauer 2007).
  bool below_chance = false;
};
/// Per (observable, statistic) of the comparison; level: of the interval (0.95).
std::vector<ModelFormError> model_form_error(const Comparison& c, double level = 0.95);

/// The normalised residuals r in term order (stable for a given data set and term set).
std::vector<double> residual_vector(const Comparison& c);

/// Identifies a residual term across comparisons: (setting, observable, statistic).
bool same_term(const Residual& a, const Residual& b);

/// The variance of the difference a - b of two pooled simulated statistics, from their
/// realisations paired by index (the same seeds): the sample variance of a_r - b_r over R,
/// divided by R. It holds whether the two runs share their random numbers (a small variance) or
/// not (chaotic runs: about se_a^2 + se_b^2). NaN when either has fewer than 2 realisations,
/// their counts differ, or fewer than 2 pairs are finite. For a pooled mean this is exact; for a
/// pooled spread or median, the scatter of the per-realisation statistic stands in for it.
double paired_difference_variance(const Residual& a, const Residual& b);

/// chi^2(to) - chi^2(from) over the terms both comparisons have. Two runs of a model can differ in
/// their terms (a sample list that is empty at one parameter value and not at another); comparing
/// their total chi^2 would then reward a parameter that removes terms. With identical term sets
/// this is exactly to.chi2 - from.chi2. *common (optional) receives the number of shared terms.
double chi2_change(const Comparison& from, const Comparison& to, std::size_t* common = nullptr);
} // namespace tuberflow::validate
