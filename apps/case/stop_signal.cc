#include "case/stop_signal.h"

#include <cstring>

namespace tuberflow::apps
{
namespace
{
/// The last stop signal received (0: none). Written only by the handler, read by the runner.
volatile std::sig_atomic_t received = 0;

extern "C" void on_stop_signal(int sig)
{
  received = sig;
}

constexpr int stop_signals[] = {SIGTERM, SIGINT, SIGUSR1};
constexpr int n_stop_signals = sizeof stop_signals / sizeof stop_signals[0];
struct sigaction previous[n_stop_signals];
} // namespace

StopSignals::StopSignals()
{
  received = 0;
  struct sigaction sa;
  std::memset(&sa, 0, sizeof sa);
  sa.sa_handler = on_stop_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESTART; // system calls in progress (file writes, MPI) continue
  for (int k = 0; k < n_stop_signals; ++k)
    sigaction(stop_signals[k], &sa, &previous[k]);
}

StopSignals::~StopSignals()
{
  for (int k = 0; k < n_stop_signals; ++k)
    sigaction(stop_signals[k], &previous[k], nullptr);
  const int late = received;
  received = 0;
  if (late != 0 && handled_ == 0)
    std::raise(late);
}

bool StopSignals::agreed(MPI_Comm comm)
{
  int local = received, any = 0;
  MPI_Allreduce(&local, &any, 1, MPI_INT, MPI_MAX, comm);
  if (any != 0 && handled_ == 0)
    handled_ = any;
  return any != 0;
}

std::string StopSignals::name() const
{
  switch (handled_)
  {
  case 0:
    return "";
  case SIGTERM:
    return "SIGTERM";
  case SIGINT:
    return "SIGINT";
  case SIGUSR1:
    return "SIGUSR1";
  default:
    return "signal " + std::to_string(handled_);
  }
}
} // namespace tuberflow::apps
