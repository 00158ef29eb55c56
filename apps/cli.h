#pragma once
// Command-line conventions shared by every `tuberflow` subcommand.
//
// Exit codes: 0 success, 1 runtime failure (solver diverged, I/O error, failed comparison),
// 2 bad input (unknown key, value out of range, missing file, malformed data). Subcommands signal
// bad input by throwing tuberflow::InputError (or any std::invalid_argument); main() maps it to 2.
#include "util/input_error.h"

#include <mpi.h>

#include <stdexcept>
#include <string>
#include <vector>

namespace tuberflow
{
namespace apps
{
/// Arguments after the subcommand name, e.g. for `tuberflow run a.prm --output d` -> {a.prm, --output, d}.
using Args = std::vector<std::string>;

/// Every subcommand has this signature; it receives the communicator to run on (never reach for
/// MPI_COMM_WORLD inside), returns the exit code and throws InputError for bad input.
using Command = int (*)(const Args& args, MPI_Comm comm);
} // namespace apps
} // namespace tuberflow
