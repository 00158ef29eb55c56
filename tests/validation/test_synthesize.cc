// Synthetic data: deterministic for a seed, in the measurement format, with the noise of the spec
// (binomial throughput over tubers x repetitions, 10 filmed tubers per test).
#include "analytic_model.h"
#include "util/input_error.h"
#include "validate/distributed_model.h"
#include "validate/random.h"
#include "validate/statistics.h"
#include "test_helpers.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

using namespace tuberflow::validate;
using namespace tuberflow::validate::test;

namespace
{
std::string slurp(const std::string& path)
{
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}
} // namespace

TEST(UnitSynthesize, DeterministicForASeedAndReadable)
{
  const Overrides hidden = {{analytic::rolling_key, 0.05}};
  const auto a = synthetic_data(hidden, 7), b = synthetic_data(hidden, 7),
             c = synthetic_data(hidden, 8);
  write_measurements(work_dir + "/synth_a.csv", a, {"a"});
  write_measurements(work_dir + "/synth_b.csv", b, {"a"});
  write_measurements(work_dir + "/synth_c.csv", c, {"a"});
  EXPECT_EQ(slurp(work_dir + "/synth_a.csv"), slurp(work_dir + "/synth_b.csv"));
  EXPECT_NE(slurp(work_dir + "/synth_a.csv"), slurp(work_dir + "/synth_c.csv"));

  const MeasurementSet m = read_measurements(work_dir + "/synth_a.csv");
  ASSERT_EQ(m.settings.size(), 23u);
  // the repetitions column became n
  EXPECT_EQ(std::count(m.variables.begin(), m.variables.end(), "repetitions"), 0);
  EXPECT_EQ(m.variables.size(), 5u);
  const auto settings = paper1_settings();
  for (std::size_t i = 0; i < m.settings.size(); ++i)
  {
    const int R = static_cast<int>(settings[i].get("repetitions"));
    const double N = settings[i].get("tuber_count");
    const auto& t = m.settings[i].means.at("relative_throughput");
    EXPECT_EQ(t.n, R);
    // a whole number of retained tubers out of N R
    const double k = t.value / 100 * N * R;
    EXPECT_NEAR(k, std::round(k), 1e-6);
    EXPECT_GT(t.uncertainty, 0);
    // 10 filmed tubers per test where the model gives omega samples (head angle <= 22.5 deg)
    const bool filmed = settings[i].get("head_angle_deg") <= analytic::omega_max_head_angle;
    EXPECT_EQ(m.settings[i].samples.count("omega_after_impact"), filmed ? 1u : 0u);
    if (filmed)
    {
      EXPECT_EQ(m.settings[i].samples.at("omega_after_impact").size(),
                static_cast<std::size_t>(10 * R));
    }
  }
}

TEST(UnitSynthesize, BinomialNoiseHasTheBinomialSpread)
{
  // one setting, many seeds: the spread of T over seeds is the binomial 100 sqrt(p(1-p)/(N R))
  Setting s;
  s.variables = {{"tuber_count", 100}, {"repetitions", 4}};
  const ModelCallback model = [](const std::vector<Setting>& st, const Overrides&)
  {
    std::vector<ModelOutput> o(st.size());
    for (auto& x : o)
      x.scalars["relative_throughput"] = {30.0, 0.0};
    return o;
  };
  double sum = 0, sum2 = 0;
  const int seeds = 2000;
  for (int seed = 0; seed < seeds; ++seed)
  {
    NoiseSpec n;
    n.seed = static_cast<std::uint64_t>(seed);
    const auto m = synthesize(model, {}, {s}, {"tuber_count", "repetitions"}, n);
    const double t = m.settings[0].means.at("relative_throughput").value;
    sum += t;
    sum2 += t * t;
  }
  const double mean = sum / seeds, sd = std::sqrt(sum2 / seeds - mean * mean);
  const double expected = 100 * std::sqrt(0.3 * 0.7 / 400);
  EXPECT_NEAR(mean, 30.0, 4 * expected / std::sqrt(seeds));
  EXPECT_NEAR(sd, expected, 0.05 * expected);
}

TEST(UnitSynthesize, RandomIsPortable)
{
  // the generator's first numbers are fixed (mt19937_64 is specified by the standard)
  Random r(42);
  const double u = r.uniform();
  EXPECT_GE(u, 0.0);
  EXPECT_LT(u, 1.0);
  Random r2(42);
  EXPECT_EQ(r2.uniform(), u);
  double s = 0;
  Random g(3);
  for (int i = 0; i < 20000; ++i)
    s += g.normal();
  EXPECT_NEAR(s / 20000, 0.0, 4 / std::sqrt(20000.0));
}

TEST(UnitDistributedModel, SerialisationRoundTrip)
{
  ModelOutput o;
  o.scalars["relative_throughput"] = {61.5, 1.25};
  o.scalars["x"] = {-1e300, 0};
  o.samples["omega_after_impact"] = {1.5, 2.5, 1e-12};
  o.samples["empty"] = {};
  const ModelOutput r = deserialize(serialize(o));
  EXPECT_EQ(r.scalars.at("relative_throughput").value, 61.5);
  EXPECT_EQ(r.scalars.at("relative_throughput").standard_error, 1.25);
  EXPECT_EQ(r.scalars.at("x").value, -1e300);
  EXPECT_EQ(r.samples.at("omega_after_impact"), o.samples.at("omega_after_impact"));
  EXPECT_TRUE(r.samples.at("empty").empty());
  EXPECT_THROW(deserialize(serialize(o).substr(0, 20)), std::runtime_error);
}

TEST(UnitDistributedModel, OneRankGivesTheModelsOutputs)
{
  ensure_mpi();
  const std::string prm = data_dir + "/analytic.prm";
  DistributedModel dm(analytic::factory(), prm, MPI_COMM_WORLD, 1);
  const auto settings = paper1_settings();
  const auto direct = analytic::make_model(prm).evaluate(settings, {{analytic::spread_key, 0.1}});
  const auto via = dm.callback()(settings, {{analytic::spread_key, 0.1}});
  ASSERT_EQ(via.size(), direct.size());
  for (std::size_t i = 0; i < via.size(); ++i)
  {
    EXPECT_EQ(via[i].scalars.at("relative_throughput").value,
              direct[i].scalars.at("relative_throughput").value);
    EXPECT_EQ(via[i].samples, direct[i].samples);
  }
  EXPECT_EQ(dm.runs(), 1);
  EXPECT_THROW(DistributedModel(analytic::factory(), prm, MPI_COMM_WORLD, 2),
               tuberflow::InputError);
  // model errors keep their kind
  EXPECT_THROW(dm.callback()(settings, {{"No/such key", 1}}), tuberflow::InputError);
}

TEST(UnitAnalyticModel, ParameterFileAndCatalogue)
{
  EXPECT_NO_THROW(check_catalogue(analytic::catalogue()));
  const auto p = analytic::read_parameters(data_dir + "/analytic.prm");
  EXPECT_EQ(p.at(analytic::runs_key), 40);
  const std::string bad =
      write_file("bad_analytic.prm", "subsection Analytic model\n  set sed = 3\nend\n");
  EXPECT_THROW(analytic::read_parameters(bad), tuberflow::InputError);
  const std::string neg =
      write_file("neg_analytic.prm",
                 "subsection Materials\n subsection potato\n  set mass spread = -1\n end\nend\n");
  EXPECT_THROW(analytic::read_parameters(neg), tuberflow::InputError);
  // a setting without a variable the model needs
  Setting s;
  s.variables = {{"belt_speed_m_per_min", 20}};
  EXPECT_THROW(analytic::evaluate(p, {s}, {}), tuberflow::InputError);
}

TEST(UnitSynthesize, IndependentTestsAreOneModelRunEach)
{
  // A model whose run depends on its seed key only: test r gets seed 7 + r, its throughput is
  // the seed, and its samples are 100 seed + 0, 1, ... (3 of them for odd seeds, 1 for even).
  const std::string key = "Rig/seed";
  std::vector<double> seeds_seen;
  const ModelCallback model = [&](const std::vector<Setting>& st, const Overrides& o)
  {
    double seed = -1;
    for (const auto& [k, v] : o)
      if (k == key)
        seed = v;
    seeds_seen.push_back(seed);
    std::vector<ModelOutput> out(st.size());
    for (auto& x : out)
    {
      x.scalars["relative_throughput"] = {seed, 0.0};
      const int n = static_cast<int>(seed) % 2 == 1 ? 3 : 1;
      for (int j = 0; j < n; ++j)
        x.samples["omega"].push_back(100 * seed + j);
    }
    return out;
  };
  Setting a, b;
  a.variables = {{"tuber_count", 40}, {"repetitions", 3}, {"x", 1}};
  b.variables = {{"tuber_count", 40}, {"repetitions", 1}, {"x", 2}};
  NoiseSpec noise;
  noise.samples_per_test = 2;
  noise.sample_relative_error = 0;
  noise.realisation_overrides = {{key, 7}};
  noise.independent_tests_key = key;
  const MeasurementSet m = synthesize(model, {}, {a, b}, {"tuber_count", "repetitions", "x"}, noise);
  // 3 model calls: tests 0, 1, 2 at seeds 7, 8, 9 (setting b takes part in the first only)
  EXPECT_EQ(seeds_seen, (std::vector<double>{7, 8, 9}));
  ASSERT_EQ(m.settings.size(), 2u);
  // throughput = the mean of the tests' values, uncertainty binomial over N R tubers
  const auto& ta = m.settings[0].means.at("relative_throughput");
  EXPECT_DOUBLE_EQ(ta.value, 8.0);
  EXPECT_EQ(ta.n, 3);
  const double q = (40 * 3 * 0.08 + 0.5) / (40 * 3 + 1);
  EXPECT_NEAR(ta.uncertainty, 100 * std::sqrt(q * (1 - q) / 120), 1e-12);
  EXPECT_DOUBLE_EQ(m.settings[1].means.at("relative_throughput").value, 7.0);
  // filmed: 2 distinct tubers of each odd-seed test, the 1 tuber of the even one
  std::vector<double> w = m.settings[0].samples.at("omega");
  std::sort(w.begin(), w.end());
  ASSERT_EQ(w.size(), 5u);
  EXPECT_EQ(w[2], 800.0);
  EXPECT_NE(w[0], w[1]); // without replacement
  EXPECT_NE(w[3], w[4]);
  for (double x : w)
    EXPECT_TRUE(std::floor(x / 100) == 7 || std::floor(x / 100) == 8 || std::floor(x / 100) == 9);
  // setting b: one test, 2 of its 3 tubers
  EXPECT_EQ(m.settings[1].samples.at("omega").size(), 2u);

  // the key needs a start value from --realisation
  noise.realisation_overrides.clear();
  EXPECT_THROW(synthesize(model, {}, {a, b}, {"tuber_count", "repetitions", "x"}, noise),
               tuberflow::InputError);
}

TEST(UnitSynthesize, DayOffsetsAreSharedWithinADayAndHaveTheirSpread)
{
  // a noiseless scalar (relative error 1e-12): the measured value is x (1 + delta_day) exactly
  const ModelCallback model = [](const std::vector<Setting>& st, const Overrides&)
  {
    std::vector<ModelOutput> o(st.size());
    for (auto& x : o)
      x.scalars["mass_flow"] = {2.0, 0.0};
    return o;
  };
  NoiseSpec n;
  n.binomial_observables.clear();
  n.scalar_relative_error = 1e-12;
  n.day_offsets["mass_flow"] = 0.1;
  std::vector<Setting> settings;
  const int days = 1000;
  for (int d = 0; d < days; ++d)
    for (int k = 0; k < 2; ++k) // two settings per day
    {
      Setting s;
      s.variables = {{"x", double(k)}, {"day", double(d)}};
      settings.push_back(s);
    }
  const auto m = synthesize(model, {}, settings, {"x", "day"}, n);
  ASSERT_EQ(m.settings.size(), settings.size());
  std::vector<double> delta;
  for (std::size_t i = 0; i < m.settings.size(); i += 2)
  {
    const double a = m.settings[i].means.at("mass_flow").value;
    const double b = m.settings[i + 1].means.at("mass_flow").value;
    EXPECT_NEAR(a, b, 1e-9); // the same day, the same offset
    delta.push_back(a / 2.0 - 1);
    EXPECT_NEAR(delta.back(), day_offset(n, "mass_flow", m.settings[i].setting.get("day")), 1e-9);
  }
  // the sd of 1000 normal draws is within 10 % of sigma (relative standard error 2.2 %)
  EXPECT_NEAR(stats::sample_std(delta), 0.1, 0.01);
  EXPECT_NEAR(stats::mean(delta), 0.0, 4 * 0.1 / std::sqrt(double(days)));
  // a day offset needs the day column
  Setting no_day;
  no_day.variables = {{"x", 0.0}};
  EXPECT_THROW(synthesize(model, {}, {no_day}, {"x"}, n), tuberflow::InputError);
}

TEST(UnitSynthesize, OutliersAreTheStatedFractionOfTheSamples)
{
  const ModelCallback model = [](const std::vector<Setting>& st, const Overrides&)
  {
    std::vector<ModelOutput> o(st.size());
    for (auto& x : o)
      x.samples["omega"] = std::vector<double>(50, 10.0);
    return o;
  };
  NoiseSpec n;
  n.binomial_observables.clear();
  n.sample_relative_error = 0;
  n.outlier_fraction = 0.05;
  n.outlier_factor = 2;
  std::vector<Setting> settings;
  for (int i = 0; i < 400; ++i)
  {
    Setting s;
    s.variables = {{"x", double(i)}};
    settings.push_back(s);
  }
  const auto m = synthesize(model, {}, settings, {"x"}, n);
  std::size_t total = 0, outliers = 0;
  for (const auto& ms : m.settings)
    for (double x : ms.samples.at("omega"))
    {
      ++total;
      ASSERT_TRUE(x == 10.0 || x == 20.0) << x;
      outliers += x == 20.0;
    }
  // 20,000 samples: the count is binomial, sd sqrt(N f (1 - f)) = 30.8; within 4 sd
  const double N = double(total), f = 0.05;
  EXPECT_NEAR(double(outliers), N * f, 4 * std::sqrt(N * f * (1 - f)));
}
