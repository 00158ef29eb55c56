#pragma once
// Progress lines on standard output: at most one per Output/progress interval of wall-clock time
// (rank 0), with the elapsed time and, when the fraction done is known, the remaining time.
#include <chrono>
#include <string>

namespace tuberflow::apps
{
class Progress
{
public:
  /// Starts the clock; `interval` [wall s] between lines.
  explicit Progress(double interval = 0) : interval_(interval), start_(clock::now()), last_(start_)
  {
  }
  void set_interval(double interval) { interval_ = interval; }
  /// Whether a line is due now (always when `force`); a due line resets the interval.
  bool due(bool force = false)
  {
    const auto now = clock::now();
    if (!force && std::chrono::duration<double>(now - last_).count() < interval_)
      return false;
    last_ = now;
    return true;
  }
  /// Wall-clock seconds since the start [s].
  double elapsed() const { return std::chrono::duration<double>(clock::now() - start_).count(); }
  /// "elapsed E s  ETA R s (at most)" for a run that is `fraction` done.
  std::string elapsed_and_eta(double fraction) const;

private:
  using clock = std::chrono::steady_clock;
  double interval_;
  clock::time_point start_, last_;
};
} // namespace tuberflow::apps
