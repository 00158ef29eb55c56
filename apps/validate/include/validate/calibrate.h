#pragma once
// Calibrate: fit the parameters of one effect to the measurements.
//
// Minimises chi^2(theta) = |r(theta)|^2 over lower <= theta <= upper, every evaluation being a
// model run at all settings.
//  - Levenberg-Marquardt (Levenberg 1944, Marquardt 1963; Nocedal & Wright, Numerical
//    Optimization, 2nd ed., section 10.3): finite-difference Jacobian J of the normalised
//    residuals (EffectProblem::jacobian), step (J^T J + lambda diag(J^T J)) d = -J^T r on the
//    parameters not held at a bound by the gradient (active set), projected onto the bounds;
//    lambda shrinks by lambda_factor after a step that lowers chi^2 and grows otherwise.
//  - Nelder-Mead (Nelder & Mead 1965, coefficients of Lagarias et al. 1998, SIAM J. Optim. 9:112),
//    derivative-free, every vertex projected onto the bounds; the fallback for models whose
//    noise spoils finite differences.
// Standard errors: Cov = s^2 (J^T J)^-1 at the optimum (J of the normalised residuals, i.e.
// (J^T W J)^-1 with W = diag(1/sigma^2) in physical units), s^2 = max(1, chi^2/dof) when
// scale_errors_by_chi2 (Birge ratio: the uncertainties are inflated when the fit is worse than
// the stated errors allow, never deflated; Particle Data Group, Review of Particle Physics,
// "Introduction", section 5.2.2).
#include "validate/compare.h"
#include "validate/validation.h"

#include <string>
#include <vector>

namespace tuberflow::validate
{
enum class CalibrationMethod
{
  levenberg_marquardt,
  nelder_mead
};
const char* to_string(CalibrationMethod m);
/// "lm" | "levenberg-marquardt" | "nelder-mead" | "nm"; throws InputError otherwise.
CalibrationMethod parse_calibration_method(const std::string& s);

struct CalibrateOptions
{
  CompareOptions compare;
  CalibrationMethod method = CalibrationMethod::levenberg_marquardt;
  /// LM: outer iterations (each one Jacobian, 2k runs with central differences).
  int max_iterations = 25;
  /// Stop when an accepted step lowers chi^2 by less than max(relative * chi^2, absolute), or
  /// when the Gauss-Newton step predicts less (that costs no model run). An absolute 1e-3 is a
  /// parameter offset of 0.03 standard errors (chi^2 rises by 1 at one standard error).
  double chi2_relative_tolerance = 1e-6;
  double chi2_absolute_tolerance = 1e-3;
  /// Stop when every step component is below this fraction of the parameter's probe step.
  double step_tolerance = 1e-4;
  double initial_lambda = 1e-3;
  double lambda_factor = 10.0;
  /// LM gives up searching for a downhill step beyond this damping.
  double max_lambda = 1e10;
  /// LM gives up after this many rejected trial steps in one iteration (each costs a run).
  int max_rejected_steps = 4;
  double min_lambda = 1e-12;
  /// Central finite differences (2 runs per parameter) rather than forward (1 run).
  bool central_differences = true;
  /// Nelder-Mead: model runs allowed.
  int max_evaluations = 200;
  /// Nelder-Mead stops when the simplex values agree within this absolute chi^2 ...
  double simplex_chi2_tolerance = 1e-6;
  /// ... and its vertices within this fraction of the probe steps.
  double simplex_size_tolerance = 1e-4;
  bool scale_errors_by_chi2 = true;
};

struct CalibratedParameter
{
  std::string key;
  double initial = 0, value = 0;
  double standard_error = 0; ///< NaN when not identifiable (J^T J singular)
  double lower = 0, upper = 0;
  bool at_bound = false;
  /// A selection parameter (a switch): its options; the value is an option number, held where
  /// the calibration started (no standard error). Empty for a numeric parameter.
  std::vector<std::string> options = {};

  /// The value as the .prm reads it (the option's name for a selection).
  std::string value_text() const;
};

struct CalibrationStep
{
  int iteration = 0;
  double chi2 = 0;
  double lambda = 0; ///< LM damping after the step (0 for Nelder-Mead)
  std::vector<double> values;
  int model_runs = 0; ///< cumulative
};

struct Calibration
{
  std::string effect;
  CalibrationMethod method = CalibrationMethod::levenberg_marquardt;
  std::vector<CalibratedParameter> parameters;
  std::vector<std::vector<double>> covariance;
  double error_scale = 1;    ///< s^2 applied to the covariance
  Comparison initial, final; ///< at the starting and the calibrated parameters
  bool converged = false;
  std::string stop_reason;
  std::vector<CalibrationStep> history;
  int model_runs = 0;

  Overrides overrides() const;
  std::vector<double> values() const;
  /// cov_ij / sqrt(cov_ii cov_jj); NaN where a variance is not positive (not identifiable).
  std::vector<std::vector<double>> correlation() const;
};

/// Calibrates the parameters of effect from initial (clamped to the bounds); fixed overrides
/// are applied in every run. A selection parameter is held at its initial option (a choice has
/// no derivative; diagnose picks it) and counted as fitted in the degrees of freedom.
Calibration calibrate(const MeasurementSet& data, const ModelCallback& model, const Effect& effect,
                      const std::vector<double>& initial, const CalibrateOptions& options,
                      const Overrides& fixed = {});
} // namespace tuberflow::validate
