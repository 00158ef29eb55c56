#include "case/case_run.h"

#include "case/standard_outputs.h"
#include "util/json.h"

#include "dem/output.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>

namespace tuberflow::apps
{
namespace
{
/// Collective: creates the output directory (with DIR/snapshots when `snapshots`) on rank 0
/// before any rank writes into it.
void prepare_output_dir(const std::string& dir, bool snapshots, MPI_Comm comm)
{
  int rank = 0;
  MPI_Comm_rank(comm, &rank);
  if (rank == 0)
  {
    std::filesystem::create_directories(dir);
    if (snapshots)
      std::filesystem::create_directories(dir + "/snapshots");
  }
  MPI_Barrier(comm);
}

/// `a` as one word of a POSIX shell command line.
std::string shell_word(const std::string& a)
{
  if (!a.empty() && a.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ"
                                        "0123456789_-+=.,/:@%") == std::string::npos)
    return a;
  std::string q = "'";
  for (char ch : a)
    q += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
  return q + "'";
}

template <class F>
void for_each_component(CaseSetup& c, F f)
{
  f(static_cast<CaseComponent&>(*c.machine));
  for (const auto& component : c.components)
    f(*component);
}
} // namespace

/// With sinks, a signal ends the run at the first step after it that rebuilds (see case_run.h):
/// after_forces comes after the step's rebuild decision and before every end_of_step.
class CaseRun::StopAfterRebuild : public RunObserver
{
public:
  explicit StopAfterRebuild(CaseRun& run) : run_(run) {}
  void after_forces(dem::DemSolver& s) override
  {
    if (run_.stop_at_rebuild_ && s.last_rebuild_step() == s.step_count() &&
        s.step_count() < run_.last_step_)
      run_.interrupted_ = run_.stop_ = true;
  }

private:
  CaseRun& run_;
};

CaseRun::CaseRun(CaseSetup setup, const RunOptions& options, MPI_Comm comm)
    : setup_(std::move(setup)), options_(options), comm_(comm),
      progress_(setup_.output.progress_interval),
      dir_(options_.output_dir.empty() ? "output/" + setup_.name : options_.output_dir)
{
  MPI_Comm_rank(comm_, &rank_);
  MPI_Comm_size(comm_, &ranks_);
  build_solver();
  // Observers are in place before setup(), which calls after_forces() for the initial forces.
  for_each_component(setup_, [&](CaseComponent& c) { c.attach(*this); });
  add_observer(Phase::output, std::make_unique<Checkpoints>(*this));
  if (!setup_.solver.sinks.empty())
    add_observer(Phase::drive, std::make_unique<StopAfterRebuild>(*this));
  for (auto& phase : observers_)
    for (auto& o : phase)
      solver_->add_observer(*o);
  restore([&](RunObserver& o) { o.restore_walls(options_.restart, *solver_); });
  solver_->setup();
  first_step_ = solver_->step_count();
  for_each_component(setup_, [&](CaseComponent& c) { c.check_state(*this); });
  restore([&](RunObserver& o) { o.restore_state(options_.restart); });
}

void CaseRun::restore(const std::function<void(RunObserver&)>& part)
{
  if (options_.restart.empty())
    return;
  try
  {
    for (auto& phase : observers_)
      for (auto& o : phase)
        part(*o);
  }
  catch (const std::invalid_argument& e)
  {
    throw InputError(std::string("--restart: ") + e.what());
  }
}

void CaseRun::write_checkpoint(const std::string& filename) const
{
  std::vector<dem::CheckpointTable> tables;
  for (const auto& phase : observers_)
    for (const auto& o : phase)
    {
      o->save_files(filename); // first: the checkpoint's existence means its files are complete
      o->save_state(tables);
    }
  dem::write_checkpoint(*solver_, filename, tables);
}

CaseRun::~CaseRun() = default;

const char* CaseRun::restart_refusal() const
{
  if (const char* why = setup_.machine->restart_refusal())
    return why;
  for (const auto& component : setup_.components)
    if (const char* why = component->restart_refusal())
      return why;
  return nullptr;
}

void CaseRun::build_solver()
{
  Machine& machine = *setup_.machine;
  InitialState state = machine.initial_state(setup_);
  initial_.spheres = static_cast<long long>(state.spheres.size());
  initial_.clumps = static_cast<long long>(state.clumps.size());
  for (std::size_t k = 0; k < state.clumps.size(); ++k)
    initial_.clump_mass += state.clumps.mass[k];
  dem::SolverParameters sp = setup_.solver;
  sp.time_step =
      std::min(choose_time_step(setup_, state.spheres), choose_time_step(setup_, state.members));
  for_each_component(setup_, [&](CaseComponent& c) { c.prepare(*this, sp.time_step); });
  std::vector<dem::Wall> walls = make_walls(setup_);
  for_each_component(setup_, [&](CaseComponent& c) { c.add_walls(setup_, walls); });
  if (!options_.restart.empty() && !std::ifstream(options_.restart).good())
    throw InputError("--restart " + options_.restart + ": checkpoint file not found");
  if (!options_.restart.empty() && restart_refusal())
    throw InputError(std::string("--restart: ") + restart_refusal());
  solver_ = std::make_unique<dem::DemSolver>(comm_, sp, setup_.domain, make_material_table(setup_),
                                             std::move(walls));
  load_initial_state(state);
  if (machine.stops_at_end_time())
    last_step_ = std::llround(setup_.simulation.end_time / sp.time_step);
}

void CaseRun::load_initial_state(InitialState& state)
{
  try
  {
    if (!options_.restart.empty())
      dem::read_checkpoint(*solver_, options_.restart);
    else if (!state.import_file.empty())
      dem::read_checkpoint(*solver_, state.import_file, state.import);
    else
    {
      solver_->add_particles(state.spheres);
      solver_->add_clumps(state.clumps, state.members);
    }
  }
  catch (const std::invalid_argument& e)
  {
    throw InputError(
        (options_.restart.empty() ? state.import_key + ": " : std::string("--restart: ")) +
        e.what());
  }
}

RunResult CaseRun::run()
{
  prepare_output_dir(dir_, setup_.output.snapshot_interval > 0, comm_);
  if (talk())
    setup_.machine->announce(*this);
  StopSignals signals; // until the end of run(): a later signal is raised again then
  signals_ = &signals;
  for (auto& phase : observers_)
    for (auto& o : phase)
      o->start(*this);
  loop();
  finish_and_write();
  signals_ = nullptr;
  RunResult r;
  r.case_name = setup_.name;
  r.output_dir = dir_;
  r.wall_time = timing_.wall_time;
  r.steps = solver_->step_count();
  r.machine = setup_.machine;
  r.interrupted = interrupted_;
  r.checkpoint = stop_checkpoint_;
  if (!options_.keep_output)
  {
    MPI_Barrier(comm_);
    if (rank_ == 0)
      std::filesystem::remove_all(dir_);
  }
  return r;
}

void CaseRun::loop()
{
  const long long timed_from = first_step_ + setup_.simulation.warmup_steps;
  double timed_start = MPI_Wtime();
  while (!stop_ && solver_->step_count() < last_step_)
  {
    if (solver_->step_count() == timed_from)
    {
      MPI_Barrier(comm_);
      timed_start = MPI_Wtime();
      timing_.particles = solver_->stats().particles;
    }
    check_stop_signal();
    solver_->step();
  }
  MPI_Barrier(comm_);
  timing_.timed_loop = MPI_Wtime() - timed_start;
  timing_.timed_steps = solver_->step_count() - std::max(timed_from, first_step_);
  timing_.wall_time = progress_.elapsed();
}

void CaseRun::check_stop_signal()
{
  // Before the steps that end on a multiple of stop_check_steps: a stopped run ends there.
  // (A signal during the run's very last step just lets it finish: nothing is left to continue.)
  const long long next = solver_->step_count() + 1;
  if (stop_at_rebuild_ || !signals_ || next % stop_check_steps != 0 || next >= last_step_ ||
      !signals_->agreed(comm_))
    return;
  if (setup_.solver.sinks.empty())
    interrupted_ = stop_ = true; // the step about to be taken is the last one
  else
    stop_at_rebuild_ = true; // the first step from here that rebuilds is (StopAfterRebuild)
}

void CaseRun::finish_and_write()
{
  for (auto& phase : observers_)
    for (auto& o : phase)
      o->finish(*this);
  for_each_component(setup_, [&](CaseComponent& c) { c.finish(*this); });
  const StateFile state = setup_.machine->state_file();
  if (interrupted_)
  {
    // Not the final state file (an incomplete state under that name would pass for a finished
    // run's), but a numbered checkpoint to continue from, if the case can be continued. A run
    // whose output goes with it (a model run of validate) has nothing to continue from.
    if (options_.keep_output && !restart_refusal())
    {
      stop_checkpoint_ = dir_ + "/checkpoint_" + std::to_string(solver_->step_count()) + ".h5";
      write_checkpoint(stop_checkpoint_);
    }
  }
  else if (state.always || setup_.output.final_checkpoint)
    write_checkpoint(dir_ + "/" + state.name);
  if (rank_ != 0)
    return;
  write_summary();
  for_each_component(setup_, [&](CaseComponent& c) { c.report(*this); });
  if (interrupted_ && options_.keep_output)
    tell_how_to_continue();
}

void CaseRun::write_summary()
{
  util::Json j = util::Json::object();
  j["case"] = setup_.name;
  j["ranks"] = ranks_;
  j["time_step_s"] = time_step();
  j["interrupted"] = interrupted_;
  if (interrupted_)
  {
    j["stop_signal"] = signals_->name();
    j["stop_step"] = solver_->step_count();
    j["stop_time_s"] = solver_->time();
    j["stop_checkpoint"] = stop_checkpoint_.empty() ? util::Json() : util::Json(stop_checkpoint_);
  }
  for_each_component(setup_, [&](CaseComponent& c) { c.summary(*this, j); });
  util::write_json(dir_ + "/summary.json", j);
}

void CaseRun::tell_how_to_continue() const
{
  std::cerr << "tuberflow: stopped by " << signals_->name() << " at step " << solver_->step_count()
            << " (t = " << solver_->time() << " s); outputs written to " << dir_
            << ", summary.json marked interrupted\n";
  if (stop_checkpoint_.empty())
  {
    std::cerr << "tuberflow: no checkpoint: " << restart_refusal() << std::endl;
    return;
  }
  std::cerr << "tuberflow: checkpoint " << stop_checkpoint_ << "; continue with:\n  tuberflow run "
            << shell_word(options_.case_file) << " --output " << shell_word(dir_);
  for (const auto& o : options_.overrides)
    std::cerr << " --set " << shell_word(o);
  std::cerr << " --restart " << shell_word(stop_checkpoint_) << std::endl;
}

RunResult run_case(const RunOptions& options, MPI_Comm comm)
{
  CaseSetup c = read_case(options.case_file, options.overrides);
  const std::string section = c.machine->section();
  if (!options.require_machine.empty() && section != options.require_machine)
    throw InputError(options.require_message);
  CaseRun run(std::move(c), options, comm);
  return run.run();
}
} // namespace tuberflow::apps
