#include "validate/synthesize.h"

#include "util/input_error.h"
#include "validate/measurement_csv.h"
#include "validate/random.h"

#include <algorithm>
#include <cmath>
#include <set>

namespace tuberflow::validate
{
namespace
{
/// Stream tags, so that the streams of different observables never coincide.
constexpr std::uint64_t binomial_stream = 1, scalar_stream = 2, sample_stream = 3,
                        day_stream = 4, outlier_stream = 5;

std::uint64_t setting_seed(std::uint64_t seed, const Setting& s)
{
  std::uint64_t h = mix64(seed);
  for (const auto& [name, v] : s.variables)
    h = hash_combine(h, hash_double(v));
  return h;
}

std::uint64_t observable_seed(std::uint64_t h, std::uint64_t stream, const std::string& name)
{
  h = hash_combine(h, stream);
  for (char c : name)
    h = hash_combine(h, static_cast<unsigned char>(c));
  return h;
}

/// The value of scalar observable `name` in one run (it must have it, as the first run has).
double run_value(const ModelOutput& out, const std::string& name)
{
  const auto it = out.scalars.find(name);
  if (it == out.scalars.end())
    throw std::runtime_error("synth: a test run of the model gave no '" + name + "'");
  return it->second.value;
}

/// The samples of sampled observable `name` in one run (none if it has none).
std::vector<double> run_samples(const ModelOutput& out, const std::string& name)
{
  const auto it = out.samples.find(name);
  return it == out.samples.end() ? std::vector<double>{} : it->second;
}
} // namespace

double day_offset(const NoiseSpec& noise, const std::string& observable, double day)
{
  const auto it = noise.day_offsets.find(observable);
  if (it == noise.day_offsets.end())
    return 0.0;
  const std::uint64_t h = hash_combine(mix64(noise.seed), hash_double(day));
  Random rng(observable_seed(h, day_stream, observable));
  return it->second * rng.normal();
}

int whole_number(const Setting& s, const std::string& column, const char* what)
{
  const double v = s.get(column);
  if (!(v >= 1) || v != std::floor(v))
    throw InputError("setting (" + s.label() + "): " + column + " = " + format_number(v) +
                     " is not a whole number >= 1 (" + what + ")");
  return static_cast<int>(v);
}

int tests_per_setting(const Setting& s, const NoiseSpec& noise)
{
  return s.has(noise.repetitions_column)
             ? whole_number(s, noise.repetitions_column, "repetitions per setting")
             : noise.repetitions;
}

bool is_binomial(const NoiseSpec& noise, const std::string& observable)
{
  return std::find(noise.binomial_observables.begin(), noise.binomial_observables.end(),
                   observable) != noise.binomial_observables.end();
}

double binomial_standard_error(double retained, double trials)
{
  const double q = (retained + 0.5) / (trials + 1);
  return 100 * std::sqrt(q * (1 - q) / trials);
}

namespace
{
/// The model runs: runs[r][i] is the output of test r at setting i (independent tests), or
/// runs[0] the one run of every setting.
using Runs = std::vector<std::vector<ModelOutput>>;

void check_count(const std::vector<ModelOutput>& out, std::size_t n)
{
  if (out.size() != n)
    throw std::runtime_error("the model returned " + std::to_string(out.size()) + " outputs for " +
                             std::to_string(n) + " settings");
}

/// Tests per setting: its repetitions column, or noise.repetitions.
std::vector<int> test_counts(const std::vector<Setting>& settings, const NoiseSpec& noise)
{
  std::vector<int> tests(settings.size());
  for (std::size_t i = 0; i < settings.size(); ++i)
    tests[i] = tests_per_setting(settings[i], noise);
  return tests;
}

/// Every test its own run, with the independent-tests key at its start value + r.
Runs independent_runs(const ModelCallback& model, const Overrides& all,
                      const std::vector<Setting>& settings, const std::vector<int>& tests,
                      const NoiseSpec& noise)
{
  auto k0 = std::find_if(all.begin(), all.end(),
                         [&](const auto& kv) { return kv.first == noise.independent_tests_key; });
  if (k0 == all.end() ||
      std::find_if(noise.realisation_overrides.begin(), noise.realisation_overrides.end(),
                   [&](const auto& kv) { return kv.first == noise.independent_tests_key; }) ==
          noise.realisation_overrides.end())
    throw InputError("synth: the independent-tests key '" + noise.independent_tests_key +
                     "' must be given a start value with --realisation KEY=V");
  const double start = k0->second;
  const int max_tests = *std::max_element(tests.begin(), tests.end());
  Runs runs;
  for (int r = 0; r < max_tests; ++r)
  {
    // only the settings that have a test r run it; the others keep an empty slot
    std::vector<Setting> subset;
    std::vector<std::size_t> where;
    for (std::size_t i = 0; i < settings.size(); ++i)
      if (tests[i] > r)
      {
        subset.push_back(settings[i]);
        where.push_back(i);
      }
    Overrides o = all;
    for (auto& kv : o)
      if (kv.first == noise.independent_tests_key)
        kv.second = start + r;
    const std::vector<ModelOutput> out = model(subset, o);
    check_count(out, subset.size());
    runs.emplace_back(settings.size());
    for (std::size_t j = 0; j < where.size(); ++j)
      runs.back()[where[j]] = out[j];
  }
  return runs;
}

/// What one setting's measurements are made from.
struct SettingDraw
{
  const Setting& setting;
  std::size_t index; ///< in the settings list
  int tests;         ///< R
  std::uint64_t seed;
  const Runs& runs;
  const NoiseSpec& noise;
  bool independent;
};

/// A binomial count (e.g. retained tubers of N per test, R tests) -> value in % and its error.
MeanMeasurement binomial_mean(const SettingDraw& d, const std::string& name, double model_value)
{
  MeanMeasurement m;
  m.n = d.tests;
  Random rng(observable_seed(d.seed, binomial_stream, name));
  const int N = whole_number(d.setting, d.noise.tubers_column, "tubers per test");
  const double trials = static_cast<double>(N) * d.tests;
  double retained = 0;
  if (d.independent) // each run is one test: its value is what the test measures
    for (int r = 0; r < d.tests; ++r)
      retained += N * run_value(d.runs[r][d.index], name) / 100;
  else
  {
    const double p = std::clamp(model_value / 100, 0.0, 1.0);
    for (int r = 0; r < d.tests; ++r)
      retained += rng.binomial(N, p);
  }
  m.value = 100 * retained / trials;
  m.uncertainty = binomial_standard_error(retained, trials);
  return m;
}

/// A scalar with a relative error e per test: the mean of R tests, value (1 + e z / sqrt(R)).
MeanMeasurement scalar_mean(const SettingDraw& d, const std::string& name, double model_value)
{
  MeanMeasurement m;
  m.n = d.tests;
  Random rng(observable_seed(d.seed, scalar_stream, name));
  const double e = d.noise.scalar_relative_error;
  const int R = d.tests;
  double mean = model_value;
  if (d.independent)
  {
    mean = 0;
    for (int r = 0; r < R; ++r)
      mean += run_value(d.runs[r][d.index], name) / R;
  }
  m.value = mean * (1 + e * rng.normal() / std::sqrt(static_cast<double>(R)));
  m.uncertainty = e * std::abs(mean) / std::sqrt(static_cast<double>(R));
  if (!(m.uncertainty > 0))
    throw InputError("synth: observable '" + name + "' at setting (" + d.setting.label() +
                     ") would get zero uncertainty (value 0 or scalar relative error 0)");
  return m;
}

/// The filmed samples of one setting: per test min(samples per test, available) distinct ones of
/// that test's run (independent tests; partial Fisher-Yates shuffle: the first t entries are a
/// uniform draw without replacement), or samples per test drawn from the one run's pool; each
/// with the relative measurement error. Empty when fewer than 2 were filmed (independent tests).
std::vector<double> filmed_samples(const SettingDraw& d, const std::string& name,
                                   const std::vector<double>& pool)
{
  Random rng(observable_seed(d.seed, sample_stream, name));
  const double e = d.noise.sample_relative_error;
  std::vector<double> list;
  if (d.independent)
  {
    for (int r = 0; r < d.tests; ++r)
    {
      std::vector<double> test = run_samples(d.runs[r][d.index], name);
      const std::size_t filmed =
          std::min(test.size(), static_cast<std::size_t>(d.noise.samples_per_test));
      for (std::size_t t = 0; t < filmed; ++t)
      {
        std::swap(test[t], test[t + rng.index(test.size() - t)]);
        list.push_back(test[t] * (1 + e * rng.normal()));
      }
    }
    if (list.size() < minimum_samples_per_setting)
      list.clear(); // fewer than 2 filmed tubers: no spread, this setting not filmed
    return list;
  }
  for (int r = 0; r < d.tests; ++r)
    for (int t = 0; t < d.noise.samples_per_test; ++t)
    {
      const double x = pool[rng.index(pool.size())];
      list.push_back(x * (1 + e * rng.normal()));
    }
  if (list.size() < minimum_samples_per_setting)
    throw InputError("synth: " + std::to_string(list.size()) + " sample(s) of '" + name +
                     "' at setting (" + d.setting.label() +
                     "); repetitions x samples per test must be >= " +
                     std::to_string(minimum_samples_per_setting));
  return list;
}

/// 1 + delta_d: the offset of observable `name` on the setting's day (1 without day offsets).
double day_factor(const SettingDraw& d, const std::string& name)
{
  const auto it = d.noise.day_offsets.find(name);
  if (it == d.noise.day_offsets.end())
    return 1.0;
  if (!d.setting.has(d.noise.day_column))
    throw InputError("synth: a day offset of '" + name + "' needs a day column '" +
                     d.noise.day_column + "' in the settings (setting " + d.setting.label() + ")");
  return 1 + day_offset(d.noise, name, d.setting.get(d.noise.day_column));
}

/// The systematic errors of the measurement on one setting: its day's offsets and the outliers.
void add_systematic_errors(const SettingDraw& d, MeasuredSetting& ms)
{
  for (auto& [name, m] : ms.means)
    m.value *= day_factor(d, name);
  for (auto& [name, list] : ms.samples)
  {
    const double f = day_factor(d, name);
    Random rng(observable_seed(d.seed, outlier_stream, name));
    for (double& x : list)
    {
      x *= f;
      if (d.noise.outlier_fraction > 0 && rng.uniform() < d.noise.outlier_fraction)
        x *= d.noise.outlier_factor;
    }
  }
}

/// The measurements of one setting (observables registered in `data`).
MeasuredSetting measure_setting(const SettingDraw& d, MeasurementSet& data)
{
  MeasuredSetting ms;
  ms.setting = d.setting;
  ms.setting.variables.erase(d.noise.repetitions_column);
  const ModelOutput& out = d.runs[0][d.index];
  for (const auto& [name, x] : out.scalars)
  {
    data.observables[name] = Kind::mean;
    ms.means[name] = is_binomial(d.noise, name) ? binomial_mean(d, name, x.value) : scalar_mean(d, name, x.value);
  }
  for (const auto& [name, pool] : out.samples)
  {
    data.observables[name] = Kind::sample;
    if (pool.empty() && !d.independent) // (independent tests: the other tests may have some)
      continue;
    std::vector<double> list = filmed_samples(d, name, pool);
    if (!list.empty())
      ms.samples[name] = std::move(list);
  }
  add_systematic_errors(d, ms);
  return ms;
}
} // namespace

MeasurementSet synthesize(const ModelCallback& model, const Overrides& hidden,
                          const std::vector<Setting>& settings,
                          const std::vector<std::string>& variables, const NoiseSpec& noise)
{
  if (noise.samples_per_test < 1 || noise.repetitions < 1)
    throw InputError("synth: repetitions and samples per test must be >= 1");
  if (noise.sample_relative_error < 0 || noise.scalar_relative_error < 0)
    throw InputError("synth: relative errors must be >= 0");
  if (!(noise.outlier_fraction >= 0 && noise.outlier_fraction <= 1))
    throw InputError("synth: the outlier fraction must lie in [0, 1]");
  for (const auto& [name, sd] : noise.day_offsets)
    if (!(sd >= 0 && sd < 1))
      throw InputError("synth: the day offset of '" + name + "' must lie in [0, 1)");
  Overrides all = hidden;
  all.insert(all.end(), noise.realisation_overrides.begin(), noise.realisation_overrides.end());
  const bool independent = !noise.independent_tests_key.empty();
  const std::vector<int> tests = test_counts(settings, noise);
  Runs runs;
  if (independent)
    runs = independent_runs(model, all, settings, tests, noise);
  else
  {
    runs.push_back(model(settings, all));
    check_count(runs[0], settings.size());
  }
  MeasurementSet data;
  data.source = "synthetic";
  // the repetitions column is part of the noise, not a setting variable: it becomes the n column
  for (const auto& v : variables)
    if (v != noise.repetitions_column)
      data.variables.push_back(v);
  std::set<std::vector<double>> seen;
  for (std::size_t i = 0; i < settings.size(); ++i)
  {
    const SettingDraw d{settings[i], i,     tests[i],   setting_seed(noise.seed, settings[i]),
                        runs,        noise, independent};
    std::vector<double> key;
    for (const auto& [name, v] : settings[i].variables)
      if (name != noise.repetitions_column)
        key.push_back(v);
    if (!seen.insert(key).second)
    {
      Setting s = settings[i];
      s.variables.erase(noise.repetitions_column);
      throw InputError("synth: two settings differ only in '" + noise.repetitions_column + "' (" +
                       s.label() + "); add a column that tells them apart");
    }
    MeasuredSetting ms = measure_setting(d, data);
    if (!ms.means.empty() || !ms.samples.empty())
      data.settings.push_back(std::move(ms));
  }
  return data;
}
} // namespace tuberflow::validate
