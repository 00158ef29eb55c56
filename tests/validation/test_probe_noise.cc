// The model's scatter in a probe difference (compare.h: paired_difference_variance,
// EffectProblem::column_noise, diagnose's power statement). A toy model,
//   y(x) = a theta x + SE eps(seed, theta, x),
// one scalar per setting x, run R times per evaluation by with_realisations. Its noise either
// depends on the parameter too (a chaotic model: a probe run and the baseline run decorrelate,
// as two DEM runs with different moduli do) or on the seed and the setting only (common random
// numbers: the noise cancels in the difference). The squared signature the data see is
// E|J_obs|^2 = |J|^2 + noise; the power statement must use |J|^2, not |J_obs|^2.
#include "util/input_error.h"
#include "validate/diagnose.h"
#include "validate/effect_problem.h"
#include "validate/realisations.h"
#include "validate/statistics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>

using namespace tuberflow::validate;

namespace
{
const std::string theta_key = "Toy/theta", seed_key = "Toy/seed";
constexpr double step = 1.0; ///< the probe step of theta

enum class Noise
{
  chaotic,    ///< eps depends on (seed, theta, x)
  common,     ///< eps depends on (seed, x): common random numbers
  signed_pair ///< eps = +-1 by seed parity, the sign flipped at theta != 0 (exact variances)
};

double value_of(const Overrides& o, const std::string& key)
{
  for (const auto& [k, v] : o)
    if (k == key)
      return v;
  return 0.0;
}

std::uint64_t bits(double v)
{
  std::uint64_t b = 0;
  std::memcpy(&b, &v, sizeof b);
  return b;
}

/// SplitMix64's finaliser (Steele, Lea & Flood 2014): a well-mixed 64-bit hash.
std::uint64_t mix(std::uint64_t z)
{
  z += 0x9e3779b97f4a7c15ULL;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

/// The toy model of the file's comment, slope a [unit of y per unit of theta and x] and
/// standard error se of one run.
ModelCallback toy(double a, double se, Noise noise)
{
  return [=](const std::vector<Setting>& settings, const Overrides& o)
  {
    const double theta = value_of(o, theta_key);
    const auto seed = static_cast<std::uint64_t>(value_of(o, seed_key));
    std::vector<ModelOutput> out(settings.size());
    for (std::size_t i = 0; i < settings.size(); ++i)
    {
      const double x = settings[i].get("x");
      double eps = 0;
      if (noise == Noise::signed_pair)
        eps = (seed % 2 == 0 ? 1.0 : -1.0) * (theta == 0 ? 1.0 : -1.0);
      else
      {
        std::uint64_t h = mix(seed ^ mix(i + 1));
        if (noise == Noise::chaotic)
          h = mix(h ^ bits(theta));
        std::mt19937_64 rng(h);
        eps = std::normal_distribution<double>(0.0, 1.0)(rng);
      }
      out[i].scalars["y"] = {a * theta * x + se * eps, se};
    }
    return out;
  };
}

/// Measured y = 0 +- u at x = 1/N, 2/N, ..., 1.
MeasurementSet toy_data(std::size_t N, double u)
{
  MeasurementSet d;
  d.source = "toy";
  d.variables = {"x"};
  d.observables = {{"y", Kind::mean}};
  for (std::size_t i = 1; i <= N; ++i)
  {
    MeasuredSetting s;
    s.setting.variables = {{"x", double(i) / double(N)}};
    s.means["y"] = MeanMeasurement{0.0, u, 1, int(i)};
    d.settings.push_back(s);
  }
  return d;
}

Effect toy_effect()
{
  Effect e;
  e.name = "toy";
  e.description = "the toy parameter";
  e.parameters = {EffectParameter{theta_key, 0.0, 0.0, 10.0, step}};
  return e;
}

ModelCallback realised(ModelCallback m, int R, double start)
{
  RealisationSpec spec;
  spec.count = R;
  spec.key = seed_key;
  spec.start = start;
  return with_realisations(std::move(m), spec);
}

struct Probe
{
  double observed = 0; ///< |J_obs|^2
  double noise = 0;    ///< EffectProblem::column_noise
};

Probe probe(const MeasurementSet& data, const ModelCallback& model)
{
  EffectProblem P(data, model, toy_effect(), CompareOptions{});
  const Comparison c0 = P.evaluate({0.0}, 0);
  const Eigen::MatrixXd J = P.jacobian({0.0}, c0, false);
  return {J.col(0).squaredNorm(), P.column_noise().at(0)};
}
} // namespace

// Signs flipped by seed parity and by theta: the pooled mean is exactly a theta x, the paired
// differences at term i are a h x -+ 2 SE, their variance of the mean (2 pairs) is 4 SE^2, so the
// noise is sum_i 4 SE^2 / (h sigma_i)^2 exactly. Where that exceeds |J|^2 the statement says the
// probe did not resolve the parameter; where it does not, delta = sqrt(lambda / (|J|^2 - noise)).
TEST(UnitProbeNoise, PairedVarianceIsExactAndTheStatementUsesIt)
{
  const std::size_t N = 20;
  const double u = 0.5, se = 0.3, R = 2;
  const MeasurementSet data = toy_data(N, u);
  const double sigma2 = u * u + se * se / R; // pooled se = sqrt(R se^2) / R
  const double noise = double(N) * 4 * se * se / (step * step * sigma2);
  double sum_x2 = 0;
  for (std::size_t i = 1; i <= N; ++i)
    sum_x2 += std::pow(double(i) / double(N), 2);
  DiagnoseOptions opt;
  const double lambda =
      stats::noncentrality_for_power(double(N), opt.compare.pass_p_value, opt.power);
  for (const double a : {0.5, 4.0}) // |J|^2 below and above the noise
  {
    const ModelCallback model = realised(toy(a, se, Noise::signed_pair), 2, 0);
    const Probe p = probe(data, model);
    const double J2 = a * a * sum_x2 / sigma2;
    EXPECT_NEAR(p.observed, J2, 1e-9 * J2);
    EXPECT_NEAR(p.noise, noise, 1e-9 * noise);

    const Comparison c0 =
        compare(data, model(data.setting_list(), {{theta_key, 0.0}}), opt.compare);
    const Diagnosis d = diagnose(data, model, {toy_effect()}, c0, opt);
    ASSERT_EQ(d.verdict, Verdict::nothing_missing) << d.message;
    const CandidateResult& c = d.candidates.at(0);
    const bool unresolved = J2 <= noise;
    EXPECT_EQ(bool(c.probe_unresolved.at(0)), unresolved) << a;
    EXPECT_EQ(d.message.find("not resolved") != std::string::npos, unresolved) << d.message;
    if (unresolved)
      EXPECT_TRUE(std::isinf(c.detectable_change.at(0)));
    else
      EXPECT_NEAR(c.detectable_change.at(0), std::sqrt(lambda / (J2 - noise)), 1e-6);
  }
}

// Independent noise (a chaotic model): over 400 fresh realisation sets the corrected squared
// signature |J_obs|^2 - noise scatters around the true |J|^2; the uncorrected one sits higher by
// the expected noise. N = 30 terms, R = 2, |J|^2 = noise = 40 (by the choice of a). The variance
// of |J_obs|^2 is 4 v |J|^2 + 2 N v^2 = 320 (v = 4/3, the variance of one J_i), the estimated
// noise adds to it: measured, one corrected estimate scatters by 19.6, so the mean of 400 has a
// standard error of 1.0. The tolerance is 4 (4 standard errors); the uncorrected mean is 40 off
// (measured: 80.8 uncorrected, 40.4 corrected, noise 40.4).
TEST(UnitProbeNoise, CorrectedSignatureIsUnbiasedForIndependentRuns)
{
  const std::size_t N = 30;
  const double u = 0.5, se = 1.0, R = 2;
  const MeasurementSet data = toy_data(N, u);
  const double sigma2 = u * u + se * se / R;
  const double v = 2 * se * se / R / (step * step * sigma2); // variance of one J_i
  double sum_x2 = 0;
  for (std::size_t i = 1; i <= N; ++i)
    sum_x2 += std::pow(double(i) / double(N), 2);
  const double expected_noise = double(N) * v;
  const double a = std::sqrt(expected_noise * sigma2 / sum_x2); // |J|^2 = expected noise
  const double J2 = a * a * sum_x2 / sigma2;
  const int trials = 400;
  double raw = 0, noise = 0;
  std::vector<double> corrected_each;
  for (int t = 0; t < trials; ++t)
  {
    const Probe p = probe(data, realised(toy(a, se, Noise::chaotic), 2, 1000.0 * t));
    raw += p.observed / trials;
    noise += p.noise / trials;
    corrected_each.push_back(p.observed - p.noise);
  }
  const double corrected = stats::mean(corrected_each);
  std::cout << "|J|^2 " << J2 << ": mean |J_obs|^2 " << raw << ", corrected " << corrected
            << " (sd of one " << stats::sample_std(corrected_each) << "); mean noise " << noise
            << " (expected " << expected_noise << ")\n";
  const double tolerance = 4.0;
  EXPECT_NEAR(corrected, J2, tolerance);
  EXPECT_NEAR(noise, expected_noise, tolerance);
  EXPECT_GT(std::abs(raw - J2), 5 * tolerance) << "the uncorrected estimate must be biased here";
}

// Common random numbers: the noise cancels in every paired difference, so the measured noise is
// zero and the signature is the model's exact slope; with one realisation the scatter of a
// difference is not known (NaN, no correction).
TEST(UnitProbeNoise, CommonRandomNumbersCancelAndOneRunIsUnknown)
{
  const std::size_t N = 10;
  const double u = 0.5, se = 1.0, a = 2.0;
  const MeasurementSet data = toy_data(N, u);
  const Probe common = probe(data, realised(toy(a, se, Noise::common), 3, 7));
  const double sigma2 = u * u + se * se / 3;
  double J2 = 0;
  for (std::size_t i = 1; i <= N; ++i)
    J2 += a * a * std::pow(double(i) / double(N), 2) / sigma2;
  EXPECT_NEAR(common.observed, J2, 1e-9 * J2);
  EXPECT_NEAR(common.noise, 0.0, 1e-20);
  const Probe single = probe(data, toy(a, se, Noise::chaotic));
  EXPECT_TRUE(std::isnan(single.noise));
}

// The probe's points (effect_problem.h: probe_points): the sign of the probe step is the
// direction of a one-sided probe, central differences take +-|step|, and at a bound the probe
// turns round or, if neither way fits, goes to the farther bound.
TEST(UnitProbePoints, SignIsTheDirectionOfTheOneSidedProbe)
{
  using P = std::pair<double, double>;
  const EffectParameter up{theta_key, 5.0, 0.0, 10.0, 2.0}, down{theta_key, 5.0, 0.0, 10.0, -2.0},
      wide{theta_key, 5.0, 0.0, 10.0, 6.0};
  EXPECT_EQ(probe_points(up, 5.0, false), P(5.0, 7.0));
  EXPECT_EQ(probe_points(down, 5.0, false), P(3.0, 5.0));
  EXPECT_EQ(probe_points(up, 5.0, true), P(3.0, 7.0));
  EXPECT_EQ(probe_points(down, 5.0, true), P(3.0, 7.0));
  EXPECT_EQ(probe_points(up, 9.0, false), P(7.0, 9.0));    // turned round at the upper bound
  EXPECT_EQ(probe_points(down, 1.0, false), P(1.0, 3.0));  // and at the lower one
  EXPECT_EQ(probe_points(up, 9.0, true), P(7.0, 9.0));     // central does not fit: one-sided
  EXPECT_EQ(probe_points(wide, 5.0, false), P(5.0, 10.0)); // neither fits: the farther bound
  EXPECT_EQ(probe_points(wide, 7.0, false), P(1.0, 7.0));  // the other way fits

  // the signature's runs go where the sign says, and the derivative is the same
  std::vector<double> seen;
  const ModelCallback record = [&](const std::vector<Setting>& s, const Overrides& o)
  {
    seen.push_back(value_of(o, theta_key));
    return toy(1.5, 0.0, Noise::common)(s, o);
  };
  Effect e = toy_effect();
  e.parameters[0] = EffectParameter{theta_key, 5.0, 0.0, 10.0, -2.0};
  const MeasurementSet data = toy_data(4, 0.5);
  EffectProblem problem(data, record, e, CompareOptions{});
  const Comparison c0 = problem.evaluate({5.0}, 0);
  const Eigen::MatrixXd J = problem.jacobian({5.0}, c0, false);
  ASSERT_EQ(seen, (std::vector<double>{5.0, 3.0}));
  for (Eigen::Index i = 0; i < J.rows(); ++i)
    EXPECT_NEAR(J(i, 0), 1.5 * double(i + 1) / 4.0 / 0.5, 1e-12); // dy/dtheta = a x, sigma = u
  e.parameters[0].probe_step = 0;
  EXPECT_THROW(check_catalogue({e}), tuberflow::InputError);
  e.parameters[0].probe_step = -11;
  EXPECT_THROW(check_catalogue({e}), tuberflow::InputError);
}
