#include "machines/paper1_rig/rig_sensors.h"

#include <algorithm>
#include <cmath>

namespace tuberflow::apps
{
RigSensors::RigSensors(CaseRun& run, const dem::Box& retention, int plate_wall,
                       const dem::Vec3& spin_axis, double check_interval, double initial_mass,
                       long long tubers)
    : run_(run), retention_(retention), spin_(run.solver(), plate_wall, spin_axis),
      initial_mass_(initial_mass), tubers_(tubers),
      check_every_(std::max(1LL, std::llround(check_interval / run.time_step())))
{
}

void RigSensors::end_of_step(dem::DemSolver& solver)
{
  retention_.update(solver);
  spin_.update(solver);
  if (solver.step_count() % check_every_ != 0)
    return;
  if (settled(solver))
  {
    belt_empty_ = true;
    run_.request_stop();
  }
}

void RigSensors::save_state(std::vector<dem::CheckpointTable>& tables) const
{
  tables.push_back({"rig_retention", 3, dem::event_rows(retention_.local_events())});
  tables.push_back({"rig_impact_spin", 3, dem::event_rows(spin_.local_events())});
}

void RigSensors::restore_state(const std::string& checkpoint)
{
  // Every rank reads all events; rank 0 keeps them (events are gathered sorted by body id, so
  // where they are kept does not change a result).
  auto events = [&](const char* name) {
    const dem::CheckpointTable t = dem::read_checkpoint_table(checkpoint, name, 3);
    return run_.rank() == 0 ? dem::events_from_rows(t.rows) : std::vector<dem::BodyEvent>{};
  };
  retention_.restore_events(events("rig_retention"));
  spin_.restore_events(events("rig_impact_spin"));
}

bool RigSensors::settled(dem::DemSolver& s)
{
  long long local[2] = {static_cast<long long>(retention_.local_events().size()),
                        static_cast<long long>(spin_.local_events().size())},
            global[2];
  MPI_Allreduce(local, global, 2, MPI_LONG_LONG, MPI_SUM, s.comm());
  retained_ = global[0], spins_ = global[1];
  return retained_ + s.dropped() >= tubers_;
}
} // namespace tuberflow::apps
