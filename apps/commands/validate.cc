// `tuberflow validate compare|diagnose|calibrate|synth|loop|design BASE.prm ...`: the validation
// workflow of apps/validate with the machine of the base case as its model: the Paper 1 rig
// (machines/paper1_rig/rig_model.h) or the Paper 2 separator
// (machines/paper2_separator/separator_model.h).
#include "case/case_setup.h"
#include "commands/commands.h"
#include "machines/paper1_rig/rig_model.h"
#include "machines/paper2_separator/separator_model.h"
#include "validate/validate_command.h"

namespace tuberflow::apps
{
namespace
{
validate::Model machine_model(const std::string& base_prm, MPI_Comm comm)
{
  const std::string section = read_case(base_prm, {}).machine->section();
  if (section == "Paper2 separator")
    return separator_model(base_prm, comm);
  if (section == "Paper1 rig")
    return rig_model(base_prm, comm);
  throw InputError(base_prm + ": the validation model is a machine of the case; enable one of "
                              "Paper1 rig (the Paper 1 rig) or Paper2 separator (the Paper 2 "
                              "separator)");
}
} // namespace

int validate_command(const Args& args, MPI_Comm comm)
{
  return validate::validate_main(args, comm, machine_model);
}
} // namespace tuberflow::apps
