#pragma once
// The Paper 1 rig's sensors and its stop criterion, as an observer of the run (phase sense):
// every tuber retained in the box (RetentionSensor, Eq. 2) and every tuber's spin about the
// plate axis after its first plate impact (ImpactSpinSensor); every `check interval` the counts
// are summed over the ranks and the run stops once every tuber is retained or gone ("until the
// belt is empty").
#include "case/case_run.h"

#include "dem/sensors.h"

namespace tuberflow::apps
{
class RigSensors : public RunObserver
{
public:
  /// `plate_wall`: index of the impact plate among the solver's walls; `check_interval` [s].
  RigSensors(CaseRun& run, const dem::Box& retention, int plate_wall, const dem::Vec3& spin_axis,
             double check_interval, double initial_mass, long long tubers);
  void end_of_step(dem::DemSolver& solver) override;
  void finish(CaseRun& run) override { settled(run.solver()); }
  /// The events recorded so far (tables rig_retention, rig_impact_spin: body, time, value).
  void save_state(std::vector<dem::CheckpointTable>& tables) const override;
  void restore_state(const std::string& checkpoint) override;

  long long retained() const { return retained_; }
  long long spins() const { return spins_; }
  bool belt_empty() const { return belt_empty_; }
  const dem::RetentionSensor& retention() const { return retention_; }
  const dem::ImpactSpinSensor& spin() const { return spin_; }
  double initial_mass() const { return initial_mass_; }
  long long tubers() const { return tubers_; }

private:
  /// Collective: the global counts; true once every tuber is retained or removed.
  bool settled(dem::DemSolver& s);
  CaseRun& run_;
  dem::RetentionSensor retention_;
  dem::ImpactSpinSensor spin_;
  double initial_mass_;
  long long tubers_, check_every_;
  long long retained_ = 0, spins_ = 0;
  bool belt_empty_ = false;
};
} // namespace tuberflow::apps
