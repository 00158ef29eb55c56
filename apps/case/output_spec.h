#pragma once
// Section `Output`: how often the runner writes snapshots, time-series rows, checkpoints and
// progress lines, and whether it writes the final checkpoint.
#include "case/section.h"

namespace tuberflow::apps
{
struct OutputSpec
{
  double snapshot_interval = 0;    ///< [s], 0: no snapshots
  double time_series_interval = 0; ///< [s], 0: every 100 steps
  double checkpoint_interval = 0;  ///< [s], 0: only the final checkpoint
  bool final_checkpoint = true;
  double progress_interval = 2; ///< wall-clock seconds between progress lines

  static void declare_parameters(prm::ParameterHandler& prm);
  static OutputSpec parse_parameters(Section& s);
};

/// Steps per `interval` of simulated time at time step dt: at least 1; 0 for interval <= 0.
long long steps_per(double interval, double dt);
} // namespace tuberflow::apps
