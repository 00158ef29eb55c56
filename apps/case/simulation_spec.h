#pragma once
// Section `Simulation`: how long, with which time step, under which gravity.
#include "case/section.h"

#include "dem/solver.h"

namespace tuberflow::apps
{
struct SimulationSpec
{
  double end_time = 0;   ///< [s]; infinity when not set (read_case: required unless the
                         ///< machine ends the run itself, Machine::stops_at_end_time)
  bool end_time_set = false;
  double rayleigh_fraction =
      0.2;                    ///< time step = this x the smallest Rayleigh time, unless given [-]
  long long warmup_steps = 0; ///< steps excluded from the throughput figure

  static void declare_parameters(prm::ParameterHandler& prm);
  /// The time step [s] (0: chosen from the particles) and gravity [m/s^2] go to `sp`.
  static SimulationSpec parse_parameters(Section& s, dem::SolverParameters& sp);
};
} // namespace tuberflow::apps
