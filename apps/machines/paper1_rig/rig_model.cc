#include "machines/paper1_rig/rig_model.h"

#include "case/case_model.h"
#include "machines/paper1_rig/rig_machine.h"

namespace tuberflow::apps
{
namespace
{
validate::ModelOutput model_output(const RunResult& run)
{
  const RigResult& r = rig_of(run, run.case_name).result();
  validate::ModelOutput mo;
  mo.scalars["relative_throughput"] = {
      r.relative_throughput,
      binomial_percent_error(double(r.retained_tubers), double(r.spec.tuber_count))};
  mo.samples["omega_after_impact"] = r.omega_values;
  return mo;
}
} // namespace

validate::Model rig_model(const std::string& base_prm, MPI_Comm comm)
{
  CaseModelSpec spec;
  spec.base_prm = base_prm;
  spec.machine_section = "Paper1 rig";
  spec.wrong_case_message = "the validation model is the Paper 1 rig; set Paper1 rig/enable = true";
  spec.variables = {
      {"belt_speed_m_per_min", "Paper1 rig/belt speed", 1.0 / 60.0},
      {"head_angle_deg", "Paper1 rig/head angle", 1.0},
      {"base_height_mm", "Paper1 rig/base height", 1e-3},
      {"tuber_count", "Paper1 rig/tuber count", 1.0},
      {"mean_tuber_mass_g", "Paper1 rig/tuber mean mass", 1e-3},
  };
  spec.ignored_variables = {"repetitions"}; // tests per potato set: the measurement's noise
  spec.output = model_output;
  return case_model(spec, comm);
}
} // namespace tuberflow::apps
