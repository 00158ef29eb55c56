#pragma once
// Diagnose: which effect of the catalogue is missing from the baseline model?
//
// A switch (a selection key, e.g. tuber shape clump -> sphere) has no derivative: each of its
// alternatives is run, the best is its confirmed point, and it counts as k = 1 in the criteria.
// For each other candidate effect with k parameters theta (baseline theta_0 = effect off):
//  1. signature: the finite-difference response of every residual term to each parameter,
//     J_0 = d r / d theta at theta_0 (one model run per parameter, forward step = probe step);
//  2. linearised fit: d = argmin |r_0 + J_0 d|^2 within the bounds (weighted least squares, the
//     weights 1/sigma^2 being inside r), predicted chi^2_lin, explained share
//     (chi^2_0 - chi^2_lin) / chi^2_0;
//  3. confirm: rerun the model at theta_0 + d (halving d while that is worse than the baseline),
//     then up to refinement_steps Gauss-Newton re-linearisations (k + 1 runs each) while the
//     confirmed chi^2 differs from the linear prediction at that point by more than
//     linearisation_tolerance (a response that bends, e.g. a spread entering as sqrt(a + b s^2));
//  4. information criteria relative to the baseline, with Gaussian likelihood
//     -2 ln L = chi^2 + const and N residual terms:
//       dAIC = chi^2_c - chi^2_0 + 2 k          (Akaike 1974)
//       dBIC = chi^2_c - chi^2_0 + k ln N       (Schwarz 1978)
//     on the confirmed chi^2_c (and, for information, the linear prediction).
// Candidates are ranked by the confirmed criterion. Verdicts:
//   nothing_missing  the baseline passes: p(chi^2_0, N) >= pass_p_value; the message states the
//                    smallest change of each candidate these data would have detected (power);
//   effect_found     the best candidate lowers the ranking criterion (BIC, or AIC with
//                    ranking = aic) by >= significant_delta_bic AND its confirmed
//                    chi^2 is acceptable, p(chi^2_c, N - k) >= fail_p_value;
//   ambiguous        as effect_found, but the runner-up also qualifies and its criterion is within
//                    ambiguity_delta_bic of the best: the data cannot tell them apart;
//   no_candidate     otherwise: "no candidate explains the residual" (never a guess).
// A candidate whose model run fails at runtime is left out of the ranking (Diagnosis::failed)
// and every verdict message names it: the verdict holds for the candidates that ran.
#include "validate/compare.h"
#include "validate/validation.h"

#include <string>
#include <vector>

namespace tuberflow::validate
{
enum class Criterion
{
  bic,
  aic
};

struct DiagnoseOptions
{
  CompareOptions compare;
  /// Minimum decrease of the ranking criterion for "explains": for BIC, 10 is "very strong"
  /// evidence on Jeffreys' scale as adapted by Kass & Raftery (1995, J. Am. Stat. Assoc. 90:773,
  /// section 3.2); the same threshold is applied to AIC with ranking = aic.
  double significant_delta_bic = 10.0;
  /// Candidates closer than this in the criterion are indistinguishable (Kass & Raftery: a BIC
  /// difference below 2 is "not worth more than a bare mention").
  double ambiguity_delta_bic = 2.0;
  /// Halvings of the linear step while the confirmed chi^2 is worse than the baseline's.
  int backtracking_steps = 3;
  /// Gauss-Newton re-linearisations (k + 1 runs each) after the first confirmation.
  int refinement_steps = 3;
  /// Refine while |chi^2_confirmed - chi^2_predicted| exceeds this (1 = one unit of chi^2, the
  /// 1-sigma scale of a one-parameter fit).
  double linearisation_tolerance = 1.0;
  Criterion ranking = Criterion::bic;
  /// Power of the detectable changes (CandidateResult::detectable_change): the probability that
  /// the baseline would fail the chi^2 test (p < pass_p_value) had the parameter been off by it.
  double power = 0.8;
};

struct CandidateResult
{
  Effect effect;
  std::size_t k = 0;
  /// Jacobian columns at the baseline: normalised (d r_i / d theta_j) and physical
  /// (d sim_i / d theta_j, the unit of the observable per unit of the parameter), [j][i].
  std::vector<std::vector<double>> signature, response;
  std::vector<double> linear_values;
  /// J_0 (linear_values - baseline): the change of the normalised residual vector that the
  /// linearised fit predicts, i.e. what this candidate would explain (its direction in data space).
  std::vector<double> linear_change;
  double linear_chi2 = 0, linear_explained_share = 0, linear_delta_aic = 0, linear_delta_bic = 0;
  std::vector<double> confirmed_values;
  double confirmed_chi2 = 0, confirmed_p_value = 0, explained_share = 0, delta_aic = 0,
         delta_bic = 0;
  Comparison confirmed;
  /// Terms of the baseline comparison left out of the signature (zero rows of J_0) because a
  /// probe run lacked them (a sample list below the minimum there; EffectProblem::jacobian).
  std::size_t signature_dropped_terms = 0;
  int confirm_runs = 0; ///< reruns after the linear fit (1 + backtracking + refinements)
  int model_runs = 0;
  bool explains = false; ///< meets the effect_found thresholds by itself
  /// Per signature column: the part of |J_j|^2 that the model's own scatter adds, the sum over
  /// terms of the variance of each probe difference (from the paired realisations, compare.h:
  /// paired_difference_variance) over (step sigma_i)^2 (EffectProblem::column_noise). NaN
  /// when the model ran one realisation per evaluation (not known; no correction).
  std::vector<double> signature_noise;
  /// Per parameter: the smallest change from the baseline [the parameter's unit] that these data
  /// would detect with DiagnoseOptions::power, linearised: sqrt(lambda / (|J_j|^2 - noise_j)),
  /// with lambda the non-centrality at that power (stats::noncentrality_for_power), J_j the
  /// signature column and noise_j its signature_noise (0 when not known): E|J_obs|^2 is
  /// |J|^2 + noise, so the uncorrected |J_obs| would overstate the power by the scatter. Infinite
  /// when the signature is zero or does not exceed its noise (probe_unresolved).
  std::vector<double> detectable_change;
  /// Per parameter: the probe's change is non-zero but within the model's scatter
  /// (|J_j|^2 <= noise_j): the data's power to see this parameter is not known from this probe.
  std::vector<bool> probe_unresolved;
  /// A switch (Effect::is_switch) has no size to shrink; its power: the non-centrality its own
  /// change produces, |signature|^2 - noise, against the one the test needs at
  /// DiagnoseOptions::power.
  double switch_shift = 0;
  bool switch_detectable = false;

  double criterion(Criterion c) const { return c == Criterion::bic ? delta_bic : delta_aic; }
  Overrides overrides(const std::vector<double>& values) const;
};

enum class Verdict
{
  nothing_missing,
  effect_found,
  ambiguous,
  no_candidate
};
const char* to_string(Verdict v);

/// A candidate whose evaluation stopped with a runtime error of the model (e.g. a rod sunk past
/// its bound at a probe point, a solver that diverged): reported, not ranked, and the other
/// candidates are evaluated as usual. Bad input and a stop by a signal end the diagnosis.
struct FailedCandidate
{
  Effect effect;
  std::string error;
};

struct Diagnosis
{
  Comparison baseline;
  std::vector<CandidateResult> candidates; ///< ranked, best first
  std::vector<FailedCandidate> failed;     ///< in catalogue order
  Verdict verdict = Verdict::no_candidate;
  std::string message;
  int model_runs = 0;
  Criterion ranking = Criterion::bic;
  /// [i][j]: the cosine between the linear_change of candidates i and j (ranked order). Near +-1:
  /// the data see the two effects as the same change (collinear signatures), so they cannot
  /// tell them apart; 0 when a candidate's fit predicts no change.
  std::vector<std::vector<double>> signature_correlation;
};

/// baseline: the comparison of the baseline model (effect parameters at their baseline values,
/// which must be those of the base .prm; fixed overrides applied).
Diagnosis diagnose(const MeasurementSet& data, const ModelCallback& model,
                   const EffectCatalogue& catalogue, const Comparison& baseline,
                   const DiagnoseOptions& options, const Overrides& fixed = {});

/// The verdict rules above, applied to ranked candidates (also used by `loop` after calibration
/// with the calibrated chi^2 of the best candidate).
void decide(Diagnosis& d, const DiagnoseOptions& options);
} // namespace tuberflow::validate
