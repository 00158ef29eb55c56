#include "validate/realisations.h"

#include "util/input_error.h"
#include "util/text.h"

#include <cmath>
#include <stdexcept>

namespace tuberflow::validate
{
RealisationSpec parse_realisations(const std::string& text)
{
  RealisationSpec s;
  s.origin = "--realisations " + text;
  const auto comma = text.find(',');
  double r = 0;
  if (comma == std::string::npos || !util::parse_finite(text.substr(0, comma), r))
    throw InputError(s.origin + ": expected R,KEY[,STEP] (R realisations per setting, KEY the "
                                ".prm key of the seed, e.g. 4,Paper1 rig/seed)");
  if (r != std::floor(r) || r < 1 || r > 1000)
    throw InputError(s.origin + ": R = " + text.substr(0, comma) +
                     " must be a whole number in [1, 1000]");
  s.count = static_cast<int>(r);
  s.key = text.substr(comma + 1);
  // an optional step after a second comma: KEY at V0 + r STEP (a placement, not a seed)
  if (const auto second = s.key.rfind(','); second != std::string::npos)
  {
    const std::string step = s.key.substr(second + 1);
    s.key = s.key.substr(0, second);
    if (!util::parse_finite(step, s.step) || s.step == 0)
      throw InputError(s.origin + ": STEP = '" + step +
                       "' must be a finite non-zero number (KEY is set to V0 + r STEP)");
  }
  if (s.key.empty())
    throw InputError(s.origin + ": no key after the comma");
  return s;
}

namespace
{
/// Adds run r to the sum of the runs (scalars: value and se^2 summed; samples appended).
void accumulate(std::vector<ModelOutput>& sum, const std::vector<ModelOutput>& run, bool first)
{
  if (run.size() != sum.size())
    throw std::runtime_error("the model returned " + std::to_string(run.size()) +
                             " outputs for " + std::to_string(sum.size()) + " settings");
  for (std::size_t i = 0; i < run.size(); ++i)
  {
    for (const auto& [name, x] : run[i].scalars)
    {
      if (!first && !sum[i].scalars.count(name))
        throw std::runtime_error("realisations: a run lacks the scalar '" + name + "'");
      ScalarOutput& s = sum[i].scalars[name];
      s.value += x.value;
      s.standard_error += x.standard_error * x.standard_error;
    }
    for (const auto& [name, list] : run[i].samples)
    {
      auto& pooled = sum[i].samples[name];
      pooled.insert(pooled.end(), list.begin(), list.end());
    }
  }
}
} // namespace

ModelCallback with_realisations(ModelCallback model, const RealisationSpec& spec)
{
  if (spec.count <= 1)
    return model;
  return [model = std::move(model), spec](const std::vector<Setting>& settings,
                                          const Overrides& overrides)
  {
    for (const auto& kv : overrides)
      if (kv.first == spec.key)
        throw InputError(spec.origin + ": '" + spec.key +
                         "' is the realisation key; it cannot also be overridden");
    std::vector<ModelOutput> sum(settings.size());
    for (int r = 0; r < spec.count; ++r)
    {
      Overrides o = overrides;
      o.emplace_back(spec.key, spec.start + r * spec.step);
      std::vector<ModelOutput> run = model(settings, o);
      accumulate(sum, run, r == 0);
      for (std::size_t i = 0; i < run.size(); ++i) // kept for the scatter of differences
        sum[i].realisations.push_back(std::move(run[i]));
    }
    const double R = spec.count;
    for (ModelOutput& m : sum)
      for (auto& [name, s] : m.scalars)
      {
        s.value /= R;                                  // mean of the R runs
        s.standard_error = std::sqrt(s.standard_error) / R; // sqrt(sum se_r^2) / R
      }
    return sum;
  };
}
} // namespace tuberflow::validate
