#include "validate/nuisance.h"

#include "util/input_error.h"
#include "validate/measurement_csv.h"
#include "util/text.h"

#include <cmath>
#include <map>

namespace tuberflow::validate
{
const char* const nuisance_prefix = "Nuisance/";

namespace
{
const std::string scale_suffix = "/scale bias";
const std::string day_infix = "/scale bias on day ";

/// What a nuisance key scales: an observable, on every day or on one.
struct Target
{
  std::string observable;
  bool one_day = false;
  double day = 0;
};

/// "Nuisance/<observable>/scale bias" or ".../scale bias on day <d>"; InputError for any other.
Target target_of(const std::string& key)
{
  const std::string prefix = nuisance_prefix;
  Target t;
  if (const auto at = key.find(day_infix); at != std::string::npos && at > prefix.size())
  {
    t.observable = key.substr(prefix.size(), at - prefix.size());
    t.one_day = true;
    if (!util::parse_finite(key.substr(at + day_infix.size()), t.day))
      throw InputError("'" + key + "': the day after 'on day' must be a number (the value of "
                                   "the data's day column)");
    return t;
  }
  if (key.size() > prefix.size() + scale_suffix.size() &&
      key.compare(key.size() - scale_suffix.size(), scale_suffix.size(), scale_suffix) == 0)
  {
    t.observable = key.substr(prefix.size(), key.size() - prefix.size() - scale_suffix.size());
    return t;
  }
  throw InputError("'" + key + "': the nuisance keys are Nuisance/<observable>/scale bias and "
                   "Nuisance/<observable>/scale bias on day <d>");
}

void check_bias(const std::string& key, double b)
{
  if (!(b > -1) || !std::isfinite(b))
    throw InputError(key + " = " + format_number(b) + ": a scale bias must be > -1");
}

/// Scales observable `name` of one output (value, standard error and samples) by f; whether
/// the output has it.
bool scale(ModelOutput& m, const std::string& name, double f)
{
  bool found = false;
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
  return found;
}
} // namespace

bool is_nuisance_key(const std::string& key)
{
  return key.rfind(nuisance_prefix, 0) == 0;
}

ModelCallback with_nuisance(ModelCallback model, const std::string& day_column)
{
  return [model = std::move(model), day_column](const std::vector<Setting>& settings,
                                                const Overrides& o)
  {
    Overrides passed;
    std::map<std::string, std::pair<Target, double>> biases; // key -> target, 1 + b (last wins)
    for (const auto& [key, value] : o)
    {
      if (!is_nuisance_key(key))
      {
        passed.emplace_back(key, value);
        continue;
      }
      check_bias(key, value);
      biases[key] = {target_of(key), 1 + value};
    }
    std::vector<ModelOutput> out = model(settings, passed);
    for (const auto& [key, bias] : biases)
    {
      const Target& t = bias.first;
      bool found = false, day_seen = false;
      for (std::size_t i = 0; i < out.size() && i < settings.size(); ++i)
      {
        if (t.one_day)
        {
          if (!settings[i].has(day_column))
            throw InputError(key + ": the data have no day column '" + day_column + "'");
          if (settings[i].get(day_column) != t.day)
            continue;
          day_seen = true;
        }
        found = scale(out[i], t.observable, bias.second) || found;
      }
      if (t.one_day && !day_seen)
        throw InputError(key + ": no setting of the data is on day " + format_number(t.day));
      if (!found)
        throw InputError(key + ": the model has no observable '" + t.observable + "'");
    }
    return out;
  };
}

ModelCallback without_variables(ModelCallback model, std::vector<std::string> names)
{
  return [model = std::move(model), names = std::move(names)](
             const std::vector<Setting>& settings, const Overrides& o)
  {
    std::vector<Setting> passed = settings;
    for (Setting& s : passed)
      for (const auto& n : names)
        s.variables.erase(n);
    return model(passed, o);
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
      target_of(key);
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
