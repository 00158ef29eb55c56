// Several realisations per setting (realisations.h) and the design's expected measurement
// (design.h): the stated standard error of an average over R seeds matches the scatter of such
// averages over independent seed blocks; the expected data carry the planned measurement's
// uncertainty and the model's distribution.
#include "analytic_model.h"
#include "util/input_error.h"
#include "validate/design.h"
#include "validate/realisations.h"
#include "validate/statistics.h"
#include "test_helpers.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace tuberflow::validate;
using namespace tuberflow::validate::test;

namespace
{
Setting rig_like_setting()
{
  Setting s;
  s.variables = {{"belt_speed_m_per_min", 40}, {"head_angle_deg", 20}, {"base_height_mm", 1050},
                 {"tuber_count", 140}, {"mean_tuber_mass_g", 145}};
  return s;
}

ModelCallback analytic_callback()
{
  const analytic::Parameters base = analytic::default_parameters();
  return [base](const std::vector<Setting>& s, const Overrides& o)
  { return analytic::evaluate(base, s, o); };
}
} // namespace

TEST(UnitRealisations, StatedErrorIsTheScatterOfTheAverage)
{
  // The analytic model's noise at one setting is SE z(seed). Averages over R = 4 seeds, taken
  // over 300 disjoint seed blocks, must scatter as the stated sqrt(sum se^2) / R = SE / 2: the
  // sample standard deviation of 300 normal values is within 12 % of sigma with probability
  // > 0.999 (its relative standard error is 1 / sqrt(2 * 299) = 4.1 %).
  const ModelCallback model = analytic_callback();
  const std::vector<Setting> settings = {rig_like_setting()};
  const int R = 4, blocks = 300;
  std::vector<double> averages;
  double stated_sq = 0;
  for (int b = 0; b < blocks; ++b)
  {
    RealisationSpec spec;
    spec.count = R;
    spec.key = analytic::seed_key;
    spec.start = 1 + R * b;
    const auto out = with_realisations(model, spec)(settings, {});
    const ScalarOutput& t = out[0].scalars.at("relative_throughput");
    averages.push_back(t.value);
    stated_sq += t.standard_error * t.standard_error / blocks;
    if (b == 0) // the combination itself: sqrt(sum se_r^2) / R of the R single runs
    {
      double sum_sq = 0, sum = 0;
      for (int r = 0; r < R; ++r)
      {
        const ScalarOutput x = model(settings, {{analytic::seed_key, 1.0 + r}})[0].scalars.at(
            "relative_throughput");
        sum_sq += x.standard_error * x.standard_error;
        sum += x.value;
      }
      EXPECT_NEAR(t.standard_error, std::sqrt(sum_sq) / R, 1e-12);
      EXPECT_NEAR(t.value, sum / R, 1e-12);
    }
  }
  const double stated = std::sqrt(stated_sq); // (the model's se varies a little with its value)
  EXPECT_NEAR(stats::sample_std(averages), stated, 0.12 * stated);
}

TEST(UnitRealisations, SamplesArePooledAndSeedsAreCommon)
{
  const ModelCallback model = analytic_callback();
  const std::vector<Setting> settings = {rig_like_setting()};
  RealisationSpec spec;
  spec.count = 3;
  spec.key = analytic::seed_key;
  spec.start = 7;
  const auto pooled = with_realisations(model, spec)(settings, {});
  std::size_t n = 0;
  for (int r = 0; r < 3; ++r)
    n += model(settings, {{analytic::seed_key, 7.0 + r}})[0].samples.at("omega_after_impact").size();
  EXPECT_EQ(pooled[0].samples.at("omega_after_impact").size(), n);
  // common random numbers: a parameter change moves the average by the model's change, not by
  // noise (the analytic model's noise depends on the seed only)
  const Overrides on = {{analytic::rolling_key, 0.02}};
  const auto a = with_realisations(model, spec)(settings, on);
  const auto b = model(settings, on);
  const auto b0 = model(settings, {});
  const double change = a[0].scalars.at("relative_throughput").value -
                        pooled[0].scalars.at("relative_throughput").value;
  const double one_seed = b[0].scalars.at("relative_throughput").value -
                          b0[0].scalars.at("relative_throughput").value;
  EXPECT_NEAR(change, one_seed, 0.05 * std::abs(one_seed));
  // the realisations own their key
  EXPECT_THROW(with_realisations(model, spec)(settings, {{analytic::seed_key, 3.0}}),
               tuberflow::InputError);
  EXPECT_THROW(parse_realisations("0,Analytic model/seed"), tuberflow::InputError);
  EXPECT_THROW(parse_realisations("2"), tuberflow::InputError);
  EXPECT_EQ(parse_realisations("5,Paper1 rig/seed").key, "Paper1 rig/seed");
}

TEST(UnitDesign, ExpectedMeasurementHasThePlannedUncertainty)
{
  ModelOutput out;
  out.scalars["relative_throughput"] = {30.0, 1.0};
  out.scalars["mass_flow"] = {2.0, 0.1};
  for (int i = 0; i < 400; ++i) // a uniform spread on [10, 20]: mean 15, sd 10/sqrt(12)
    out.samples["omega"].push_back(10 + 10 * (i + 0.5) / 400);
  Setting s;
  s.variables = {{"tuber_count", 100}, {"repetitions", 4}};
  NoiseSpec noise;
  noise.binomial_observables = {"relative_throughput"};
  noise.scalar_relative_error = 0.02;
  noise.samples_per_test = 10;
  noise.sample_relative_error = 0.05;
  const MeasuredSetting m = expected_measurement(out, s, noise);
  EXPECT_FALSE(m.setting.has("repetitions"));
  const MeanMeasurement& t = m.means.at("relative_throughput");
  EXPECT_DOUBLE_EQ(t.value, 30.0);
  // binomial over 100 tubers x 4 tests, q = (120 + 1/2) / 401
  const double q = 120.5 / 401;
  EXPECT_NEAR(t.uncertainty, 100 * std::sqrt(q * (1 - q) / 400), 1e-12);
  EXPECT_NEAR(m.means.at("mass_flow").uncertainty, 0.02 * 2.0 / 2, 1e-12);
  const std::vector<double>& w = m.samples.at("omega");
  ASSERT_EQ(w.size(), 40u); // 4 tests x 10 filmed
  EXPECT_NEAR(stats::mean(w), 15.0, 1e-9);
  // spread widened by the sample error as compare widens the model's: s^2 + e^2 mean(x^2)
  double mean_sq = 0;
  for (double x : out.samples["omega"])
    mean_sq += x * x / 400;
  const double s_model = stats::sample_std(out.samples["omega"]);
  EXPECT_NEAR(stats::sample_std(w), std::sqrt(s_model * s_model + 0.0025 * mean_sq), 1e-9);
}
