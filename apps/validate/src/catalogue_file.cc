#include "validate/catalogue_file.h"

#include "util/input_error.h"
#include "util/prm_reader.h"
#include "util/text.h"
#include "validate/measurement_csv.h"

#include <cctype>
#include <cmath>
#include <fstream>

namespace tuberflow::validate
{
namespace
{
using prm::ParameterHandler;
namespace Patterns = prm::Patterns;

const char* const section = "Candidate effects";
// The keys of one effect's subsection, all required.
const char* const description_key = "description";
const char* const keys_key = "keys";
const char* const lower_key = "lower bounds";
const char* const upper_key = "upper bounds";
const char* const step_key = "probe steps";
// A switch's key instead of the three above (catalogue_file.h).
const char* const choices_key = "choices";

/// An effect name: letters, digits and '_' (it names files and report entries).
bool valid_name(const std::string& n)
{
  if (n.empty())
    return false;
  for (char c : n)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_'))
      return false;
  return true;
}

void declare_effect(ParameterHandler& prm, const std::string& name)
{
  prm.enter_subsection(name);
  prm.declare_entry(description_key, "", Patterns::Anything(),
                    "one line for the report: what the effect is, with its source");
  prm.declare_entry(keys_key, "", Patterns::Anything(),
                    "the .prm key paths of the effect's parameters, comma-separated");
  prm.declare_entry(lower_key, "", Patterns::Anything(),
                    "lowest physical value of each parameter [the key's unit]");
  prm.declare_entry(upper_key, "", Patterns::Anything(),
                    "highest physical value of each parameter [the key's unit]");
  prm.declare_entry(step_key, "", Patterns::Anything(),
                    "finite-difference step of each parameter [the key's unit]: large against "
                    "the model's run-to-run noise, small against the range where the response "
                    "bends; non-zero, its sign the direction of a one-sided probe (negative: "
                    "toward the lower bound; central differences take +-|step|)");
  prm.declare_entry(choices_key, "", Patterns::Anything(),
                    "a switch (selection keys) instead of bounds and steps: for one key the options "
                    "to try in place of the base case's, for several keys one option each, "
                    "comma-separated");
  prm.leave_subsection();
}

void declare(ParameterHandler& prm, const std::vector<std::string>& names)
{
  prm.clear();
  prm.enter_subsection(section);
  prm.declare_entry("names", "", Patterns::Anything(), "the candidate effects, comma-separated");
  for (const auto& n : names)
    declare_effect(prm, n);
  prm.leave_subsection();
}

/// The required value of `key` in the current subsection; "FILE: PATH is not set" when empty.
std::string required(const ParameterHandler& prm, const std::string& where,
                     const std::string& path, const char* key)
{
  const std::string v = prm.get(key);
  if (v.empty())
    throw InputError(where + path + "/" + key + " is not set (every key of an effect is required" +
                     (std::string(key) == description_key || std::string(key) == keys_key
                          ? ")"
                          : "; a selection key takes 'choices' instead of bounds and steps)"));
  return v;
}

std::vector<double> numbers(const std::string& where, const std::string& path, const char* key,
                            const std::string& text, std::size_t count)
{
  const auto items = prm::split_string_list(text);
  if (items.size() != count)
    throw InputError(where + path + "/" + key + " = " + text + ": " +
                     std::to_string(items.size()) + " values for " + std::to_string(count) +
                     (count == 1 ? " key" : " keys"));
  std::vector<double> v(count);
  for (std::size_t i = 0; i < count; ++i)
    if (!util::parse_finite(items[i], v[i]))
      throw InputError(where + path + "/" + key + " = " + text + ": '" + items[i] +
                       "' is not a finite number");
  return v;
}

DeclaredEffect read_effect(const ParameterHandler& prm, const std::string& where,
                           const std::string& name)
{
  const std::string path = std::string(section) + "/" + name;
  DeclaredEffect e;
  e.name = name;
  e.origin = where + path;
  e.description = required(prm, where, path, description_key);
  const auto keys = prm::split_string_list(required(prm, where, path, keys_key));
  if (const std::string choices = prm.get(choices_key); !choices.empty())
  {
    for (const char* k : {lower_key, upper_key, step_key})
      if (!prm.get(k).empty())
        throw InputError(where + path + "/" + k + " is set together with " + choices_key +
                         ": a switch (a selection key) takes choices, not bounds or steps");
    const auto c = prm::split_string_list(choices);
    if (keys.size() > 1 && c.size() != keys.size())
      throw InputError(where + path + "/" + choices_key + " = " + choices + ": " +
                       std::to_string(c.size()) + " choices for " + std::to_string(keys.size()) +
                       " keys (a switch of several keys sets each to one option, in order)");
    for (std::size_t i = 0; i < keys.size(); ++i)
    {
      DeclaredParameter p;
      p.key = keys[i];
      // one key: the options to try in turn; several keys: each key's one option
      p.choices = keys.size() == 1 ? c : std::vector<std::string>{c[i]};
      e.parameters.push_back(p);
    }
    return e;
  }
  const auto lo = numbers(where, path, lower_key, required(prm, where, path, lower_key), keys.size());
  const auto hi = numbers(where, path, upper_key, required(prm, where, path, upper_key), keys.size());
  const auto step = numbers(where, path, step_key, required(prm, where, path, step_key), keys.size());
  for (std::size_t i = 0; i < keys.size(); ++i)
    e.parameters.push_back({keys[i], lo[i], hi[i], step[i], {}});
  return e;
}
} // namespace

std::vector<DeclaredEffect> read_catalogue_file(const std::string& path)
{
  if (!std::ifstream(path).good())
    throw InputError("--catalogue " + path + ": no such file");
  const std::string where = path + ": ";
  ParameterHandler prm;
  // first pass: the names (the effects' subsections are declared from them), then strictly
  declare(prm, {});
  prm.parse_input(path, "", /*skip_undefined=*/true);
  prm.enter_subsection(section);
  const auto names = prm::split_string_list(prm.get("names"));
  prm.leave_subsection();
  if (names.empty())
    throw InputError(where + std::string(section) + "/names is empty: the file declares no effect");
  for (const auto& n : names)
    if (!valid_name(n))
      throw InputError(where + std::string(section) + "/names: '" + n +
                       "' is not a name (letters, digits and '_')");
  declare(prm, names);
  prm.parse_input(path, "", /*skip_undefined=*/false);
  std::vector<DeclaredEffect> effects;
  prm.enter_subsection(section);
  for (const auto& n : names)
  {
    prm.enter_subsection(n);
    effects.push_back(read_effect(prm, where, n));
    prm.leave_subsection();
  }
  prm.leave_subsection();
  return effects;
}

DeclaredEffect parse_candidate(const std::string& text)
{
  const std::string where = "--candidate " + text + ": ";
  const auto f = prm::split_string_list(text);
  if (f.size() != 5 && f.size() != 3)
    throw InputError(where + "expected NAME,KEY,LOWER,UPPER,STEP (5 fields) or, for a selection "
                             "key, NAME,KEY,CHOICE[|CHOICE...] (3 fields); got " +
                     std::to_string(f.size()));
  if (!valid_name(f[0]))
    throw InputError(where + "'" + f[0] + "' is not a name (letters, digits and '_')");
  DeclaredParameter p;
  p.key = f[1];
  DeclaredEffect e;
  e.name = f[0];
  e.origin = "--candidate " + text;
  if (f.size() == 3)
  {
    p.choices = prm::split_string_list(f[2], '|');
    e.description = f[1] + ": " + f[2] + " instead of the base case's option (--candidate)";
    e.parameters.push_back(p);
    return e;
  }
  const char* field[] = {"LOWER", "UPPER", "STEP"};
  double* value[] = {&p.lower, &p.upper, &p.probe_step};
  for (int i = 0; i < 3; ++i)
    if (!util::parse_finite(f[2 + i], *value[i]))
      throw InputError(where + field[i] + " '" + f[2 + i] + "' is not a finite number");
  e.description = f[1] + " in [" + f[2] + ", " + f[3] + "] (--candidate)";
  e.parameters.push_back(p);
  return e;
}

namespace
{
/// A switch's parameter: option numbers of the model's selection key (EffectParameter::options).
EffectParameter resolve_switch(const DeclaredParameter& p, const std::vector<std::string>& options,
                               const Model& model, const std::string& at)
{
  std::string known;
  for (const auto& o : options)
    known += (known.empty() ? "" : "|") + o;
  if (options.empty())
    throw InputError(at + "choices are given, but the model's key is not a selection (a number: "
                          "declare lower and upper bounds and a probe step)");
  if (p.choices.empty())
    throw InputError(at + "a selection key (options " + known +
                     "): declare the options to try with 'choices' (NAME,KEY,CHOICE with "
                     "--candidate), not bounds");
  EffectParameter q;
  q.key = p.key;
  q.options = options;
  q.lower = 0;
  q.upper = static_cast<double>(options.size()) - 1;
  q.probe_step = 1;
  try
  {
    q.baseline = model.base_value(p.key);
    for (const auto& c : p.choices)
      q.alternatives.push_back(option_number(p.key, options, c));
  }
  catch (const InputError& err)
  {
    throw InputError(at + err.what());
  }
  return q;
}
} // namespace

EffectCatalogue resolve(const std::vector<DeclaredEffect>& declared, const Model& model)
{
  EffectCatalogue catalogue;
  for (const DeclaredEffect& d : declared)
  {
    if (!model.base_value || !model.check_value)
      throw InputError(d.origin + ": this model cannot take declared candidate effects");
    Effect e{d.name, d.description, {}, d.origin};
    for (const DeclaredParameter& p : d.parameters)
    {
      const std::string at = d.origin + ", effect '" + d.name + "', key '" + p.key + "': ";
      const std::vector<std::string> options =
          model.choices ? model.choices(p.key) : std::vector<std::string>{};
      if (!options.empty() || !p.choices.empty())
      {
        e.parameters.push_back(resolve_switch(p, options, model, at));
        e.parameters.back().switch_name = d.name;
        continue;
      }
      double baseline = 0;
      try
      {
        baseline = model.base_value(p.key);
        model.check_value(p.key, p.lower);
        model.check_value(p.key, p.upper);
      }
      catch (const InputError& err)
      {
        throw InputError(at + err.what());
      }
      if (!(p.lower < p.upper))
        throw InputError(at + "lower bound " + format_number(p.lower) +
                         " must be below the upper bound " + format_number(p.upper));
      if (!(p.lower <= baseline && baseline <= p.upper))
        throw InputError(at + "the base case's value " + format_number(baseline) +
                         " (the baseline) lies outside the bounds [" + format_number(p.lower) +
                         ", " + format_number(p.upper) + "]");
      e.parameters.push_back({p.key, baseline, p.lower, p.upper, p.probe_step});
    }
    catalogue.push_back(std::move(e));
  }
  return catalogue;
}
} // namespace tuberflow::validate
