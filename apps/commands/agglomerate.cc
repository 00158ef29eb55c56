// `tuberflow agglomerate CASE.prm [--output DIR] [--set section/key=value ...] [--python PATH]
// [--no-plot] [--stage-states] [--restart FILE]`: `tuberflow run` of a case that enables the Paper 2 agglomerate
// (apps/machines/paper2_agglomerate/), with the options of its plot.
#include "case/case_run.h"
#include "commands/case_args.h"
#include "commands/commands.h"

namespace tuberflow::apps
{
namespace
{
const char* usage =
    "usage: tuberflow agglomerate CASE.prm [--output DIR] [--set section/key=value ...]\n"
    "                             [--python PATH] [--no-plot] [--stage-states] [--restart FILE]\n"
    "Generates the Paper 2 potato-soil agglomerate (subsection `Paper2 agglomerate`): settle,\n"
    "servo-controlled compression under the load plane, bonding, release and relaxation.\n"
    "Writes DIR/agglomerate.h5 (dem checkpoint of the final state), DIR/summary.json,\n"
    "DIR/timeseries.csv and DIR/stages.png (needs matplotlib; default python /usr/bin/python3).\n"
    "--stage-states (= --set 'Paper2 agglomerate/stage states=true') also writes the bed at the\n"
    "stage ends: DIR/settled.h5, DIR/compressed.h5 (end of the hold) and DIR/released.h5 (after\n"
    "the release and relaxation, before bonding after release).\n"
    "--restart continues a stopped run from its checkpoint, in any stage and on any number of\n"
    "ranks (into the same DIR: the time series continues).\n"
    "DIR defaults to output/<case name>.\n";
} // namespace

int agglomerate_command(const Args& args, MPI_Comm comm)
{
  RunOptions o;
  bool stage_states = false;
  const CaseArgs c =
      parse_case_args(args, usage,
                      [&](const std::string& a, const std::function<std::string()>& value)
                      {
                        if (a == "--python")
                          o.python = value();
                        else if (a == "--no-plot")
                          o.plot = false;
                        else if (a == "--stage-states")
                          stage_states = true;
                        else if (a == "--restart")
                          o.restart = value();
                        else
                          return false;
                        return true;
                      });
  o.case_file = c.case_file, o.output_dir = c.output_dir, o.overrides = c.overrides;
  if (stage_states) // after the user's --set: the flag wins
    o.overrides.push_back("Paper2 agglomerate/stage states=true");
  o.require_machine = "Paper2 agglomerate";
  o.require_message = "Paper2 agglomerate/enable = false in " + c.case_file +
                      ": `tuberflow agglomerate` needs the Paper2 agglomerate section enabled";
  return run_case(o, comm).interrupted ? exit_interrupted : 0;
}
} // namespace tuberflow::apps
