#include "machines/paper1_rig/rig_model.h"

#include "case/case_run.h"
#include "machines/paper1_rig/rig_machine.h"
#include "util/command.h"
#include "util/text.h"

#include <unistd.h>

#include <charconv>
#include <cmath>
#include <filesystem>
#include <map>
#include <memory>

namespace tuberflow::apps
{
namespace
{
/// Setting variable -> .prm key and the factor from the column's unit to SI.
struct VariableKey
{
  const char* variable;
  const char* key;
  double to_si;
};
constexpr VariableKey variable_keys[] = {
    {"belt_speed_m_per_min", "Paper1 rig/belt speed", 1.0 / 60.0},
    {"head_angle_deg", "Paper1 rig/head angle", 1.0},
    {"base_height_mm", "Paper1 rig/base height", 1e-3},
    {"tuber_count", "Paper1 rig/tuber count", 1.0},
    {"mean_tuber_mass_g", "Paper1 rig/tuber mean mass", 1e-3},
};

/// "key=value" with the shortest text that reads back as the same double (so messages show
/// 0.06, not 0.059999999999999998).
std::string assignment(const std::string& key, double v)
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
      return tuberflow::apps::assignment(key, v);
    return key + "=" + validate::option_text(key, o, v);
  }

private:
  std::string base_prm_;
  std::map<std::string, std::vector<std::string>> options_;
};

/// The overrides of one setting (its variables as Paper1 rig keys) and of the model parameters.
std::vector<std::string> setting_overrides(const validate::Setting& s,
                                           const validate::Overrides& overrides,
                                           SelectionKeys& selections)
{
  std::vector<std::string> o = {"Output/final checkpoint=false", "Output/snapshot interval=0"};
  for (const auto& [name, value] : s.variables)
  {
    if (name == "repetitions") // tests per potato set: the measurement's noise, not the model's
      continue;
    bool known = false;
    for (const auto& vk : variable_keys)
      if (name == vk.variable)
      {
        o.push_back(assignment(vk.key, value * vk.to_si));
        known = true;
      }
    if (!known)
      throw InputError(
          "the rig model has no setting variable '" + name +
          "' (known: belt_speed_m_per_min, head_angle_deg, base_height_mm, tuber_count, "
          "mean_tuber_mass_g)");
  }
  for (const auto& [key, value] : overrides)
    o.push_back(selections.assignment(key, value));
  return o;
}

/// The base case's value of a candidate's key. A key that a setting variable sets cannot be a
/// candidate (every run would overwrite it), nor can a key whose value is not a number.
double base_value(const std::string& base_prm, const std::string& key)
{
  for (const auto& vk : variable_keys)
    if (key == vk.key)
      throw InputError("set by the data's setting column " + std::string(vk.variable) +
                       " in every run, so it cannot be a candidate parameter");
  const std::string text = case_key_value(base_prm, {}, key);
  if (const auto options = case_key_options(base_prm, key); !options.empty())
    return validate::option_number(key, options, text); // a selection: its option's number
  double v = 0;
  if (!util::parse_finite(text, v))
    throw InputError("its value '" + text +
                     "' is neither a number nor an option of a selection key");
  return v;
}

validate::ModelOutput model_output(const RunResult& run)
{
  const RigResult& r = rig_of(run, run.case_name).result();
  // Binomial standard error of the simulated throughput, from the retained count k of N
  // tubers with p = (k + 1/2) / (N + 1) so that 0 % and 100 % keep a non-zero error.
  const double N = r.spec.tuber_count;
  const double p = (double(r.retained_tubers) + 0.5) / (N + 1.0);
  validate::ModelOutput mo;
  mo.scalars["relative_throughput"] = {r.relative_throughput, 100.0 * std::sqrt(p * (1 - p) / N)};
  mo.samples["omega_after_impact"] = r.omega_values;
  return mo;
}
} // namespace

validate::Model rig_model(const std::string& base_prm, MPI_Comm comm)
{
  const CaseSetup c = read_case(base_prm, {});
  const auto* rig = dynamic_cast<const Paper1Rig*>(c.machine.get());
  if (!rig)
    throw InputError(base_prm +
                     ": the validation model is the Paper 1 rig; set Paper1 rig/enable = true");
  validate::Model m;
  // no built-in candidates: they are declared (inputs/validation/catalogue.prm, --candidate)
  m.base_value = [base_prm](const std::string& key) { return base_value(base_prm, key); };
  auto selections = std::make_shared<SelectionKeys>(base_prm);
  m.check_value = [base_prm, selections](const std::string& key, double value)
  { read_case(base_prm, {selections->assignment(key, value)}); };
  m.choices = [selections](const std::string& key) { return selections->options(key); };
  // Scratch directory for the runs, the same on every rank of comm.
  long long pid = static_cast<long long>(getpid());
  MPI_Bcast(&pid, 1, MPI_LONG_LONG, 0, comm);
  const std::string scratch =
      (std::filesystem::temp_directory_path() / ("tuberflow_validate_" + std::to_string(pid)))
          .string();
  auto counter = std::make_shared<long long>(0);
  m.evaluate = [base_prm, comm, scratch, counter,
                selections](const std::vector<validate::Setting>& settings,
                            const validate::Overrides& overrides)
  {
    std::vector<validate::ModelOutput> out;
    for (const auto& s : settings)
    {
      RunOptions o;
      o.case_file = base_prm;
      o.quiet = true;
      o.keep_output = false;
      o.output_dir = scratch + "/run_" + std::to_string((*counter)++);
      o.overrides = setting_overrides(s, overrides, *selections);
      const RunResult r = run_case(o, comm);
      if (r.interrupted) // a partial run is no model output: the evaluation ends here
        throw RunInterrupted("a model run was stopped by a signal; no result of it is used");
      out.push_back(model_output(r));
    }
    return out;
  };
  return m;
}
} // namespace tuberflow::apps
