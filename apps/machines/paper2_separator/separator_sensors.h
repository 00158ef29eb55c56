#pragma once
// The separator's observers: SeparatorSensors (phase sense) checks every `check interval` which
// soil has fallen through and where everything is (soil_tracker.h), and stops the run `settle
// time` after the last potato reached the collection device; SeparatorTimeSeries (phase output)
// writes DIR/separator_timeseries.csv (Figure 9: soil on the device, removed, collected, lost,
// potatoes, bonds intact and broken on the device per class, kinetic energy) and the progress line.
#include "case/case_run.h"
#include "case/series_file.h"
#include "machines/paper2_separator/soil_tracker.h"

#include "dem/bonds.h"

namespace tuberflow::apps
{
/// What the separator starts with (collective counts after the import).
struct SeparatorStart
{
  long long soil = 0, potatoes = 0;
  long long soil_cleared = 0;       ///< soil spheres inside a blade at t = 0, taken out (clear blades at start)
  long long members_in_blades = 0;  ///< potato member spheres touching a blade at t = 0
  dem::BondCounts bonds; ///< at the start
};

class SeparatorSensors : public RunObserver
{
public:
  /// `start` is filled by the machine's check_state(), or on a restart by restore_state().
  SeparatorSensors(CaseRun& run, const SeparatorLayout& g, int soil_material,
                   SeparatorStart& start, double check_interval, double settle_time);
  /// The census of the initial state (no check yet: the first is at the first check step).
  void start(CaseRun& run) override
  {
    census_ = tracker_.census(run.solver(), start_.soil, start_.potatoes);
  }
  void end_of_step(dem::DemSolver& solver) override;
  void finish(CaseRun& run) override { update(run.solver()); }
  /// What a continuation needs: the start's counts (separator_start: soil, potatoes, then
  /// formed, intact, broken per bond class), the removed soil ids (separator_removed) and the
  /// time all potatoes were collected (separator_collected).
  void save_state(std::vector<dem::CheckpointTable>& tables) const override;
  void restore_state(const std::string& checkpoint) override;

  const Census& census() const { return census_; }
  /// When the last potato reached the collector or left [s]; -1 while potatoes are on the device.
  double all_collected_time() const { return all_collected_time_; }

private:
  void update(const dem::DemSolver& s);
  CaseRun& run_;
  SoilTracker tracker_;
  SeparatorStart& start_;
  long long check_every_;
  double settle_time_;
  bool deletes_; ///< Paper2 separator/delete removed soil: sinks remove the soil
  Census census_;
  double all_collected_time_ = -1;
};

class SeparatorTimeSeries : public RunObserver
{
public:
  SeparatorTimeSeries(CaseRun& run, const SeparatorSensors& sensors, const SeparatorStart& start,
                      double interval);
  /// A restart into the directory of the run it continues keeps the rows before the checkpoint.
  void start(CaseRun& run) override;
  void end_of_step(dem::DemSolver& solver) override;
  void finish(CaseRun& run) override { (void)run, csv_.close(); }

private:
  void row();
  CaseRun& run_;
  const SeparatorSensors& sensors_;
  const SeparatorStart& start_;
  long long every_;
  SeriesFile csv_;
};
} // namespace tuberflow::apps
