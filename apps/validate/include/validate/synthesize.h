#pragma once
// Synthesize: measurements from the model with a hidden effect switched on plus realistic
// measurement noise, in the format of measurement_csv.h.
//
// At every setting the model runs once with the hidden overrides (and realisation_overrides);
// then, with R repetitions of the test (a setting column or the default) and N tubers per test
// (a setting column):
//  - a binomial observable (a percentage of tubers, e.g. relative_throughput T): each test
//    retains k_r ~ Binomial(N, T/100) tubers; value = 100 sum k_r / (N R); uncertainty = the
//    binomial standard error of the pooled proportion, 100 sqrt(p (1 - p) / (N R)), with
//    p = (sum k_r + 1/2) / (N R + 1) so that 0 % and 100 % keep a non-zero error. (The sample
//    standard deviation of only 3-5 repetitions would make the residuals t-distributed with
//    2-4 degrees of freedom, far from the Gaussian terms chi^2 assumes.)
//  - any other scalar: value = x (1 + e z), z ~ N(0, 1), uncertainty = e |x| / sqrt(R) with
//    e = scalar_relative_error, from R tests;
//  - a sampled observable (e.g. omega_after_impact): each test films samples_per_test tubers,
//    drawn with replacement from the model's samples, each measured with relative error
//    sample_relative_error: x (1 + e z). A setting where the model gives no samples gets none.
// Deterministic for a given seed: every setting has its own stream, mix(seed, setting values).
//
// Independent tests (independent_tests_key set, e.g. "Paper1 rig/seed"): instead, every test r
// of a setting is its own model run, with that key set to K0 + r (K0: its value in
// realisation_overrides), as every physical test of Paper 1 is a fresh fill of the belt. This is
// the right noise for a chaotic model whose one run is itself one random test (the DEM rig):
// drawing R tests from a single run would give them all that run's deviation, and resampling
// its few omega samples with replacement would repeat the same tubers (the pooled data would
// then scatter more than their stated errors). Then:
//  - a binomial observable: value = the mean of the R runs' values (each run is one test with
//    N tubers); uncertainty = the binomial standard error above with sum k_r = N R value/100;
//  - any other scalar: the mean of the R runs, then the relative error e as above;
//  - a sampled observable: each test films min(samples_per_test, samples of its run) distinct
//    tubers, drawn without replacement from its run; a setting where fewer than 2 tubers were
//    filmed in all gets no samples of that observable (as a setting Paper 1 did not film).
// Costs R model runs per setting instead of one.
//
// Systematic errors on top (apps/validate/README.md, "Measurement bias: nuisance parameters"):
//  - a per-day offset of an observable (day_offsets: observable -> relative sd s): every value of
//    it measured on day d (the setting's day_column value) is multiplied by (1 + delta_d),
//    delta_d ~ N(0, s^2) drawn once per day (mix(seed, day, observable)), samples and means alike,
//    the stated uncertainty unchanged (the experimenter does not know the offset). A video scale
//    bias is --hidden "Nuisance/OBS/scale bias=b" (nuisance.h).
//  - outliers of sampled observables: each filmed sample is with probability outlier_fraction a
//    gross error, its value times outlier_factor (e.g. 2: a half turn of the tuber counted as a
//    full one in the video).
// The day column is a measurement variable, not a model one: it is kept in the data (residual
// trends against it show day offsets) and never passed to the model (measurement_variables()).
#include "validate/validation.h"

#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace tuberflow::validate
{
struct NoiseSpec
{
  std::uint64_t seed = 1;
  /// Tests per setting when the setting has no repetitions_column.
  int repetitions = 5;
  std::string repetitions_column = "repetitions";
  /// Setting column holding the number of tubers in one test (required for binomial observables).
  std::string tubers_column = "tuber_count";
  std::vector<std::string> binomial_observables = {"relative_throughput"};
  double scalar_relative_error = 0.02;
  /// Tubers measured per test video (Paper 1: 10 per test).
  int samples_per_test = 10;
  /// Relative error of one measured sample (manual timing of a rotation in the video).
  double sample_relative_error = 0.05;
  /// Extra overrides for the synthetic truth only, e.g. a fresh insertion seed so that the truth
  /// is an independent realisation of the model's own randomness.
  Overrides realisation_overrides;
  /// If non-empty: every test is an independent model run with this key = K0 + r (see above);
  /// the key must be one of realisation_overrides.
  std::string independent_tests_key;
  /// Per-day offsets, observable -> relative sd; the day of a setting is its day_column value.
  std::map<std::string, double> day_offsets;
  std::string day_column = "day";
  /// Probability that a filmed sample is an outlier, and its factor (see above).
  double outlier_fraction = 0;
  double outlier_factor = 2;
};

/// delta_d of observable on day `day` (0 without a day offset of it): the drawn offset.
double day_offset(const NoiseSpec& noise, const std::string& observable, double day);

/// The value of a setting column that must be a whole number >= 1 (tests, tubers); throws
/// InputError naming the setting, the column and `what` it counts.
int whole_number(const Setting& s, const std::string& column, const char* what);
/// Tests of a setting: its repetitions column, else noise.repetitions.
int tests_per_setting(const Setting& s, const NoiseSpec& noise);
/// Whether the observable is a binomial percentage (noise.binomial_observables).
bool is_binomial(const NoiseSpec& noise, const std::string& observable);
/// The binomial standard error [%] of `retained` of `trials` tubers, 100 sqrt(q (1 - q) / trials)
/// with q = (retained + 1/2) / (trials + 1), so that 0 % and 100 % keep a non-zero error.
double binomial_standard_error(double retained, double trials);

/// The synthetic data set: variables = the given setting variables in order, without the
/// repetitions column (which becomes the n column of the means).
MeasurementSet synthesize(const ModelCallback& model, const Overrides& hidden,
                          const std::vector<Setting>& settings,
                          const std::vector<std::string>& variables, const NoiseSpec& noise);
} // namespace tuberflow::validate
