#pragma once
// Command-line conventions shared by every `tuberflow` subcommand and the libraries that provide
// one (apps/rsm, apps/validate).
//
// Exit codes: 0 success, 1 runtime failure (solver diverged, I/O error, failed comparison),
// 2 bad input (unknown key, value out of range, missing file, malformed data), 3 stopped by a
// signal (SIGTERM, SIGINT, SIGUSR1; apps/case/stop_signal.h) after writing what the run had. Subcommands signal
// bad input by throwing tuberflow::InputError (or any std::invalid_argument), --help by throwing
// HelpRequested with the usage text.
#include "util/input_error.h"

#include <mpi.h>

#include <functional>
#include <iostream>
#include <stdexcept>
#include <string>
#include <vector>

namespace tuberflow::apps
{
/// Arguments after the subcommand name, e.g. for `tuberflow run a.prm --output d` -> {a.prm, --output, d}.
using Args = std::vector<std::string>;

/// Every subcommand has this signature; it receives the communicator to run on (never reach for
/// MPI_COMM_WORLD inside), returns the exit code and throws InputError for bad input.
using Command = int (*)(const Args& args, MPI_Comm comm);

/// `--help` inside a subcommand: the text is printed and the exit code is 0.
struct HelpRequested : std::runtime_error
{
  using std::runtime_error::runtime_error;
};

/// A run stopped by a signal where the caller cannot go on with a partial result (thrown on every
/// rank together): rank 0 prints the message, the exit code is 3.
struct RunInterrupted : std::runtime_error
{
  using std::runtime_error::runtime_error;
};

/// A runtime failure raised on every rank together, with the same message (validate's
/// DistributedModel makes the error of a model run collective): rank 0 prints it and the exit
/// code is 1, without MPI_Abort, so every rank unwinds and its destructors run (a scratch
/// directory is removed, files are closed).
struct CollectiveFailure : std::runtime_error
{
  using std::runtime_error::runtime_error;
};

/// Runs a subcommand with the exit-code conventions above: --help prints and returns 0, bad
/// input (std::invalid_argument) prints "input error: ..." on rank 0 and returns 2, a
/// CollectiveFailure prints on rank 0 and returns 1, any other exception aborts all ranks with
/// code 1. Shared by main() and test drivers.
inline int run_with_exit_codes(const std::function<int()>& command, MPI_Comm comm)
{
  int rank = 0;
  MPI_Comm_rank(comm, &rank);
  try
  {
    return command();
  }
  catch (const HelpRequested& h)
  {
    if (rank == 0)
      std::cout << h.what();
    return 0;
  }
  catch (const RunInterrupted& e)
  {
    if (rank == 0)
      std::cerr << "stopped: " << e.what() << std::endl;
    return 3;
  }
  catch (const std::invalid_argument& e)
  {
    if (rank == 0)
      std::cerr << "input error: " << e.what() << std::endl;
    return 2;
  }
  catch (const CollectiveFailure& e)
  {
    if (rank == 0)
      std::cerr << "error: " << e.what() << std::endl;
    return 1;
  }
  catch (const std::exception& e)
  {
    // One write for the whole line: std::cerr is unbuffered, so piece by piece the line was five
    // writes, and mpirun's MPI_ABORT notice (another rank aborting) could land inside it.
    std::cerr << ("error (rank " + std::to_string(rank) + "): " + e.what() + "\n") << std::flush;
    MPI_Abort(comm, 1);
    return 1;
  }
}
} // namespace tuberflow::apps
