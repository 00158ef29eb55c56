#pragma once
// Design: which new settings would tell candidate effects apart that the present data cannot?
//
// Two or more candidates H_1..H_m explain the residual about equally well (`ambiguous`, or
// signatures with a correlation near 1). Each is a hypothesis with its parameters at the values
// the diagnosis fitted. For every ordered pair (truth T, rival W) and a grid of feasible settings
// (a settings file, as for `synth`):
//  1. the expected data E_T at every grid setting: what the measurement would give on average if
//     T were true, i.e. T's prediction, with the uncertainty the planned measurement would have
//     (the synth noise model: a binomial observable 100 sqrt(p (1 - p) / (N R)), another scalar
//     e |x| / sqrt(R), a sampled observable R x samples-per-test samples with T's mean and spread,
//     the spread widened by the relative sample error as compare widens the model's);
//  2. W's residuals on the present data and on E_T, r = (sim_W - meas) / sigma (compare), and their
//     Jacobian J = d r / d theta_W at W's fitted values (forward differences, the probe steps);
//  3. the gain of a set S of grid settings: how much W's chi^2 would rise against T's if S were
//     measured and W refitted to all data, linearised,
//       g_T,W(S) = min_d |r_D,S + J_D,S d|^2 - min_d |r_D + J_D d|^2   (d within W's bounds)
//     with D the present data's terms and S the terms of the chosen settings. T fits E_T exactly,
//     so g is the expected rise of the BIC difference in T's favour (the non-centrality of the
//     chi^2 difference); the refit keeps a difference that W can absorb by moving its parameters
//     from counting.
// The settings are chosen greedily, one at a time, each maximising the smallest excess of the gain
// over its noise floor (below) over all ordered pairs: the hypothesis that is hardest to rule out
// decides, and a setting whose gain could be the model's noise does not. The result lists them with
// the cumulative gains, and every grid setting with its gain alone.
//
// Model noise: a model whose noise is not common across parameter values (the DEM rig: a
// parameter change reshuffles the tubers) carries the noise of two runs in sim_W - sim_T; each
// term then adds about (se_T^2 + se_W^2) / sigma^2 ~ 2 se_W^2 / sigma^2 to g although the effects
// may not differ there (se_W: the rival's own standard error of the term, compare's
// simulated_sigma; se_T taken equal to it). The result states this noise floor beside each gain;
// gains near it are not evidence. For a model with common random numbers (the analytic stand-in)
// the floor does not apply.
#include "validate/compare.h"
#include "validate/diagnose.h"
#include "validate/synthesize.h"
#include "validate/validation.h"

#include <cstddef>
#include <string>
#include <vector>

namespace tuberflow::validate
{
/// A candidate effect with its parameters at the values fitted to the present data.
struct Hypothesis
{
  Effect effect;
  std::vector<double> values;
  double criterion = 0; ///< its dBIC (dAIC) on the present data, for the report
};

struct DesignOptions
{
  std::size_t proposals = 3; ///< settings to propose
  NoiseSpec noise;           ///< the planned measurement (repetitions, tubers, errors)
  CompareOptions compare;
};

/// The gain of a set of settings for one ordered pair.
struct PairGain
{
  std::string truth, rival;
  double gain = 0;        ///< g_T,W (S): expected chi^2 rise of the rival after refitting
  double noise_floor = 0; ///< sum over S's terms of 2 se_W^2 / sigma^2 (see above)
};

struct GridPoint
{
  Setting setting;                 ///< as in the grid file (with its repetitions column)
  std::size_t line = 0;            ///< its row in the grid file (1 = first data row)
  std::vector<PairGain> alone;     ///< the gains of this setting alone, per ordered pair
  double worst_gain_alone = 0;     ///< min over pairs of gain - noise floor
};

struct ProposedSetting
{
  std::size_t grid_index = 0;
  std::vector<PairGain> cumulative; ///< gains of the proposed settings up to this one
  double worst_gain = 0;            ///< min over pairs of cumulative gain - noise floor
};

struct Design
{
  std::vector<Hypothesis> hypotheses;
  std::vector<GridPoint> grid;
  std::vector<ProposedSetting> proposed; ///< in the order chosen
  int model_runs = 0;
};

/// Runs the model on the grid (once per hypothesis, then 1 + k_W runs over data and grid per
/// ordered pair) and proposes the settings. Throws InputError for fewer than two hypotheses, an
/// empty grid, or a grid setting the model rejects.
Design propose_design(const MeasurementSet& data, const ModelCallback& model,
                      const std::vector<Hypothesis>& hypotheses, const std::vector<Setting>& grid,
                      const DesignOptions& options, const Overrides& fixed = {});

/// The expected measurement of a model output at a setting (step 1 above): value = the model's,
/// uncertainty from the noise spec; samples: R x samples_per_test evenly spaced quantiles of the
/// model's samples, rescaled about their mean to the model's spread widened by the relative
/// sample error (none when the model gives fewer than minimum_samples_per_setting).
MeasuredSetting expected_measurement(const ModelOutput& out, const Setting& setting,
                                     const NoiseSpec& noise);
} // namespace tuberflow::validate
