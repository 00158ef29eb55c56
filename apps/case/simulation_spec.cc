#include "case/simulation_spec.h"

namespace tuberflow::apps
{
void SimulationSpec::declare_parameters(prm::ParameterHandler& prm)
{
  namespace Patterns = prm::Patterns;
  prm.enter_subsection("Simulation");
  prm.declare_entry("end time", "", Required(Patterns::Double(0)),
                    "Simulated time [s] (> 0; required unless the machine ends the run "
                    "itself, as the agglomerate does).");
  prm.declare_entry("time step", "0", Patterns::Double(0),
                    "Time step [s]; 0 chooses `Rayleigh fraction` x the Rayleigh time of the "
                    "smallest particle.");
  prm.declare_entry("Rayleigh fraction", "0.2", Patterns::Double(0, 1),
                    "Time step as a fraction of the Rayleigh time, in (0, 1] [-].");
  declare_vec(prm, "gravity", "0, 0, -9.81",
              "Gravitational acceleration [m/s^2], any direction (tilt a machine by turning it)");
  prm.declare_entry("warm-up steps", "0", Patterns::Integer(0),
                    "Steps excluded from the throughput figure in summary.json (benchmarks).");
  prm.leave_subsection();
}

SimulationSpec SimulationSpec::parse_parameters(Section& s, dem::SolverParameters& sp)
{
  SimulationSpec r;
  s.enter("Simulation");
  r.end_time_set = !s.text("end time").empty();
  r.end_time = r.end_time_set ? s.positive("end time") : inf;
  sp.time_step = s.real("time step");
  r.rayleigh_fraction = s.in_range("Rayleigh fraction", 0, 1, true, false);
  sp.gravity = s.vec("gravity");
  r.warmup_steps = s.integer("warm-up steps");
  s.leave();
  return r;
}
} // namespace tuberflow::apps
