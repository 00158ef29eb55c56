// Compare on a hand-built case: residuals, combined sigmas, chi^2 per observable and overall,
// degrees of freedom, KS/W1 of the sampled observable, flags, and input errors.
#include "util/input_error.h"
#include "validate/compare.h"
#include "validate/random.h"
#include "validate/statistics.h"
#include "test_helpers.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace tuberflow;
using namespace tuberflow::validate;
using namespace tuberflow::validate::test;

namespace
{
/// Two settings; T measured 50 +- 3 and 80 +- 4; omega samples at the first only.
MeasurementSet hand_data()
{
  return read_measurements(write_file("compare.csv", "v,observable,value,uncertainty,n,kind\n"
                                                     "20,T,50,3,5,mean\n"
                                                     "20,omega,10,,1,sample\n"
                                                     "20,omega,12,,1,sample\n"
                                                     "20,omega,14,,1,sample\n"
                                                     "60,T,80,4,5,mean\n"));
}

std::vector<ModelOutput> outputs(double t1, double t2, std::vector<double> omega)
{
  std::vector<ModelOutput> o(2);
  o[0].scalars["T"] = {t1, 4.0};
  o[0].samples["omega"] = std::move(omega);
  o[1].scalars["T"] = {t2, 0.0};
  return o;
}
} // namespace

TEST(UnitCompare, ResidualsChi2AndFlags)
{
  const MeasurementSet data = hand_data();
  CompareOptions opt;
  const std::vector<double> sim = {16, 18, 20, 22};
  const Comparison c = compare(data, outputs(60, 70, sim), opt);
  ASSERT_EQ(c.residuals.size(), 4u); // T at both settings, omega mean and std at the first

  // T at setting 0: sigma = hypot(3, 4) = 5, r = (60 - 50) / 5 = 2
  const Residual& t0 = c.residuals[0];
  EXPECT_EQ(t0.observable, "T");
  EXPECT_DOUBLE_EQ(t0.sigma, 5.0);
  EXPECT_DOUBLE_EQ(t0.r, 2.0);
  // omega mean: measured 12 +- 2/sqrt(3), simulated 19 +- sqrt(20/3)/2
  const Residual& wm = c.residuals[1];
  EXPECT_EQ(wm.statistic, Statistic::mean);
  EXPECT_DOUBLE_EQ(wm.measured, 12.0);
  EXPECT_NEAR(wm.measured_sigma, 2.0 / std::sqrt(3.0), 1e-14);
  EXPECT_DOUBLE_EQ(wm.simulated, 19.0);
  EXPECT_NEAR(wm.simulated_sigma, std::sqrt(20.0 / 3.0) / 2.0, 1e-14);
  EXPECT_NEAR(wm.r, 7.0 / std::hypot(2.0 / std::sqrt(3.0), std::sqrt(20.0 / 3.0) / 2.0), 1e-12);
  // omega std: 2 against sqrt(20/3), errors from the pooled spread
  const Residual& ws = c.residuals[2];
  EXPECT_EQ(ws.statistic, Statistic::std);
  EXPECT_DOUBLE_EQ(ws.measured, 2.0);
  EXPECT_NEAR(ws.simulated, std::sqrt(20.0 / 3.0), 1e-14);
  const double s_pool = std::sqrt((2 * 4.0 + 3 * 20.0 / 3.0) / 5.0);
  const double kappa = stats::pooled_kurtosis({10, 12, 14}, sim);
  EXPECT_NEAR(ws.measured_sigma, stats::std_error_of_std(s_pool, 3, kappa), 1e-14);
  EXPECT_NEAR(ws.simulated_sigma, stats::std_error_of_std(s_pool, 4, kappa), 1e-14);
  // T at setting 1: model without error: sigma = 4, r = -2.5
  EXPECT_DOUBLE_EQ(c.residuals[3].r, -2.5);

  double chi2 = 0;
  for (const auto& r : c.residuals)
    chi2 += r.r * r.r;
  EXPECT_NEAR(c.chi2, chi2, 1e-12);
  EXPECT_EQ(c.terms, 4u);
  EXPECT_EQ(c.dof(), 4.0);
  EXPECT_NEAR(c.p_value, stats::chi2_p_value(chi2, 4), 1e-15);
  ASSERT_EQ(c.observables.size(), 2u);
  EXPECT_EQ(c.observables[0].observable, "T");
  EXPECT_NEAR(c.observables[0].chi2, 4 + 6.25, 1e-12);
  EXPECT_EQ(c.observables[1].terms, 2u);

  // distributions: disjoint samples, D = 1; all measured below all simulated: W1 = 19 - 12
  ASSERT_EQ(c.distributions.size(), 1u);
  EXPECT_EQ(c.distributions[0].ks_d, 1.0);
  EXPECT_NEAR(c.distributions[0].w1, stats::wasserstein1({10, 12, 14}, sim), 1e-14);
  EXPECT_NEAR(c.distributions[0].w1, 7.0, 1e-12);

  // flags: omega at setting 0 (|r| of the mean > 3; KS p small); T within 3 sigma
  ASSERT_EQ(c.flags.size(), 1u);
  EXPECT_EQ(c.flags[0].setting, 0u);
  EXPECT_EQ(c.flags[0].observable, "omega");
  EXPECT_NE(c.flags[0].reason.find("(mean)"), std::string::npos) << c.flags[0].reason;
  EXPECT_FALSE(c.passes);

  // fitted parameters reduce the degrees of freedom
  EXPECT_EQ(compare(data, outputs(60, 70, sim), opt, 1).dof(), 3.0);
}

TEST(UnitCompare, AgreementPassesAndThresholdsAreParameters)
{
  const MeasurementSet data = hand_data();
  CompareOptions opt;
  const Comparison c = compare(data, outputs(50.5, 79, {10.5, 12, 13.5, 11, 13}), opt);
  EXPECT_TRUE(c.passes);
  EXPECT_TRUE(c.flags.empty());
  opt.residual_threshold = 0.01;
  EXPECT_FALSE(compare(data, outputs(50.5, 79, {10.5, 12, 13.5, 11, 13}), opt).flags.empty());
}

TEST(UnitCompare, KnownSampleErrorWidensTheSimulatedSpread)
{
  const MeasurementSet data = hand_data();
  CompareOptions opt;
  opt.sample_relative_error = 0.1;
  const std::vector<double> sim = {16, 18, 20, 22};
  const Comparison c = compare(data, outputs(50, 80, sim), opt);
  double mean_sq = 0;
  for (double x : sim)
    mean_sq += x * x / 4;
  EXPECT_NEAR(c.residuals[2].simulated, std::sqrt(20.0 / 3.0 + 0.01 * mean_sq), 1e-12);
}

TEST(UnitCompare, MissingModelObservableAndEmptySamples)
{
  const MeasurementSet data = hand_data();
  auto o = outputs(50, 80, {});
  // an empty sample list is flagged and left out of chi^2
  const Comparison c = compare(data, o, CompareOptions());
  EXPECT_EQ(c.terms, 2u);
  ASSERT_EQ(c.flags.size(), 1u);
  EXPECT_NE(c.flags[0].reason.find("the model produced 0 samples"), std::string::npos);
  // a measured observable the model does not give is bad input, naming the data line
  o[1].scalars.clear();
  try
  {
    compare(data, o, CompareOptions());
    ADD_FAILURE();
  }
  catch (const InputError& e)
  {
    EXPECT_NE(std::string(e.what()).find("compare.csv:6: the model gives no scalar observable 'T'"),
              std::string::npos)
        << e.what();
  }
  o.pop_back();
  EXPECT_THROW(compare(data, o, CompareOptions()), std::runtime_error);
}

namespace
{
/// A comparison of n terms of one statistic: d_i ~ N(0, sigma_i^2 + delta^2) with sigma_i
/// spread over [1, 3] (unequal errors, as real data have).
Comparison discrepant(std::size_t n, double delta, Random& rng)
{
  Comparison c;
  for (std::size_t i = 0; i < n; ++i)
  {
    Residual r;
    r.setting = i;
    r.observable = "T";
    r.sigma = 1.0 + 2.0 * double(i % 7) / 6.0;
    r.measured = 50;
    r.simulated = 50 + std::sqrt(r.sigma * r.sigma + delta * delta) * rng.normal();
    r.r = (r.simulated - r.measured) / r.sigma;
    c.chi2 += r.r * r.r;
    c.residuals.push_back(r);
  }
  c.terms = n;
  return c;
}
} // namespace

// The model-form error estimate (ModelFormError) against its definition on data with a known
// discrepancy: with many terms it recovers delta (its spread there is about 2 %, tolerance 5 %);
// the equation it solves holds; without a discrepancy it is 0 or small. Over 2,000 data sets of
// 12 terms its 95 % interval covers a true delta of 1.5 in 95 % of them, and a true 0 in 97.5 %:
// 0 lies outside only when Q(0) exceeds the upper critical value, one tail of the two (binomial
// sd 0.5 % and 0.35 %; tolerance 1.5 %, 3-4 sd).
TEST(UnitCompare, ModelFormErrorRecoversAKnownDiscrepancy)
{
  Random rng(4242);
  const Comparison big = discrepant(20000, 2.0, rng);
  const auto e = model_form_error(big);
  ASSERT_EQ(e.size(), 1u);
  EXPECT_EQ(e[0].terms, 20000u);
  EXPECT_NEAR(e[0].delta, 2.0, 0.05 * 2.0);
  EXPECT_LT(e[0].lower, e[0].delta);
  EXPECT_GT(e[0].upper, e[0].delta);
  double q = 0;
  for (const auto& r : big.residuals)
  {
    const double d = r.simulated - r.measured;
    q += d * d / (r.sigma * r.sigma + e[0].delta * e[0].delta);
  }
  EXPECT_NEAR(q, 20000.0, 1e-6 * 20000.0);

  const auto none = model_form_error(discrepant(20000, 0.0, rng));
  EXPECT_LT(none[0].delta, 0.15); // 3 sd of the estimate near 0
  EXPECT_EQ(none[0].lower, 0.0);

  // residuals at a tenth of their sigmas: chi^2 far below chance, the interval {0}
  Comparison tight = discrepant(50, 0.0, rng);
  for (auto& r : tight.residuals)
    r.simulated = r.measured + 0.1 * (r.simulated - r.measured);
  const auto t = model_form_error(tight);
  EXPECT_TRUE(t[0].below_chance);
  EXPECT_FALSE(none[0].below_chance);
  EXPECT_EQ(t[0].delta, 0.0);
  EXPECT_EQ(t[0].upper, 0.0);

  for (const auto& [delta, coverage] : {std::pair{0.0, 0.975}, std::pair{1.5, 0.95}})
  {
    int covered = 0;
    const int sets = 2000;
    for (int k = 0; k < sets; ++k)
    {
      const auto f = model_form_error(discrepant(12, delta, rng));
      covered += f[0].lower <= delta && delta <= f[0].upper;
    }
    EXPECT_NEAR(double(covered) / sets, coverage, 0.015) << "delta " << delta;
  }
}
