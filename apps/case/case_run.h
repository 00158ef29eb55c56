#pragma once
// The one case runner: everything `tuberflow run`, `sweep`, `agglomerate`, `separator` and the
// validation model do with a case file. It reads the case, builds the walls and the initial state,
// sets up the solver (up to here every problem is an InputError and nothing is written), creates
// the output directory, lets the components attach their observers, runs the one time loop
// (DemSolver::step() until Simulation/end time or a stop request), writes the periodic
// checkpoints and the final state file, and writes summary.json from the components' keys.
//
// A stop signal (SIGTERM, SIGINT, SIGUSR1; stop_signal.h), checked by all ranks together every
// stop_check_steps steps, makes the step after the check the last one: every observer writes its
// final rows and closes its files, the components finish, and instead of the final state file the
// runner writes DIR/checkpoint_<step>.h5 (unless a component refuses restarts: then none), marks
// summary.json "interrupted": true (with stop_signal, stop_step, stop_time_s, stop_checkpoint),
// prints on rank 0 (standard error) where the checkpoint is and the command that continues the
// run, and returns RunResult::interrupted (the commands exit with exit_interrupted, 3). With DEM
// sinks (whose spheres leave the run at a neighbour-list rebuild, and a continuation rebuilds at
// its start) the last step is the first one after the check that rebuilds, so that the continued
// run stays bitwise the uninterrupted one; the periodic checkpoints rebuild after they are written
// for the same reason (DemSolver::rebuild_now).
//
// Observers are added by phase and called in phase order, within a phase in the order added
// (components attach in their registration order), so the order is part of the case and results
// stay bitwise reproducible at any rank count:
//   drive    move walls from outside (servo plane, coupled FEM surface): before_wall_update
//   modify   change the state at the end of a step (bonds formed at a time)
//   sense    sensors and stop conditions
//   output   time series, snapshots, progress lines; the runner's checkpoint writer comes last
#include "case/case_setup.h"
#include "case/progress.h"
#include "case/stop_signal.h"

#include "dem/output.h"
#include "dem/solver.h"
#include "dem/step_observer.h"

#include <mpi.h>

#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <vector>

namespace tuberflow::apps
{
struct RunOptions
{
  std::string case_file, output_dir, restart;
  std::vector<std::string> overrides;
  bool quiet = false;      ///< no start-up, progress and closing lines (sweeps, model runs)
  bool keep_output = true; ///< false: remove the output directory after the run (model runs)
  /// Section of the machine the command needs ("" for any) and the message if the case lacks it.
  std::string require_machine, require_message;
  bool plot = true;                        ///< machines that plot their results (agglomerate)
  std::string python = "/usr/bin/python3"; ///< ... with this python (matplotlib)
};

/// What the caller gets back (on every rank of the communicator).
struct RunResult
{
  std::string case_name, output_dir;
  double wall_time = 0; ///< [s]
  long long steps = 0;
  /// Stopped by a signal before its end (the commands exit with exit_interrupted), and the
  /// checkpoint it wrote then ("" if the case cannot be restarted).
  bool interrupted = false;
  std::string checkpoint;
  /// The case's machine after the run, for commands that read its results (e.g. `sweep`,
  /// paper1_rig/rig_machine.h).
  std::shared_ptr<const Machine> machine;
};

enum class Phase
{
  drive,
  modify,
  sense,
  output
};

/// An observer of the run: the hooks of the DEM step plus the run's start and finish.
class RunObserver : public dem::StepObserver
{
public:
  /// Collective, before the first step, after every observer was added (initial rows).
  virtual void start(CaseRun& run) { (void)run; }
  /// Collective, after the last step (final rows, closing the files).
  virtual void finish(CaseRun& run) { (void)run; }
  /// The observer's state a continuation needs beyond the solver's (recorded events), appended
  /// as named tables of every checkpoint (dem::CheckpointTable; the same tables on every rank).
  virtual void save_state(std::vector<dem::CheckpointTable>& tables) const { (void)tables; }
  /// Collective, before the checkpoint `checkpoint` is written: a state kept in files of its own
  /// beside it, named from it (the coupled FEM part's CHECKPOINT.fem). A restart finds them there.
  virtual void save_files(const std::string& checkpoint) const { (void)checkpoint; }
  /// Collective, on `run --restart`, after the checkpoint's particles are read and before the
  /// solver's set-up (its first neighbour search): restores what the walls' positions depend on
  /// (a servo-driven plane; its position is not in the checkpoint), so that the search at the
  /// restart sees the walls where the stopped run had them and keeps their contact histories.
  /// Throws std::invalid_argument if the checkpoint lacks it (an InputError for the user).
  virtual void restore_walls(const std::string& checkpoint, dem::DemSolver& solver)
  {
    (void)checkpoint, (void)solver;
  }
  /// Collective, on `run --restart`, after the components' check_state() and before start():
  /// restores what save_state() wrote (dem::read_checkpoint_table gives the rows of all ranks).
  /// Throws std::invalid_argument if the checkpoint lacks it (an InputError for the user).
  virtual void restore_state(const std::string& checkpoint) { (void)checkpoint; }
};

/// The initial state as built (before it is distributed over the ranks).
struct InitialCounts
{
  long long spheres = 0, clumps = 0;
  double clump_mass = 0; ///< sum of the clumps' masses, in id order [kg]
};

/// Timing of the loop for the throughput figure (Simulation/warm-up steps excluded).
struct LoopTiming
{
  double wall_time = 0;  ///< [s] from the start of the run to the end of the loop
  double timed_loop = 0; ///< [s] of the timed steps
  long long timed_steps = 0;
  long long particles = 0; ///< particles when the timing started
  double particle_steps_per_s() const
  {
    return timed_loop > 0 && timed_steps > 0 ? double(particles) * double(timed_steps) / timed_loop
                                             : 0.0;
  }
};

class CaseRun
{
public:
  /// Everything that can fail on bad input: the case, the walls, the initial state, the solver
  /// and the components' checks of it. Throws InputError; writes nothing.
  CaseRun(CaseSetup setup, const RunOptions& options, MPI_Comm comm);
  ~CaseRun();
  CaseRun(const CaseRun&) = delete;
  CaseRun& operator=(const CaseRun&) = delete;

  /// Runs the case and writes its outputs.
  RunResult run();

  // --- for components and observers ---
  const CaseSetup& setup() const { return setup_; }
  const Machine& machine() const { return *setup_.machine; }
  const RunOptions& options() const { return options_; }
  dem::DemSolver& solver() { return *solver_; }
  const dem::DemSolver& solver() const { return *solver_; }
  MPI_Comm comm() const { return comm_; }
  int rank() const { return rank_; }
  int ranks() const { return ranks_; }
  /// Rank 0 of a run that is not quiet: prints progress.
  bool talk() const { return rank_ == 0 && !options_.quiet; }
  /// The output directory (DIR, or output/<case name>); it exists from the observers' start() on.
  const std::string& output_dir() const { return dir_; }
  double time_step() const { return solver_->parameters().time_step; }
  /// Step count at the start (0, or the checkpoint's), and the last step the loop may reach.
  long long first_step() const { return first_step_; }
  long long last_step() const { return last_step_; }
  /// Wall-clock seconds since the run started (its set-up included).
  double elapsed() const { return progress_.elapsed(); }
  Progress& progress() { return progress_; }
  const LoopTiming& timing() const { return timing_; }
  /// What the generated initial state held (also when a restart replaces it; zeros for an import).
  const InitialCounts& initial() const { return initial_; }

  /// Adds an observer (owned by the run) in its phase; before the loop only.
  template <class T>
  T& add_observer(Phase phase, std::unique_ptr<T> observer)
  {
    T& o = *observer;
    observers_[static_cast<int>(phase)].push_back(std::move(observer));
    return o;
  }
  /// Collective decision of an observer (every rank calls it at the same step): the loop ends
  /// after the current step.
  void request_stop() { stop_ = true; }
  bool stop_requested() const { return stop_; }
  /// A stop signal ends the run (decided on every rank at the same step; see the top).
  bool interrupted() const { return interrupted_; }
  /// Why the case cannot continue from a checkpoint (the first component's reason), or nullptr.
  const char* restart_refusal() const;
  /// Collective: writes a checkpoint of the solver and of every observer's saved state.
  void write_checkpoint(const std::string& filename) const;
  /// The current step is the last one (a stop was requested, or the last step is reached).
  bool at_end() const { return stop_ || solver_->step_count() >= last_step_; }

private:
  void build_solver();
  /// On `--restart`: `part` for every observer, in phase order; std::invalid_argument becomes an
  /// InputError naming --restart.
  void restore(const std::function<void(RunObserver&)>& part);
  void load_initial_state(InitialState& state);
  void loop();
  void check_stop_signal();
  class StopAfterRebuild;
  friend class StopAfterRebuild;
  void finish_and_write();
  void write_summary();
  void tell_how_to_continue() const;

  CaseSetup setup_;
  RunOptions options_;
  MPI_Comm comm_;
  int rank_ = 0, ranks_ = 1;
  Progress progress_;
  std::string dir_;
  std::unique_ptr<dem::DemSolver> solver_;
  long long first_step_ = 0, last_step_ = std::numeric_limits<long long>::max();
  bool stop_ = false, interrupted_ = false;
  bool stop_at_rebuild_ = false; ///< a signal is agreed; the run ends after the next rebuild (sinks)
  StopSignals* signals_ = nullptr; ///< during run()
  std::string stop_checkpoint_;    ///< written when interrupted ("" if refused)
  LoopTiming timing_;
  InitialCounts initial_;
  std::vector<std::unique_ptr<RunObserver>> observers_[4];
};

/// Reads the case (options.case_file with options.overrides) and runs it: the engine of every
/// case command. Throws InputError before anything is written.
RunResult run_case(const RunOptions& options, MPI_Comm comm);
} // namespace tuberflow::apps
