#include "validate/validation.h"

#include "util/input_error.h"
#include "validate/measurement_csv.h"

#include <cmath>
#include <set>
#include <stdexcept>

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

std::string option_text(const std::string& key, const std::vector<std::string>& options,
                        double value)
{
  const auto i = static_cast<std::size_t>(value);
  if (!(value >= 0) || value != std::floor(value) || i >= options.size())
    throw std::logic_error("selection '" + key + "': option number " + format_number(value) +
                           " of " + std::to_string(options.size()));
  return options[i];
}

std::string EffectParameter::value_text(double value) const
{
  return is_selection() ? option_text(key, options, value) : format_number(value);
}

std::vector<std::vector<double>> Effect::switch_configurations() const
{
  std::vector<double> base;
  for (const auto& p : parameters)
    base.push_back(p.baseline);
  const std::size_t own = parameters.size() - nuisance_parameters;
  std::vector<std::vector<double>> c;
  if (own == 1)
    for (double a : parameters.front().alternatives)
    {
      c.push_back(base);
      c.back().front() = a;
    }
  else
  {
    c.push_back(base);
    for (std::size_t j = 0; j < own; ++j)
      c.back()[j] = parameters[j].alternatives.front();
  }
  return c;
}

double option_number(const std::string& key, const std::vector<std::string>& options,
                     const std::string& text)
{
  std::string known;
  for (std::size_t i = 0; i < options.size(); ++i)
  {
    if (options[i] == text)
      return static_cast<double>(i);
    known += (known.empty() ? "" : "|") + options[i];
  }
  throw InputError(key + " = '" + text + "': not an option of this selection key (" + known + ")");
}

SelectionOptions selection_options(const EffectCatalogue& catalogue)
{
  SelectionOptions s;
  for (const auto& e : catalogue)
    for (const auto& p : e.parameters)
      if (p.is_selection())
        s[p.key] = p.options;
  return s;
}

std::string override_text(const Override& o, const SelectionOptions& selections)
{
  const auto it = selections.find(o.first);
  return it == selections.end() ? format_number(o.second)
                                : option_text(o.first, it->second, o.second);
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

namespace
{
/// A switch's own parameters are all selections (numeric parameters are effects of their own;
/// nuisances may follow); their values are option numbers. One key may try several options
/// instead of its baseline; several keys switch together, one option each.
void check_selection(const Effect& e, std::size_t j, const std::string& at)
{
  const std::size_t own = e.parameters.size() - e.nuisance_parameters;
  const EffectParameter& p = e.parameters[j];
  for (std::size_t q = 0; q < own; ++q)
    if (!e.parameters[q].is_selection())
      throw InputError(at + "a selection key cannot share an effect with the numeric key '" +
                       e.parameters[q].key + "'; declare numeric parameters as an effect of their "
                       "own");
  if (j >= own)
    throw InputError(at + "a selection key cannot be a nuisance parameter");
  const double last = static_cast<double>(p.options.size()) - 1;
  auto is_option = [&](double v) { return v >= 0 && v <= last && v == std::floor(v); };
  if (!is_option(p.baseline) || p.lower != 0 || p.upper != last || p.probe_step != 1)
    throw std::logic_error(at + "selection parameter not in option numbers");
  if (p.alternatives.empty())
    throw InputError(at + "a selection candidate needs choices to try (other options than the "
                          "baseline's '" + p.value_text(p.baseline) + "')");
  if (own > 1 && p.alternatives.size() != 1)
    throw InputError(at + "the keys of a switch that sets several keys take one choice each");
  for (double a : p.alternatives)
    if (!is_option(a) || (a == p.baseline && own == 1))
      throw InputError(at + "choice '" + (is_option(a) ? p.value_text(a) : format_number(a)) +
                       "' must be an option other than the baseline's '" +
                       p.value_text(p.baseline) + "'");
}
} // namespace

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
    for (std::size_t j = 0; j < e.parameters.size(); ++j)
    {
      const EffectParameter& p = e.parameters[j];
      const std::string at = where + "parameter '" + p.key + "': ";
      if (p.is_selection())
        check_selection(e, j, at);
      if (p.key.empty() || !keys.insert(p.key).second)
        throw InputError(where + "parameter keys must be non-empty and distinct");
      if (!(p.lower <= p.baseline && p.baseline <= p.upper) || !std::isfinite(p.lower) ||
          !std::isfinite(p.upper))
        throw InputError(at + "needs finite bounds lower <= baseline <= upper, got " +
                         format_number(p.lower) + " <= " + format_number(p.baseline) +
                         " <= " + format_number(p.upper));
      if (!(p.probe_step != 0) || !(std::abs(p.probe_step) <= p.upper - p.lower))
        throw InputError(at + "probe step " + format_number(p.probe_step) +
                         " must be non-zero (negative: a probe toward the lower bound) and fit "
                         "into the bounds [" + format_number(p.lower) + ", " +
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
