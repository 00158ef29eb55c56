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
constexpr std::uint64_t binomial_stream = 1, scalar_stream = 2, sample_stream = 3;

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

int whole_number(const Setting& s, const std::string& column, const char* what)
{
  const double v = s.get(column);
  if (!(v >= 1) || v != std::floor(v))
    throw InputError("setting (" + s.label() + "): " + column + " = " + format_number(v) +
                     " is not a whole number >= 1 (" + what + ")");
  return static_cast<int>(v);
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

MeasurementSet synthesize(const ModelCallback& model, const Overrides& hidden,
                          const std::vector<Setting>& settings,
                          const std::vector<std::string>& variables, const NoiseSpec& noise)
{
  if (noise.samples_per_test < 1 || noise.repetitions < 1)
    throw InputError("synth: repetitions and samples per test must be >= 1");
  if (noise.sample_relative_error < 0 || noise.scalar_relative_error < 0)
    throw InputError("synth: relative errors must be >= 0");
  Overrides all = hidden;
  all.insert(all.end(), noise.realisation_overrides.begin(), noise.realisation_overrides.end());
  const bool independent = !noise.independent_tests_key.empty();
  // tests per setting
  std::vector<int> tests(settings.size());
  for (std::size_t i = 0; i < settings.size(); ++i)
    tests[i] = settings[i].has(noise.repetitions_column)
                   ? whole_number(settings[i], noise.repetitions_column, "repetitions per setting")
                   : noise.repetitions;
  // runs[r][i]: the model output of test r at setting i (independent tests), or runs[0] = the
  // one run of every setting
  std::vector<std::vector<ModelOutput>> runs;
  const auto check = [&](const std::vector<ModelOutput>& out, std::size_t n)
  {
    if (out.size() != n)
      throw std::runtime_error("the model returned " + std::to_string(out.size()) + " outputs for " +
                               std::to_string(n) + " settings");
  };
  if (!independent)
  {
    runs.push_back(model(settings, all));
    check(runs[0], settings.size());
  }
  else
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
      check(out, subset.size());
      runs.emplace_back(settings.size());
      for (std::size_t j = 0; j < where.size(); ++j)
        runs.back()[where[j]] = out[j];
    }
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
    const Setting& s = settings[i];
    const int R = tests[i];
    const std::vector<ModelOutput>& out = runs[0];
    const std::uint64_t h = setting_seed(noise.seed, s);
    MeasuredSetting ms;
    ms.setting = s;
    ms.setting.variables.erase(noise.repetitions_column);
    std::vector<double> key;
    for (const auto& [name, v] : ms.setting.variables)
      key.push_back(v);
    if (!seen.insert(key).second)
      throw InputError("synth: two settings differ only in '" + noise.repetitions_column + "' (" +
                       ms.setting.label() + "); add a column that tells them apart");
    for (const auto& [name, x] : out[i].scalars)
    {
      const bool binomial =
          std::find(noise.binomial_observables.begin(), noise.binomial_observables.end(), name) !=
          noise.binomial_observables.end();
      MeanMeasurement m;
      m.n = R;
      if (binomial)
      {
        Random rng(observable_seed(h, binomial_stream, name));
        const int N = whole_number(s, noise.tubers_column, "tubers per test");
        const double trials = static_cast<double>(N) * R;
        double retained = 0;
        if (independent) // each run is one test: its value is what the test measures
          for (int r = 0; r < R; ++r)
            retained += N * run_value(runs[r][i], name) / 100;
        else
        {
          const double p = std::clamp(x.value / 100, 0.0, 1.0);
          for (int r = 0; r < R; ++r)
            retained += rng.binomial(N, p);
        }
        m.value = 100 * retained / trials;
        const double q = (retained + 0.5) / (trials + 1);
        m.uncertainty = 100 * std::sqrt(q * (1 - q) / trials);
      }
      else
      {
        Random rng(observable_seed(h, scalar_stream, name));
        const double e = noise.scalar_relative_error;
        double mean = x.value;
        if (independent)
        {
          mean = 0;
          for (int r = 0; r < R; ++r)
            mean += run_value(runs[r][i], name) / R;
        }
        m.value = mean * (1 + e * rng.normal() / std::sqrt(static_cast<double>(R)));
        m.uncertainty = e * std::abs(mean) / std::sqrt(static_cast<double>(R));
        if (!(m.uncertainty > 0))
          throw InputError("synth: observable '" + name + "' at setting (" + s.label() +
                           ") would get zero uncertainty (value 0 or scalar relative error 0)");
      }
      data.observables[name] = Kind::mean;
      ms.means[name] = m;
    }
    for (const auto& [name, pool] : out[i].samples)
    {
      data.observables[name] = Kind::sample;
      if (pool.empty() && !independent) // (independent tests: the other tests may have some)
        continue;
      Random rng(observable_seed(h, sample_stream, name));
      std::vector<double>& list = ms.samples[name];
      if (independent)
      {
        for (int r = 0; r < R; ++r)
        {
          // film min(samples per test, available) distinct tubers of test r (partial
          // Fisher-Yates shuffle: the first t entries are a uniform draw without replacement)
          std::vector<double> test = run_samples(runs[r][i], name);
          const std::size_t filmed =
              std::min(test.size(), static_cast<std::size_t>(noise.samples_per_test));
          for (std::size_t t = 0; t < filmed; ++t)
          {
            std::swap(test[t], test[t + rng.index(test.size() - t)]);
            list.push_back(test[t] * (1 + noise.sample_relative_error * rng.normal()));
          }
        }
        if (list.size() < minimum_samples_per_setting)
        {
          ms.samples.erase(name); // fewer than 2 filmed tubers: no spread, this setting not filmed
          continue;
        }
      }
      else
        for (int r = 0; r < R; ++r)
          for (int t = 0; t < noise.samples_per_test; ++t)
          {
            const double x = pool[rng.index(pool.size())];
            list.push_back(x * (1 + noise.sample_relative_error * rng.normal()));
          }
      if (list.size() < minimum_samples_per_setting)
        throw InputError("synth: " + std::to_string(list.size()) + " sample(s) of '" + name +
                         "' at setting (" + s.label() +
                         "); repetitions x samples per test must be >= " +
                         std::to_string(minimum_samples_per_setting));
    }
    if (!ms.means.empty() || !ms.samples.empty())
      data.settings.push_back(std::move(ms));
  }
  return data;
}
} // namespace tuberflow::validate
