#pragma once
// The outputs every kind of case can use, as observers of the run (case_run.h):
//   TimeSeriesCsv   DIR/timeseries.csv: a row per Output/time series interval (0: every 100
//                   steps), at the start and at the last step (step, time, particles, contacts,
//                   kinetic energies, max overlap, the force on every wall, bonds per class,
//                   the sag of every compliant rod belt: its rods' largest displacement below
//                   their rigid place [m]),
//                   and the progress line; each row is in the file when written (series_file.h),
//                   and a restart into the same DIR continues the file
//   Snapshots       DIR/snapshots/particles_NNNNNN.h5 + DIR/particles.xdmf per Output/snapshot
//                   interval, and at the start; a restart into the same DIR continues the index
//                   (the snapshots before the checkpoint stay, the numbering goes on)
//   BondFormation   the parallel bonds of the Bonds section, formed once, at the step nearest to
//                   Bonds/formation time (a restart past it has them)
//   Checkpoints     DIR/checkpoint_<step>.h5 per Output/checkpoint interval (the runner's own,
//                   called after every other observer)
#include "case/case_run.h"
#include "case/series_file.h"

#include "dem/output.h"

#include <array>
#include <functional>
#include <string>

namespace tuberflow::apps
{
class TimeSeriesCsv : public RunObserver
{
public:
  /// `progress_fields`: extra fields of the progress line (e.g. the rig's counts), may be empty.
  TimeSeriesCsv(CaseRun& run, std::function<std::string()> progress_fields);
  void start(CaseRun& run) override;
  void end_of_step(dem::DemSolver& solver) override;
  void finish(CaseRun& run) override { (void)run, file_.close(); }

private:
  void row(const dem::SolverStats& st);
  CaseRun& run_;
  std::function<std::string()> progress_fields_;
  long long every_;
  SeriesFile file_;
};

class Snapshots : public RunObserver
{
public:
  explicit Snapshots(CaseRun& run);
  void start(CaseRun& run) override;
  void end_of_step(dem::DemSolver& solver) override;

private:
  void write();
  /// Rank 0, a restart: takes the entries of an existing DIR/particles.xdmf before the restart
  /// time (and the one at it, on the interval grid). Returns {entries kept, whether the one at
  /// the restart step is among them}, or {-1, 0} if there is no index.
  std::array<int, 2> resume();
  CaseRun& run_;
  long long every_;
  int index_ = 0;
  dem::XdmfIndex xdmf_;
};

class BondFormation : public RunObserver
{
public:
  explicit BondFormation(CaseRun& run);
  void start(CaseRun& run) override;
  void end_of_step(dem::DemSolver& solver) override;
  /// The step of the formation time [-].
  long long step() const { return step_; }

private:
  void form_if_due();
  CaseRun& run_;
  long long step_;
};

class Checkpoints : public RunObserver
{
public:
  explicit Checkpoints(CaseRun& run);
  void end_of_step(dem::DemSolver& solver) override;

private:
  CaseRun& run_;
  long long every_;
};
} // namespace tuberflow::apps
