// `tuberflow run CASE.prm [--output DIR] [--set section/key=value ...] [--restart FILE]`
#include "case/case_run.h"
#include "commands/case_args.h"
#include "commands/commands.h"

#include <iostream>

namespace tuberflow::apps
{
namespace
{
const char* run_usage =
    "usage: tuberflow run CASE.prm [--output DIR] [--set section/key=value ...] [--restart FILE]\n"
    "       tuberflow run --check CASE.prm [--set section/key=value ...]\n"
    "       tuberflow run --print-parameters [CASE.prm]\n"
    "Runs a DEM case. Writes DIR/summary.json (headline results), DIR/timeseries.csv,\n"
    "DIR/particles.xdmf + DIR/snapshots/*.h5 (ParaView), DIR/checkpoint.h5 (restart).\n"
    "A case that enables a machine writes that machine's outputs (tuberflow agglomerate --help,\n"
    "tuberflow separator --help). DIR defaults to output/<case name>. --restart continues from a\n"
    "checkpoint (into the same DIR: the time series continues).\n"
    "Exit codes: 0 done, 1 failure, 2 bad input (nothing written), 3 stopped by SIGTERM, SIGINT\n"
    "or SIGUSR1: outputs and DIR/checkpoint_<step>.h5 written, the command to continue printed.\n"
    "--check reads and validates every key of the case (exit 0 or 2) and writes nothing.\n";
} // namespace

int run_command(const Args& args, MPI_Comm comm)
{
  RunOptions o;
  bool print = false, check = false;
  const CaseArgs c = parse_case_args(
      args, run_usage,
      [&](const std::string& a, const std::function<std::string()>& value)
      {
        if (a == "--restart")
          o.restart = value();
        else if (a == "--print-parameters")
          print = true;
        else if (a == "--check")
          check = true;
        else
          return false;
        return true;
      },
      /*case_optional=*/true);
  if (c.case_file.empty() && !print)
    throw InputError(std::string("no case file given\n") + run_usage);
  if (print)
  {
    int rank = 0;
    MPI_Comm_rank(comm, &rank);
    if (rank == 0)
      print_parameters(c.case_file, std::cout);
    return 0;
  }
  if (check)
  {
    read_case(c.case_file, c.overrides);
    int rank = 0;
    MPI_Comm_rank(comm, &rank);
    if (rank == 0)
      std::cout << c.case_file << ": every key valid\n";
    return 0;
  }
  o.case_file = c.case_file, o.output_dir = c.output_dir, o.overrides = c.overrides;
  return run_case(o, comm).interrupted ? exit_interrupted : 0;
}
} // namespace tuberflow::apps
