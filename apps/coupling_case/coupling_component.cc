#include "coupling_case/coupling_component.h"

#include "case/case_run.h"
#include "case/case_setup.h"
#include "case/series_file.h"
#include "util/input_error.h"

#include "coupling/coupling_observer.h"
#include "coupling/coupling_parameters.h"
#include "coupling/fem_plugin_loader.h"
#include "coupling/surface_wall.h"

#include <array>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>

namespace tuberflow::apps
{
namespace Patterns = prm::Patterns;
namespace
{
/// The coupled FEM part's checkpoint beside a run's checkpoint `checkpoint` (the same stop).
std::string fem_checkpoint_file(const std::string& checkpoint)
{
  return checkpoint + ".fem";
}

/// Writes the coupling time series (rank 0) and the FEM records; runs in Phase::output. The FEM
/// records are written from the coupling's window callback, i.e. at window ends, where the FEM
/// state and the DEM time agree. It also carries the coupling into the run's checkpoints: the
/// observer's tables, its own row state, and the FEM part's checkpoint file beside them.
class CouplingOutput : public RunObserver
{
public:
  CouplingOutput(CaseRun& run, coupling::CouplingObserver& observer, coupling::FemPart& fem,
                 double output_interval, double fem_interval)
      : run_(run), observer_(observer), fem_(fem),
        file_(run.output_dir() + "/coupling.csv", run.rank() == 0),
        series_(file_.active() ? &file_.out() : nullptr, output_interval), fem_interval_(fem_interval)
  {
  }

  void start(CaseRun& run) override
  {
    // A restart into the directory of the run it continues keeps the rows of the windows
    // completed at the checkpoint and drops the rest; into a new directory the file starts with
    // the header (the series has written rows, so it will not write it again).
    std::ostringstream h;
    coupling::write_series_header(h);
    std::string header = h.str();
    header.pop_back(); // the newline
    const long long done = observer_.windows();
    const long long kept =
        run.options().restart.empty()
            ? -1
            : file_.resume(header, [&](const std::string& row) { return std::atoll(row.c_str()) < done; });
    if (kept < 0)
    {
      file_.open(); // the series writes its header with the first row
      if (series_.any())
      {
        file_.out() << header << '\n';
        file_.end_row();
      }
    }
    // The FEM part has already taken its first step (the window opened in setup()), so its
    // first record is the first window's end.
    observer_.on_window = [this](const coupling::WindowRecord& r) { on_window(r); };
    // FEM energies only for the windows that get a row of coupling.csv.
    observer_.energies_due = [this](double t) { return series_.due(t); };
  }

  void finish(CaseRun& run) override
  {
    // The last window's end as a record, unless the run was stopped: then the FEM records end
    // where its checkpoint has them, and the continuation writes the rest.
    if (!run.interrupted() && observer_.windows() > 0 &&
        last_fem_time_ < observer_.last_window().time)
      fem_.write_output();
    observer_.on_window = nullptr;
    observer_.energies_due = nullptr;
    file_.close();
  }

  void save_files(const std::string& checkpoint) const override
  {
    fem_.write_checkpoint(fem_checkpoint_file(checkpoint)); // collective
  }

  void save_state(std::vector<dem::CheckpointTable>& tables) const override
  {
    observer_.save_state(run_.solver(), tables);
    dem::CheckpointTable t{output_table, 1, {}};
    if (run_.rank() == 0)
      t.rows = {series_.any() ? 1.0 : 0.0, series_.last_time(), next_fem_time_, last_fem_time_};
    tables.push_back(std::move(t));
  }

  void restore_state(const std::string& checkpoint) override
  {
    const dem::CheckpointTable t = dem::read_checkpoint_table(checkpoint, output_table, 1);
    if (t.rows.size() != 4)
      throw std::invalid_argument("checkpoint '" + checkpoint + "': its " + output_table +
                                  " has " + std::to_string(t.rows.size()) +
                                  " values, not 4 (the file is corrupt)");
    series_.resume(t.rows[0] != 0.0, t.rows[1]);
    next_fem_time_ = t.rows[2], last_fem_time_ = t.rows[3];
  }

private:
  static constexpr const char* output_table = "coupling_output";

  void on_window(const coupling::WindowRecord& r)
  {
    series_.add(r);
    file_.end_row(); // a row (with the header before the first) reaches the file as written
    if (fem_interval_ > 0 && r.time >= next_fem_time_)
    {
      fem_.write_output();
      last_fem_time_ = r.time;
      next_fem_time_ = fem_interval_ * (std::floor(r.time / fem_interval_) + 1);
    }
  }

  CaseRun& run_;
  coupling::CouplingObserver& observer_;
  coupling::FemPart& fem_;
  SeriesFile file_; ///< under its final name, row by row: a killed run keeps its rows
  coupling::SeriesWriter series_;
  double fem_interval_;
  double next_fem_time_ = 0, last_fem_time_ = 0;
};

class CouplingComponent final : public CaseComponent
{
public:
  std::string section() const override { return coupling::coupling_section; }
  void declare_parameters(prm::ParameterHandler& prm) const override;
  void parse_parameters(Section& s) override;
  bool enabled() const override { return enabled_; }

  void configure(CaseSetup& c) override;
  void prepare(CaseRun& run, double time_step) override;
  void add_walls(const CaseSetup& c, std::vector<dem::Wall>& walls) override;
  void attach(CaseRun& run) override;
  void finish(CaseRun& run) override;
  void summary(const CaseRun& run, util::Json& j) const override;
  void report(const CaseRun& run) const override;

private:
  bool enabled_ = false;
  std::map<std::string, std::string> entries_;
  double fem_output_interval_ = 0;
  coupling::CouplingParameters params_;
  std::unique_ptr<coupling::FemPart> fem_;
  std::unique_ptr<coupling::CouplingObserver> observer_;
  std::size_t wall_ = 0;
  coupling::FemEnergies final_energies_;          ///< at the end (finish(): collective)
  std::array<double, 3> final_reaction_{};        ///< support reaction at the end [N]
};

void CouplingComponent::declare_parameters(prm::ParameterHandler& prm) const
{
  prm.enter_subsection(section());
  prm.declare_entry("enable", "false", Patterns::Bool(),
                    "Couple a mesh wall of the case to a deformable FEM part (coupling/README.md).");
  prm.declare_entry("mesh wall", "", Patterns::Anything(),
                    "Name of the wall (Walls/names, type = mesh) that the FEM surface drives. Its "
                    "STL must be the FEM surface of `boundary ids` (write it with `tuberflow "
                    "fem-surface PART.prm --boundary-ids IDS --output FILE.stl`). Required.");
  prm.declare_entry("part file", "", Patterns::Anything(),
                    "FEM part file (inputs/fem/*.prm style; its `Coupled part/Solver` chooses "
                    "direct | modal | iterative), relative to the case file. Required.");
  prm.declare_entry("boundary ids", "", Patterns::Anything(),
                    "Comma-separated FEM boundary ids of the surface the particles touch "
                    "(integers in [0, 255]). Required.");
  prm.declare_entry("ratio", "", Patterns::Anything(),
                    "n = dt_FEM / dt_DEM, an integer in [1, 100000] [-]: one FEM step per window "
                    "of n DEM steps. Required.");
  prm.declare_entry("scheme", "explicit", Patterns::Selection("explicit|iterated"),
                    "explicit: staggered, the FEM one window behind (default); iterated: "
                    "fixed-point iterations per window with Aitken relaxation.");
  prm.declare_entry("load predictor", "constant", Patterns::Selection("constant|linear"),
                    "Load the FEM gets for the next window: constant = the last window's H_w; "
                    "linear = 2 H_w - H_w-1 (the iterated scheme's first guess).");
  prm.declare_entry("Aitken initial factor", "0.5", Patterns::Anything(),
                    "omega_0 of the iterated scheme, in (0, 1] [-].");
  prm.declare_entry("relative tolerance", "1e-4", Patterns::Anything(),
                    "Iterated: converged when |H(F) - F| <= rtol |H(F)| + atol, rtol in (0, 1) [-].");
  prm.declare_entry("absolute tolerance", "0", Patterns::Anything(),
                    "atol of the iterated scheme [N], >= 0 (Euclidean norm over all nodal "
                    "components).");
  prm.declare_entry("max iterations", "50", Patterns::Anything(),
                    "Iterated: fixed-point iterations per window, in [1, 1000] [-]; not converging "
                    "is an error.");
  prm.declare_entry("output interval", "0", Patterns::Anything(),
                    "A row of DIR/coupling.csv every this [s] of simulated time, >= 0 (0: every "
                    "window).");
  prm.declare_entry("fem output interval", "0", Patterns::Double(0),
                    "A record of DIR/fem.pvd at the first window end at or after every multiple "
                    "of this [s] (also at the first window's end and at the end); 0: those two only.");
  prm.leave_subsection();
}

void CouplingComponent::parse_parameters(Section& s)
{
  s.enter(section());
  enabled_ = s.boolean("enable");
  for (const char* key :
       {"mesh wall", "part file", "boundary ids", "ratio", "scheme", "load predictor",
        "Aitken initial factor", "relative tolerance", "absolute tolerance", "max iterations",
        "output interval"})
  {
    const std::string v = s.text(key);
    if (!v.empty())
      entries_[key] = v;
  }
  fem_output_interval_ = s.real("fem output interval");
  s.leave();
}

void CouplingComponent::configure(CaseSetup& c)
{
  // Range checks of every key and the existence of the part file (coupling_parameters.h); the
  // messages name "Coupling/<key>", the value and the allowed range.
  params_ = coupling::from_entries(entries_, c.dir);
}

void CouplingComponent::prepare(CaseRun& run, const double time_step)
{
  const std::string& restart = run.options().restart;
  // (A missing checkpoint itself is the runner's error.)
  if (!restart.empty() && std::ifstream(restart).good() &&
      !std::ifstream(fem_checkpoint_file(restart)).good())
    throw InputError("--restart " + restart + ": the FEM part's checkpoint " +
                     fem_checkpoint_file(restart) +
                     " is missing (a coupled run writes it beside each of its checkpoints; keep "
                     "the two together)"); // before the FEM part is loaded
  coupling::FemPartOptions o;
  o.part_file = params_.part_file;
  o.coupled_boundary_ids = params_.boundary_ids;
  o.time_step = static_cast<double>(params_.ratio) * time_step;
  o.output_directory = run.output_dir();
  try
  {
    fem_ = coupling::load_fem_part(o, run.comm());
  }
  catch (const std::invalid_argument& e)
  {
    throw InputError("Coupling/part file = '" + params_.part_file + "': " + e.what());
  }
  observer_ = std::make_unique<coupling::CouplingObserver>(*fem_, params_);
  observer_->record_energies = true;
}

void CouplingComponent::add_walls(const CaseSetup& c, std::vector<dem::Wall>& walls)
{
  (void)c;
  coupling::validate_against_walls(params_, walls);
  wall_ = coupling::coupled_wall_index(params_, walls);
  coupling::check_wall_matches_surface(walls[wall_], observer_->triangles(),
                                       coupling::matching_tolerance(fem_->surface()),
                                       "Coupling/mesh wall");
  walls[wall_] = coupling::make_coupled_wall(walls[wall_], observer_->triangles());
}

void CouplingComponent::attach(CaseRun& run)
{
  // The coupling moves its wall before the wall update: it is the first observer of the step
  // (CouplingObserver::attach adds it to the solver before the runner adds the phased ones).
  const std::string& restart = run.options().restart;
  if (restart.empty())
    observer_->attach(run.solver(), wall_);
  else
    try
    {
      observer_->resume(run.solver(), wall_, restart, fem_checkpoint_file(restart));
    }
    catch (const std::invalid_argument& e)
    {
      throw InputError("--restart " + restart + ": " + e.what());
    }
  run.add_observer(Phase::output,
                   std::make_unique<CouplingOutput>(run, *observer_, *fem_, params_.output_interval,
                                                    fem_output_interval_));
}

void CouplingComponent::finish(CaseRun& run)
{
  (void)run;
  // Collective for a distributed (iterative) FEM part, so here and not in the rank-0 summary().
  final_energies_ = fem_->energies();
  final_reaction_ = fem_->support_reaction();
}

void CouplingComponent::summary(const CaseRun& run, util::Json& j) const
{
  (void)run;
  util::Json k = util::Json::object();
  k["mesh_wall"] = params_.mesh_wall;
  k["part_file"] = params_.part_file;
  k["scheme"] = coupling::to_string(params_.scheme);
  k["load_predictor"] = coupling::to_string(params_.predictor);
  k["ratio"] = params_.ratio;
  k["fem_time_step_s"] = fem_->time_step();
  k["fem_surface_nodes"] = fem_->surface().n_nodes();
  for (const auto& [name, value] : observer_->summary().entries())
    k[name] = value;
  k["fem_kinetic_J"] = final_energies_.kinetic;
  k["fem_strain_J"] = final_energies_.strain;
  k["fem_support_reaction_N"] = {final_reaction_[0], final_reaction_[1], final_reaction_[2]};
  j["coupling"] = k;
}

void CouplingComponent::report(const CaseRun& run) const
{
  if (!run.talk())
    return;
  const auto& r = observer_->last_window();
  std::cout << "coupling: " << observer_->windows() << " windows of " << params_.ratio
            << " DEM steps (" << coupling::to_string(params_.scheme) << "), max deflection "
            << r.max_deflection << " m at the end; " << run.output_dir()
            << "/coupling.csv, fem.pvd" << std::endl;
}
} // namespace

std::shared_ptr<CaseComponent> make_coupling()
{
  return std::make_shared<CouplingComponent>();
}
} // namespace tuberflow::apps
