// `tuberflow validate compare|diagnose|calibrate|synth|loop BASE.prm ...`: the validation
// workflow of apps/validate with the Paper 1 rig as its model (machines/paper1_rig/rig_model.h).
#include "commands/commands.h"
#include "machines/paper1_rig/rig_model.h"
#include "validate/validate_command.h"

namespace tuberflow::apps
{
int validate_command(const Args& args, MPI_Comm comm)
{
  return validate::validate_main(args, comm, rig_model);
}
} // namespace tuberflow::apps
