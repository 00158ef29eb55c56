#pragma once
// Stopping a run by a signal (issue 17): SIGTERM (kill, a batch system before its wall-time limit,
// mpirun forwarding its own SIGTERM/SIGINT), SIGINT (Ctrl-C) and SIGUSR1 (what mpirun forwards
// without killing the ranks a second later, and what `sbatch --signal=USR1@T` sends) only set a
// flag; the case runner checks it collectively every `stop_check_steps` steps, finishes the step
// after the check, writes a checkpoint and every output, and the command exits with
// exit_interrupted. A handler does nothing else (it may only touch a volatile sig_atomic_t).
#include <mpi.h>

#include <csignal>
#include <string>

namespace tuberflow::apps
{
/// Exit code of a run stopped by a signal (0 done, 1 failure, 2 bad input; util/command.h).
constexpr int exit_interrupted = 3;
/// Steps between the collective checks of the flag (one MPI_Allreduce of one int): a stop takes
/// effect at most this many steps after the signal arrived on every rank.
constexpr long long stop_check_steps = 10;

/// Installs the handlers for its lifetime (one run) and restores the previous ones after. A
/// signal that arrives after the run's last check is not lost: the destructor raises it again
/// under the restored handler (the default one ends the process as if the run had not caught it).
class StopSignals
{
public:
  StopSignals();
  ~StopSignals();
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;

  /// Collective over `comm`: whether any rank has received a stop signal. The decision is the
  /// same on every rank; once true, the signal counts as handled.
  bool agreed(MPI_Comm comm);
  /// The name of the signal that stopped the run ("SIGTERM"), or "" if none did.
  std::string name() const;

private:
  int handled_ = 0; ///< the signal number acted on, 0 while none
};
} // namespace tuberflow::apps
