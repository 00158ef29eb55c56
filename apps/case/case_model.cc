#include "case/case_model.h"

#include "case/case_setup.h"
#include "case/machine.h"
#include "util/command.h"
#include "util/text.h"

#include <unistd.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <map>
#include <memory>

namespace tuberflow::apps
{
namespace
{
/// "key=value" with the shortest text that reads back as the same double (so messages show
/// 0.06, not 0.059999999999999998).
std::string number_assignment(const std::string& key, double v)
{
  char buf[32];
  const auto end = std::to_chars(buf, buf + sizeof buf, v).ptr;
  return key + "=" + std::string(buf, end);
}

/// The options of the case's selection keys, read once per key (validate::Model::choices).
class SelectionKeys
{
public:
  explicit SelectionKeys(std::string base_prm) : base_prm_(std::move(base_prm)) {}
  const std::vector<std::string>& options(const std::string& key)
  {
    auto it = options_.find(key);
    if (it == options_.end())
      it = options_.emplace(key, case_key_options(base_prm_, key)).first;
    return it->second;
  }
  /// "key=value", a selection key's option number as the option's name.
  std::string assignment(const std::string& key, double v)
  {
    const auto& o = options(key);
    if (o.empty())
      return number_assignment(key, v);
    return key + "=" + validate::option_text(key, o, v);
  }

private:
  std::string base_prm_;
  std::map<std::string, std::vector<std::string>> options_;
};

std::string variable_list(const CaseModelSpec& spec)
{
  std::string list;
  for (const auto& v : spec.variables)
    list += (list.empty() ? "" : ", ") + std::string(v.variable);
  return list;
}

/// The overrides of one setting (its variables as the machine's keys) and of the model
/// parameters.
std::vector<std::string> setting_overrides(const CaseModelSpec& spec, const validate::Setting& s,
                                           const validate::Overrides& overrides,
                                           SelectionKeys& selections)
{
  std::vector<std::string> o = {"Output/final checkpoint=false", "Output/snapshot interval=0"};
  for (const auto& [name, value] : s.variables)
  {
    if (std::count(spec.ignored_variables.begin(), spec.ignored_variables.end(), name))
      continue;
    const auto v = std::find_if(spec.variables.begin(), spec.variables.end(),
                                [&](const SettingVariable& sv) { return name == sv.variable; });
    if (v == spec.variables.end())
      throw InputError("the " + spec.machine_section + " model has no setting variable '" + name +
                       "' (known: " + variable_list(spec) + ")");
    o.push_back(selections.assignment(v->key, value * v->to_si));
  }
  for (const auto& [key, value] : overrides)
    o.push_back(selections.assignment(key, value));
  return o;
}

/// run_case, and where the run stops with an error (a rod sunk past its bound, a solver that
/// diverged, a deal.II exception of the FEM part, which is no std::runtime_error), a
/// runtime_error naming the setting and the model parameters it ran with, its scratch output
/// removed. Bad input keeps its own message (it names the key).
RunResult run_or_name_the_run(const RunOptions& o, const validate::Setting& s,
                              const validate::Overrides& overrides, SelectionKeys& selections,
                              MPI_Comm comm)
{
  try
  {
    return run_case(o, comm);
  }
  catch (const std::invalid_argument&)
  {
    throw;
  }
  catch (const std::exception& e)
  {
    std::error_code ignored; // another rank of the run may have removed it first
    std::filesystem::remove_all(o.output_dir, ignored);
    std::string with;
    for (const auto& [key, value] : overrides)
      with += (with.empty() ? "" : ", ") + selections.assignment(key, value);
    throw std::runtime_error("the model run at (" + s.label() + ")" +
                             (with.empty() ? "" : " with " + with) + " failed: " + e.what());
  }
}

/// The base case's value of a candidate's key. A key that a setting variable sets cannot be a
/// candidate (every run would overwrite it), nor can a key whose value is not a number.
double base_value(const CaseModelSpec& spec, const std::string& key)
{
  for (const auto& v : spec.variables)
    if (key == v.key)
      throw InputError("set by the data's setting column " + std::string(v.variable) +
                       " in every run, so it cannot be a candidate parameter");
  const std::string text = case_key_value(spec.base_prm, {}, key);
  if (const auto options = case_key_options(spec.base_prm, key); !options.empty())
    return validate::option_number(key, options, text); // a selection: its option's number
  double v = 0;
  if (!util::parse_finite(text, v))
    throw InputError("its value '" + text +
                     "' is neither a number nor an option of a selection key");
  return v;
}

/// Scratch directory for the runs, the same on every rank of comm. Each run removes its own
/// output; the directory itself goes with the model (removed if empty, by every rank).
struct ScratchDirectory
{
  std::string path;
  explicit ScratchDirectory(MPI_Comm comm)
  {
    long long pid = static_cast<long long>(getpid());
    MPI_Bcast(&pid, 1, MPI_LONG_LONG, 0, comm);
    path = (std::filesystem::temp_directory_path() / ("tuberflow_validate_" + std::to_string(pid)))
               .string();
  }
  ~ScratchDirectory()
  {
    std::error_code ignored; // another rank may have removed it first
    std::filesystem::remove(path, ignored);
  }
  ScratchDirectory(const ScratchDirectory&) = delete;
  ScratchDirectory& operator=(const ScratchDirectory&) = delete;
};
} // namespace

double binomial_percent_error(double k, double N)
{
  const double p = (k + 0.5) / (N + 1.0);
  return 100.0 * std::sqrt(p * (1 - p) / N);
}

validate::Model case_model(const CaseModelSpec& spec, MPI_Comm comm)
{
  const CaseSetup c = read_case(spec.base_prm, {});
  if (!c.machine || c.machine->section() != spec.machine_section)
    throw InputError(spec.base_prm + ": " + spec.wrong_case_message);
  validate::Model m;
  // no built-in candidates: they are declared (catalogue file, --candidate)
  m.base_value = [spec](const std::string& key) { return base_value(spec, key); };
  auto selections = std::make_shared<SelectionKeys>(spec.base_prm);
  m.check_value = [spec, selections](const std::string& key, double value)
  { read_case(spec.base_prm, {selections->assignment(key, value)}); };
  m.choices = [selections](const std::string& key) { return selections->options(key); };
  auto scratch = std::make_shared<const ScratchDirectory>(comm);
  auto counter = std::make_shared<long long>(0);
  m.evaluate = [spec, comm, scratch, counter,
                selections](const std::vector<validate::Setting>& settings,
                            const validate::Overrides& overrides)
  {
    std::vector<validate::ModelOutput> out;
    for (const auto& s : settings)
    {
      RunOptions o;
      o.case_file = spec.base_prm;
      o.quiet = true;
      o.keep_output = false;
      o.output_dir = scratch->path + "/run_" + std::to_string((*counter)++);
      o.overrides = setting_overrides(spec, s, overrides, *selections);
      const RunResult r = run_or_name_the_run(o, s, overrides, *selections, comm);
      if (r.interrupted) // a partial run is no model output: the evaluation ends here
        throw RunInterrupted("a model run was stopped by a signal; no result of it is used");
      out.push_back(spec.output(r));
    }
    return out;
  };
  return m;
}
} // namespace tuberflow::apps
