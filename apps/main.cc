// tuberflow: coupled DEM–FEM simulation of potato harvesting machines. main() only initialises
// MPI and dispatches to a subcommand; every subcommand lives in its own file in apps/commands/
// (rsm: apps/rsm, validate: apps/validate).
#include "commands/commands.h"
#include "rsm/rsm_command.h"

#include <mpi.h>

#include <cstring>
#include <iostream>
#include <map>
#include <string>

namespace
{
struct Entry
{
  tuberflow::apps::Command command;
  const char* help;
};

const std::map<std::string, Entry>& commands()
{
  using namespace tuberflow::apps;
  static const std::map<std::string, Entry> c = {
      {"run", {run_command, "run a DEM case from a .prm file (tuberflow run --help)"}},
      {"sweep", {sweep_command, "run Paper 1 rig settings over MPI groups -> DIR/sweep.csv"}},
      {"validate",
       {validate_command,
        "hold the rig model against measurements: compare|diagnose|calibrate|synth|loop"}},
      {"rsm",
       {rsm_command,
        "response-surface fits, ANOVA and desirability optimum of a designed study (CSV)"}},
      {"compare", {compare_command, "compare two checkpoints particle by particle"}},
      {"restitution", {restitution_command, "restitution <-> damping maps for Hertz contacts"}},
      {"agglomerate",
       {agglomerate_command, "generate the Paper 2 potato-soil agglomerate (settle, compress, "
                             "bond) -> DIR/agglomerate.h5"}},
      {"separator",
       {separator_command, "Paper 2 soil-crushing and separating device on an agglomerate"}},
#ifdef TUBERFLOW_HAVE_FEM
      {"fem", {fem_via_plugin, "run a finite-element case of a deformable machine part (deal.II)"}},
      {"fem-surface",
       {fem_surface_command, "an FEM part's coupled surface as the STL of a coupled mesh wall"}},
#endif
  };
  return c;
}

void usage(std::ostream& out)
{
  out << "usage: tuberflow COMMAND [ARGS]   (tuberflow COMMAND --help for details)\n\ncommands:\n";
  for (const auto& [name, e] : commands())
    out << "  " << name << std::string(14 - name.size(), ' ') << e.help << "\n";
  out << "\nexit codes: 0 success, 1 failure, 2 bad input, 3 stopped by a signal (outputs and a\n"
         "checkpoint written; tuberflow run --help)\n";
}
} // namespace

int main(int argc, char** argv)
{
  MPI_Init(&argc, &argv);
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  int code = 0;
  if (argc < 2 || std::strcmp(argv[1], "--help") == 0 || std::strcmp(argv[1], "-h") == 0)
  {
    if (rank == 0)
      usage(argc < 2 ? std::cerr : std::cout);
    code = argc < 2 ? 2 : 0;
  }
  else if (const auto it = commands().find(argv[1]); it == commands().end())
  {
    if (rank == 0)
    {
      std::cerr << "tuberflow: unknown command '" << argv[1] << "'\n";
      usage(std::cerr);
    }
    code = 2;
  }
  else
  {
    const tuberflow::apps::Args args(argv + 2, argv + argc);
    code = tuberflow::apps::run_with_exit_codes([&] { return it->second.command(args, MPI_COMM_WORLD); },
                                                MPI_COMM_WORLD);
  }
  MPI_Finalize();
  return code;
}
