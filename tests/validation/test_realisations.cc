// Several realisations per setting (realisations.h) and the design (design.h): the stated
// standard error of an average over R seeds matches the scatter of such averages over
// independent seed blocks; the expected data carry the planned measurement's uncertainty and the
// model's distribution; the gain is the rival's refitted chi^2 (closed form on a linear model).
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
  EXPECT_EQ(parse_realisations("5,Paper1 rig/seed").step, 1.0);
}

// A placement key instead of a seed (R,KEY,STEP): realisation r runs with KEY = V0 + r STEP.
TEST(UnitRealisations, StepSetsTheKeyAtEvenSpacing)
{
  const RealisationSpec p = parse_realisations("3,Paper2 separator/agglomerate start,0.002");
  EXPECT_EQ(p.count, 3);
  EXPECT_EQ(p.key, "Paper2 separator/agglomerate start");
  EXPECT_EQ(p.step, 0.002);
  EXPECT_THROW(parse_realisations("3,Paper2 separator/agglomerate start,0"), tuberflow::InputError);
  EXPECT_THROW(parse_realisations("3,Paper2 separator/agglomerate start,x"), tuberflow::InputError);
  EXPECT_THROW(parse_realisations("3,,0.002"), tuberflow::InputError);
  // a model that records the key's values: V0, V0 + STEP, V0 + 2 STEP; the mean of its value
  RealisationSpec spec = p;
  spec.start = 0.03;
  std::vector<double> seen;
  const ModelCallback record = [&](const std::vector<Setting>& settings, const Overrides& o)
  {
    seen.push_back(o.back().second);
    std::vector<ModelOutput> out(settings.size());
    out[0].scalars["x"] = {o.back().second, 1.0};
    return out;
  };
  const auto out = with_realisations(record, spec)({Setting{}}, {});
  ASSERT_EQ(seen.size(), 3u);
  EXPECT_EQ(seen[0], 0.03);
  EXPECT_EQ(seen[1], 0.03 + 1 * 0.002);
  EXPECT_EQ(seen[2], 0.03 + 2 * 0.002);
  EXPECT_NEAR(out[0].scalars.at("x").value, 0.032, 1e-15);
  EXPECT_NEAR(out[0].scalars.at("x").standard_error, std::sqrt(3.0) / 3.0, 1e-15);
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

TEST(UnitDesign, GainIsTheRivalsRefittedChi2OnALinearModel)
{
  // y = 1 + a x + b x^2 (no model noise); candidate A moves a, B moves b. The data: y(1) = 1.5
  // +- 0.1, where A (a = 0.5) and B (b = 0.5) agree. At x = 2 they part (A: 2, B: 3); at x = 1
  // they agree, so a setting there gains nothing. For truth T and rival W, W refitted linearly to
  // the datum and T's expected y(2) (sigma = e |y_T| / sqrt(R)) leaves
  //   g = |r|^2 - (J^T r)^2 / (J^T J),  r = (0, (y_W - y_T) / sigma),  J = (1 / u, x^k / sigma),
  // the closed form of a one-parameter least-squares fit (k = 1 for a, 2 for b).
  const ModelCallback model = [](const std::vector<Setting>& st, const Overrides& o)
  {
    double a = 0, b = 0;
    for (const auto& [k, v] : o)
    {
      if (k == "A/a")
        a = v;
      else if (k == "B/b")
        b = v;
    }
    std::vector<ModelOutput> out(st.size());
    for (std::size_t i = 0; i < st.size(); ++i)
    {
      const double x = st[i].get("x");
      out[i].scalars["y"] = {1 + a * x + b * x * x, 0.0};
    }
    return out;
  };
  MeasurementSet data;
  data.source = "toy";
  data.variables = {"x"};
  data.observables["y"] = Kind::mean;
  MeasuredSetting ms;
  ms.setting.variables = {{"x", 1.0}};
  const double u = 0.1;
  ms.means["y"] = {1.5, u, 5, 2};
  data.settings.push_back(ms);
  const Effect A{"A", "", {{"A/a", 0.0, -10.0, 10.0, 0.1}}, ""};
  const Effect B{"B", "", {{"B/b", 0.0, -10.0, 10.0, 0.1}}, ""};
  const std::vector<Hypothesis> h = {{A, {0.5}, 0.0}, {B, {0.5}, 0.0}};
  std::vector<Setting> grid(2);
  grid[0].variables = {{"x", 1.0}, {"repetitions", 4}};
  grid[1].variables = {{"x", 2.0}, {"repetitions", 4}};
  DesignOptions opt;
  opt.proposals = 1;
  opt.noise.binomial_observables.clear();
  opt.noise.scalar_relative_error = 0.05;
  const Design d = propose_design(data, model, h, grid, opt);
  auto closed_form = [&](double y_truth, double y_rival, int power)
  {
    const double sigma = 0.05 * y_truth / 2;
    const double r2 = (y_rival - y_truth) / sigma, j1 = 1 / u, j2 = std::pow(2.0, power) / sigma;
    return r2 * r2 - (j2 * r2) * (j2 * r2) / (j1 * j1 + j2 * j2);
  };
  ASSERT_EQ(d.proposed.size(), 1u);
  EXPECT_EQ(d.proposed[0].grid_index, 1u); // x = 2, where the candidates part
  for (const PairGain& g : d.grid[1].alone)
  {
    const double expected =
        g.truth == "A" ? closed_form(2.0, 3.0, 2) : closed_form(3.0, 2.0, 1);
    EXPECT_NEAR(g.gain, expected, 1e-6 * expected) << g.truth << " true";
    EXPECT_EQ(g.noise_floor, 0.0);
  }
  for (const PairGain& g : d.grid[0].alone) // x = 1: both predict 1.5
    EXPECT_NEAR(g.gain, 0.0, 1e-9);
  EXPECT_EQ(d.model_runs, 2 + 2 * (1 + 1));
}
