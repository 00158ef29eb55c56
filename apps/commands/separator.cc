// `tuberflow separator CASE.prm [--output DIR] [--set section/key=value ...] [--restart FILE]`:
// `tuberflow run` of
// a case that enables the Paper 2 separator (apps/machines/paper2_separator/).
#include "case/case_run.h"
#include "commands/case_args.h"
#include "commands/commands.h"

namespace tuberflow::apps
{
namespace
{
const char* separator_usage =
    "usage: tuberflow separator CASE.prm [--output DIR] [--set section/key=value ...] [--restart "
    "FILE]\n"
    "Runs the Paper 2 soil-crushing and separating device (subsection `Paper2 separator`) on the\n"
    "agglomerate of its `agglomerate file`. Writes DIR/summary.json (debris removal rate, bond\n"
    "breakage per class, counts, the setting), DIR/separator_timeseries.csv (Figure 9: soil on "
    "the\n"
    "device, removed, collected, bonds intact per class vs time), DIR/checkpoint.h5 and, with\n"
    "Output/snapshot interval > 0, DIR/particles.xdmf. DIR defaults to output/<case name>.\n"
    "--restart continues from a checkpoint (into the same DIR: the time series continues).\n"
    "Plot: /usr/bin/python3 inputs/paper2/plot_separator.py DIR\n";
} // namespace

int separator_command(const Args& args, MPI_Comm comm)
{
  RunOptions o;
  const CaseArgs c = parse_case_args(args, separator_usage,
                                     [&](const std::string& a, const std::function<std::string()>& value)
                                     {
                                       if (a != "--restart")
                                         return false;
                                       o.restart = value();
                                       return true;
                                     });
  o.case_file = c.case_file, o.output_dir = c.output_dir, o.overrides = c.overrides;
  o.require_machine = "Paper2 separator";
  o.require_message =
      "Paper2 separator/enable = false: `tuberflow separator` needs the separator section "
      "(see inputs/paper2/separator.prm)";
  return run_case(o, comm).interrupted ? exit_interrupted : 0;
}
} // namespace tuberflow::apps
