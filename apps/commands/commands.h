#pragma once
// The subcommands of the `tuberflow` executable, one file each in apps/commands/ (main.cc lists
// them). The command-line conventions (exit codes, --help) are apps/util/include/util/command.h.
#include "util/command.h"

#include <string>
#include <vector>

namespace tuberflow::apps
{
int run_command(const Args& args, MPI_Comm comm);         ///< run a DEM case
int sweep_command(const Args& args, MPI_Comm comm);       ///< run Paper 1 rig settings -> sweep.csv
int compare_command(const Args& args, MPI_Comm comm);     ///< compare two checkpoints
int restitution_command(const Args& args, MPI_Comm comm); ///< e <-> beta maps for Hertz
int agglomerate_command(const Args& args, MPI_Comm comm); ///< Paper 2 potato-soil agglomerate
int separator_command(const Args& args,
                      MPI_Comm comm); ///< Paper 2 soil separator on an agglomerate
int validate_command(const Args& args,
                     MPI_Comm comm); ///< the validation workflow on the Paper 1 rig
/// `tuberflow fem`: loads the FEM plugin (apps/fem/) next to the executable and runs it.
int fem_via_plugin(const Args& args, MPI_Comm comm);
/// `tuberflow fem-surface`: an FEM part's coupled surface as the STL of a coupled mesh wall.
int fem_surface_command(const Args& args, MPI_Comm comm);
/// The FEM part (fem/, apps/fem/fem_command.cc), inside the plugin apps/fem_plugin.cc.
int fem_command(const std::vector<std::string>& args, MPI_Comm comm);
} // namespace tuberflow::apps
