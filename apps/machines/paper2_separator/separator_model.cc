#include "machines/paper2_separator/separator_model.h"

#include "case/bond_spec.h"
#include "case/case_model.h"
#include "machines/paper2_separator/separator_machine.h"

#include <utility>

namespace tuberflow::apps
{
namespace
{
/// A response of Table 7 [%] as summary.json has it, with the binomial standard error of its
/// count k of N.
validate::ScalarOutput percentage(const char* name, double value, long long k, long long N)
{
  if (N <= 0) // no soil or no bonds of a class: the response is undefined, not 0 %
    throw InputError(std::string("the separator run has nothing to count for ") + name +
                     " (0 soil spheres or bonds of the class at the start)");
  return {value, binomial_percent_error(double(k), double(N))};
}

validate::ModelOutput model_output(const RunResult& run)
{
  const SeparatorResult r = separator_of(run, run.case_name).result();
  validate::ModelOutput mo;
  mo.scalars["debris_removal_rate"] =
      percentage("debris_removal_rate", r.debris_removal_rate(), r.soil_removed, r.soil);
  for (const auto& [name, q] : {std::pair{"bond_breakage_potato_soil", BondSpec::potato_soil},
                                std::pair{"bond_breakage_soil_soil", BondSpec::soil_soil}})
    mo.scalars[name] = percentage(name, r.bond_breakage(q), r.bonds_at_start[q] - r.bonds_at_end[q],
                                  r.bonds_at_start[q]);
  return mo;
}
} // namespace

validate::Model separator_model(const std::string& base_prm, MPI_Comm comm)
{
  CaseModelSpec spec;
  spec.base_prm = base_prm;
  spec.machine_section = "Paper2 separator";
  spec.wrong_case_message =
      "the validation model is the Paper 2 separator; set Paper2 separator/enable = true";
  spec.variables = {
      {"tilt_angle_deg", "Paper2 separator/tilt angle", 1.0},
      {"blade_speed_m_s", "Paper2 separator/blade speed", 1.0},
      {"chain_speed_m_s", "Paper2 separator/chain speed", 1.0},
      {"rack_type", "Paper2 separator/rack type", 1.0}, // the option's number
  };
  spec.output = model_output;
  return case_model(spec, comm);
}
} // namespace tuberflow::apps
