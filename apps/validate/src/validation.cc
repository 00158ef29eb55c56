#include "validate/validation.h"

#include "util/input_error.h"
#include "validate/measurement_csv.h"

#include <cmath>
#include <set>

namespace tuberflow::validate
{
double Setting::get(const std::string& name) const
{
  const auto it = variables.find(name);
  if (it == variables.end())
  {
    std::string known;
    for (const auto& [k, v] : variables)
      known += (known.empty() ? "" : ", ") + k;
    throw InputError("the setting (" + label() + ") has no variable '" + name +
                     "', which the model needs; the data set has: " + known);
  }
  return it->second;
}

std::string Setting::label() const
{
  std::string s;
  for (const auto& [k, v] : variables)
    s += (s.empty() ? "" : ", ") + k + "=" + format_number(v);
  return s;
}

const char* to_string(Kind k)
{
  return k == Kind::mean ? "mean" : "sample";
}

std::vector<Setting> MeasurementSet::setting_list() const
{
  std::vector<Setting> s;
  for (const auto& ms : settings)
    s.push_back(ms.setting);
  return s;
}

EffectCatalogue with_fixed_baselines(EffectCatalogue catalogue, const Overrides& fixed)
{
  for (auto& e : catalogue)
    for (auto& p : e.parameters)
      for (const auto& [key, value] : fixed) // the last --set of a key wins, as in the runs
        if (key == p.key)
        {
          if (!(p.lower <= value && value <= p.upper))
            throw InputError("--set " + key + "=" + format_number(value) + ": outside the range [" +
                             format_number(p.lower) + ", " + format_number(p.upper) +
                             "] of effect '" + e.name + "' (its baseline)");
          p.baseline = value;
        }
  return catalogue;
}

void check_catalogue(const EffectCatalogue& catalogue)
{
  std::set<std::string> names;
  for (const auto& e : catalogue)
  {
    const std::string where = "effect catalogue, effect '" + e.name + "': ";
    if (e.name.empty())
      throw InputError("effect catalogue: an effect has no name");
    if (!names.insert(e.name).second)
      throw InputError(where + "the name appears twice");
    if (e.parameters.empty())
      throw InputError(where + "has no parameter");
    std::set<std::string> keys;
    for (const auto& p : e.parameters)
    {
      const std::string at = where + "parameter '" + p.key + "': ";
      if (p.key.empty() || !keys.insert(p.key).second)
        throw InputError(where + "parameter keys must be non-empty and distinct");
      if (!(p.lower <= p.baseline && p.baseline <= p.upper) || !std::isfinite(p.lower) ||
          !std::isfinite(p.upper))
        throw InputError(at + "needs finite bounds lower <= baseline <= upper, got " +
                         format_number(p.lower) + " <= " + format_number(p.baseline) +
                         " <= " + format_number(p.upper));
      if (!(p.probe_step > 0) || p.probe_step > p.upper - p.lower)
        throw InputError(at + "probe step " + format_number(p.probe_step) +
                         " must be > 0 and fit into the bounds [" + format_number(p.lower) + ", " +
                         format_number(p.upper) + "]");
    }
  }
}

const Effect& find_effect(const EffectCatalogue& catalogue, const std::string& name)
{
  std::string known;
  for (const auto& e : catalogue)
  {
    if (e.name == name)
      return e;
    known += (known.empty() ? "" : ", ") + e.name;
  }
  throw InputError("no effect '" + name + "' in the catalogue; it has: " + known);
}
} // namespace tuberflow::validate
