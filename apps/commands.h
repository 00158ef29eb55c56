#pragma once
// The subcommands of the `tuberflow` executable (one file each in apps/).
#include "cli.h"


namespace tuberflow::apps
{
int run_command(const Args& args, MPI_Comm comm);     ///< run a DEM case
int sweep_command(const Args& args, MPI_Comm comm);   ///< run Paper 1 rig settings -> sweep.csv
int compare_command(const Args& args, MPI_Comm comm); ///< compare two checkpoints
int restitution_command(const Args& args, MPI_Comm comm); ///< e <-> beta maps for Hertz
int agglomerate_command(const Args& args, MPI_Comm comm); ///< Paper 2 potato-soil agglomerate
int separator_command(const Args& args, MPI_Comm comm);   ///< Paper 2 soil separator on an agglomerate
/// FEM part (fem/, apps/fem_command.cc); reached through the plugin fem_plugin.cc.
int fem_command(const std::vector<std::string>& args, MPI_Comm comm);
} // namespace tuberflow::apps
