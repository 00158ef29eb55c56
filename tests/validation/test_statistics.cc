// Statistics against hand-computed and tabulated values: chi^2 tail probabilities (tables of the
// chi^2 distribution, e.g. Abramowitz & Stegun 26.2), Kolmogorov's distribution, the two-sample
// KS statistic and the 1-Wasserstein distance on small samples worked out by hand.
#include "validate/statistics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

using namespace tuberflow::validate::stats;

TEST(UnitStatistics, Chi2PValueMatchesTables)
{
  // upper 5 % and 1 % points of the chi^2 distribution
  EXPECT_NEAR(chi2_p_value(3.841458820694124, 1), 0.05, 1e-12);
  EXPECT_NEAR(chi2_p_value(6.634896601021214, 1), 0.01, 1e-12);
  EXPECT_NEAR(chi2_p_value(18.307038053275146, 10), 0.05, 1e-12);
  EXPECT_NEAR(chi2_p_value(23.209251158954356, 10), 0.01, 1e-12);
  EXPECT_NEAR(chi2_p_value(124.34211340400407, 100), 0.05, 1e-11);
  // two degrees of freedom: p = exp(-chi2 / 2) exactly
  EXPECT_NEAR(chi2_p_value(5.0, 2), std::exp(-2.5), 1e-14);
  // the mean of chi^2_1 ... and the extremes
  EXPECT_NEAR(chi2_p_value(1.0, 1), std::erfc(std::sqrt(0.5)), 1e-14);
  EXPECT_DOUBLE_EQ(chi2_p_value(0.0, 7), 1.0);
  EXPECT_LT(chi2_p_value(2000, 61), 1e-300);
  EXPECT_TRUE(std::isnan(chi2_p_value(1.0, 0)));
}

TEST(UnitStatistics, GammaQAndChi2CriticalAreConsistent)
{
  for (double x : {0.1, 1.0, 3.0, 10.0})
    EXPECT_NEAR(gamma_q(1.0, x), std::exp(-x), 1e-14) << x;
  EXPECT_NEAR(chi2_critical(0.05, 1), 3.841458820694124, 1e-9);
  EXPECT_NEAR(chi2_critical(0.01, 10), 23.209251158954356, 1e-9);
  for (double dof : {1.0, 5.0, 60.0})
    EXPECT_NEAR(chi2_p_value(chi2_critical(0.2, dof), dof), 0.2, 1e-12);
}

TEST(UnitStatistics, NoncentralityForPowerMatchesTheNormalCaseAndSimulation)
{
  // one dof: X = (Z + sqrt(lambda))^2, power 0.8 at alpha 0.05 needs sqrt(lambda) = z_0.975 + z_0.8
  EXPECT_NEAR(noncentrality_for_power(1, 0.05, 0.8), std::pow(1.959964 + 0.841621, 2), 1e-4);
  EXPECT_EQ(noncentrality_for_power(5, 0.05, 0.05), 0.0);
  // 12 dof: shift every normalised residual by sqrt(lambda / 12) and count rejections
  const double dof = 12, lambda = noncentrality_for_power(dof, 0.05, 0.8);
  const double crit = chi2_critical(0.05, dof), shift = std::sqrt(lambda / dof);
  std::mt19937_64 rng(5);
  std::normal_distribution<double> z;
  const int trials = 20000;
  int rejected = 0;
  for (int t = 0; t < trials; ++t)
  {
    double chi2 = 0;
    for (int i = 0; i < dof; ++i)
      chi2 += std::pow(z(rng) + shift, 2);
    rejected += chi2 > crit;
  }
  // binomial standard error of the rate at 0.8: 0.0028; 4 of them
  EXPECT_NEAR(double(rejected) / trials, 0.8, 0.012);
}

TEST(UnitStatistics, KolmogorovDistributionMatchesKnownValues)
{
  EXPECT_NEAR(kolmogorov_q(0.5), 0.9639452436648751, 1e-12);
  EXPECT_NEAR(kolmogorov_q(1.0), 0.26999967167735456, 1e-12);
  EXPECT_NEAR(kolmogorov_q(1.3581), 0.05, 1e-6); // the 5 % critical value
  EXPECT_NEAR(kolmogorov_q(1.6276), 0.01, 1e-5); // the 1 % critical value
  EXPECT_NEAR(kolmogorov_q(2.0), 0.0006709252557796953, 1e-15);
  // the two series agree where they switch
  EXPECT_NEAR(kolmogorov_q(1.18 - 1e-9), kolmogorov_q(1.18 + 1e-9), 1e-8);
  EXPECT_DOUBLE_EQ(kolmogorov_q(0.0), 1.0);
}

TEST(UnitStatistics, KsTwoSampleHandComputed)
{
  // F_a - F_b after each merged point 1,2,2.5,3,3.5,4,5,6,7:
  // .25,.5,.3,.55,.35,.6,.4,.2,0 -> D = 0.6 (at x = 4)
  const auto r = ks_two_sample({4, 2, 3, 1}, {7, 2.5, 5, 3.5, 6});
  EXPECT_NEAR(r.d, 0.6, 1e-15);
  // n_e = 4*5/9, lambda = (sqrt(n_e) + 0.12 + 0.11/sqrt(n_e)) * 0.6 = 1.0107013369544116
  EXPECT_NEAR(r.p, 0.25870469671266844, 1e-12);
  // ties step both CDFs together: after x = 1: 2/3 - 1/3, after x = 2: 0
  EXPECT_NEAR(ks_two_sample({1, 1, 2}, {1, 2, 2}).d, 1.0 / 3.0, 1e-15);
  // identical samples
  const auto same = ks_two_sample({3, 1, 2}, {1, 2, 3});
  EXPECT_EQ(same.d, 0.0);
  EXPECT_EQ(same.p, 1.0);
  // disjoint samples
  EXPECT_EQ(ks_two_sample({0, 1}, {5, 6, 7}).d, 1.0);
  EXPECT_TRUE(std::isnan(ks_two_sample({}, {1.0}).d));
}

TEST(UnitStatistics, Wasserstein1HandComputed)
{
  // a shift by 5 moves every unit of mass 5
  EXPECT_NEAR(wasserstein1({0, 1, 3}, {5, 6, 8}), 5.0, 1e-14);
  // only the mass 1/3 at 3 moves to 4
  EXPECT_NEAR(wasserstein1({1, 2, 3}, {1, 2, 4}), 1.0 / 3.0, 1e-15);
  // {0, 1} against {0.5}: E|X - 0.5| = 0.5 (different sizes)
  EXPECT_NEAR(wasserstein1({0, 1}, {0.5}), 0.5, 1e-15);
  // symmetric, zero for equal samples, with ties
  EXPECT_NEAR(wasserstein1({2, 2, 7}, {1, 4}), wasserstein1({1, 4}, {2, 2, 7}), 1e-15);
  // {2,2,7} vs {1,4}: |F_a - F_b| = 1/2 on [1,2), 1/6 on [2,4), 1/3 on [4,7) -> 0.5 + 1/3 + 1
  EXPECT_NEAR(wasserstein1({2, 2, 7}, {1, 4}), 0.5 + 1.0 / 3.0 + 1.0, 1e-14);
  EXPECT_EQ(wasserstein1({1, 2, 2}, {2, 1, 2}), 0.0);
}

TEST(UnitStatistics, MomentsAndStandardErrorOfTheStd)
{
  const std::vector<double> x = {2, 4, 4, 4, 5, 5, 7, 9};
  EXPECT_DOUBLE_EQ(mean(x), 5.0);
  EXPECT_NEAR(sample_std(x), std::sqrt(32.0 / 7.0), 1e-14);
  EXPECT_TRUE(std::isnan(sample_std({1.0})));
  // normal kurtosis 3: SE(s) = s / sqrt(2 (n - 1))
  EXPECT_NEAR(std_error_of_std(2.0, 51, 3.0), 2.0 / std::sqrt(100.0), 1e-14);
  // heavier tails give a larger error; kurtosis of a two-point distribution is 1
  EXPECT_GT(std_error_of_std(2.0, 51, 6.0), std_error_of_std(2.0, 51, 3.0));
  // pooled: {-1,1,-1,1}, s^2 = 4/3: 4 (3/4)^2; {-1,1}, s^2 = 2: 2 (1/2)^2; over 6 samples
  EXPECT_NEAR(pooled_kurtosis({-1, 1, -1, 1}, {-1, 1}), (4 * 0.5625 + 2 * 0.25) / 6, 1e-14);
}

// The robust statistics of --robust-samples: median and MAD scale by hand, their normal-theory
// standard errors against simulation (4,000 sets of n = 201 normal samples: the asymptotic
// formulas hold within 5 % there; the standard error of a simulated sd over 4,000 sets is 1.1 %),
// and the breakdown that motivates them: 5 % gross errors (x2) move the mean and the std by
// many standard errors, the median and MAD scale by no more than their maximum bias.
TEST(UnitStatistics, RobustLocationAndScale)
{
  EXPECT_DOUBLE_EQ(median({3, 1, 2}), 2.0);
  EXPECT_DOUBLE_EQ(median({4, 1, 3, 2}), 2.5);
  EXPECT_TRUE(std::isnan(median({})));
  // {1, 2, 3, 4, 100}: median 3, deviations {2, 1, 0, 1, 97}, MAD 1
  EXPECT_NEAR(mad_sigma({1, 2, 3, 4, 100}), 1.482602218505602, 1e-12);
  EXPECT_TRUE(std::isnan(mad_sigma({1.0})));

  std::mt19937_64 rng(20261224);
  std::normal_distribution<double> z(10.0, 2.0);
  constexpr std::size_t n = 201, sets = 4000;
  std::vector<double> medians, scales;
  for (std::size_t s = 0; s < sets; ++s)
  {
    std::vector<double> x(n);
    for (double& v : x)
      v = z(rng);
    medians.push_back(median(x));
    scales.push_back(mad_sigma(x));
  }
  EXPECT_NEAR(mean(scales), 2.0, 0.02) << "consistent for the normal sigma";
  EXPECT_NEAR(sample_std(medians) / std_error_of_median(2.0, n), 1.0, 0.05);
  EXPECT_NEAR(sample_std(scales) / std_error_of_mad_sigma(2.0, n), 1.0, 0.05);

  std::vector<double> clean(2000), dirty;
  for (double& v : clean)
    v = z(rng);
  dirty = clean;
  for (std::size_t i = 0; i < dirty.size(); i += 20) // 5 %: a half turn counted as a whole one
    dirty[i] *= 2;
  const double se_mean = 2.0 / std::sqrt(2000.0), se_std = 2.0 / std::sqrt(2 * 1999.0);
  EXPECT_GT(std::abs(mean(dirty) - mean(clean)) / se_mean, 5.0);
  EXPECT_GT(std::abs(sample_std(dirty) - sample_std(clean)) / se_std, 5.0);
  // The robust shifts against their maximum bias under a fraction eps of gross errors on one
  // side (Huber 1964): the median moves to the 1 / (2 (1 - eps)) quantile, Phi^-1(0.5263) =
  // 0.066 sigma; the MAD's interval about it must hold half of all samples with none of the
  // errors, (1 - eps) (2 Phi(c) - 1) = 1/2, c = 0.716 against 0.6745 sigma: +6.2 %. 20 % margin
  // for the sample's own wiggle.
  const double sigma = 2.0;
  EXPECT_LT(std::abs(median(dirty) - median(clean)), 1.2 * 0.066 * sigma);
  EXPECT_LT(std::abs(mad_sigma(dirty) - mad_sigma(clean)), 1.2 * 0.062 * sigma);
}
