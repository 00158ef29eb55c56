#include "validate/nuisance.h"

#include "util/input_error.h"
#include "validate/measurement_csv.h"

#include <cmath>
#include <map>

namespace tuberflow::validate
{
const char* const nuisance_prefix = "Nuisance/";

namespace
{
const std::string scale_suffix = "/scale bias";

/// The observable of "Nuisance/<observable>/scale bias"; throws InputError for any other key.
std::string observable_of(const std::string& key)
{
  const std::string prefix = nuisance_prefix;
  if (key.size() > prefix.size() + scale_suffix.size() &&
      key.compare(key.size() - scale_suffix.size(), scale_suffix.size(), scale_suffix) == 0)
    return key.substr(prefix.size(), key.size() - prefix.size() - scale_suffix.size());
  throw InputError("'" + key + "': the nuisance keys are Nuisance/<observable>/scale bias");
}

void check_bias(const std::string& key, double b)
{
  if (!(b > -1) || !std::isfinite(b))
    throw InputError(key + " = " + format_number(b) + ": a scale bias must be > -1");
}
} // namespace

bool is_nuisance_key(const std::string& key)
{
  return key.rfind(nuisance_prefix, 0) == 0;
}

ModelCallback with_nuisance(ModelCallback model)
{
  return [model = std::move(model)](const std::vector<Setting>& settings, const Overrides& o)
  {
    Overrides passed;
    std::map<std::string, double> scale; // observable -> 1 + b (the last override of a key wins)
    for (const auto& [key, value] : o)
    {
      if (!is_nuisance_key(key))
      {
        passed.emplace_back(key, value);
        continue;
      }
      check_bias(key, value);
      scale[observable_of(key)] = 1 + value;
    }
    std::vector<ModelOutput> out = model(settings, passed);
    for (const auto& [name, f] : scale)
    {
      bool found = false;
      for (ModelOutput& m : out)
      {
        if (const auto it = m.scalars.find(name); it != m.scalars.end())
        {
          it->second.value *= f;
          it->second.standard_error *= f;
          found = true;
        }
        if (const auto it = m.samples.find(name); it != m.samples.end())
        {
          for (double& x : it->second)
            x *= f;
          found = true;
        }
      }
      if (!found)
        throw InputError(std::string(nuisance_prefix) + name + scale_suffix +
                         ": the model has no observable '" + name + "'");
    }
    return out;
  };
}

Model with_nuisance_keys(Model model)
{
  auto base_value = model.base_value;
  auto check_value = model.check_value;
  model.base_value = [base_value](const std::string& key)
  {
    if (is_nuisance_key(key))
    {
      observable_of(key);
      return 0.0;
    }
    if (!base_value)
      throw InputError("this model cannot take declared candidate effects");
    return base_value(key);
  };
  model.check_value = [check_value](const std::string& key, double v)
  {
    if (is_nuisance_key(key))
      return check_bias(key, v);
    if (!check_value)
      throw InputError("this model cannot take declared candidate effects");
    check_value(key, v);
  };
  return model;
}
} // namespace tuberflow::validate
