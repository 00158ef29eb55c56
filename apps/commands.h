#pragma once
// The subcommands of the `tuberflow` executable (one file each in apps/).
#include "cli.h"

namespace tuberflow::apps
{
/// `--help` inside a subcommand: main() prints the text and exits 0.
struct HelpRequested : std::runtime_error
{
  using std::runtime_error::runtime_error;
};

int run_command(const Args& args, MPI_Comm comm);     ///< run a DEM case
int sweep_command(const Args& args, MPI_Comm comm);   ///< run Paper 1 rig settings -> sweep.csv
int compare_command(const Args& args, MPI_Comm comm); ///< compare two checkpoints
int restitution_command(const Args& args, MPI_Comm comm); ///< e <-> beta maps for Hertz
/// FEM part (fem/, apps/fem_command.cc); reached through the plugin fem_plugin.cc.
int fem_command(const std::vector<std::string>& args, MPI_Comm comm);
} // namespace tuberflow::apps
