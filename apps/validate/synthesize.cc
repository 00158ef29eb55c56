#include "synthesize.h"

#include "cli.h"
#include "measurement_csv.h"
#include "random.h"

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
  const std::vector<ModelOutput> out = model(settings, all);
  if (out.size() != settings.size())
    throw std::runtime_error("the model returned " + std::to_string(out.size()) + " outputs for " +
                             std::to_string(settings.size()) + " settings");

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
    const int R = s.has(noise.repetitions_column)
                      ? whole_number(s, noise.repetitions_column, "repetitions per setting")
                      : noise.repetitions;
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
        const double p = std::clamp(x.value / 100, 0.0, 1.0);
        int retained = 0;
        for (int r = 0; r < R; ++r)
          retained += rng.binomial(N, p);
        const double trials = static_cast<double>(N) * R;
        m.value = 100 * retained / trials;
        const double q = (retained + 0.5) / (trials + 1);
        m.uncertainty = 100 * std::sqrt(q * (1 - q) / trials);
      }
      else
      {
        Random rng(observable_seed(h, scalar_stream, name));
        const double e = noise.scalar_relative_error;
        m.value = x.value * (1 + e * rng.normal() / std::sqrt(static_cast<double>(R)));
        m.uncertainty = e * std::abs(x.value) / std::sqrt(static_cast<double>(R));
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
      if (pool.empty())
        continue;
      Random rng(observable_seed(h, sample_stream, name));
      std::vector<double>& list = ms.samples[name];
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
