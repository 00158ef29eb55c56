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
/// One coupled part: a mesh wall of the case driven by an FEM part. A case couples one part (the
/// keys `mesh wall`, `part file`, `boundary ids` of the Coupling section) or several (`parts`,
/// each a subsection with those three keys); the scheme's keys are shared.
struct CoupledPart
{
  std::string name; ///< "" for the one part of the single-part form
  std::map<std::string, std::string> entries;
  coupling::CouplingParameters params;
  std::unique_ptr<coupling::FemPart> fem;
  std::unique_ptr<coupling::CouplingObserver> observer;
  std::size_t wall = 0;
  coupling::FemEnergies final_energies;   ///< at the end (finish(): collective)
  std::array<double, 3> final_reaction{}; ///< support reaction at the end [N]

  /// "" or "_NAME": coupling<suffix>.csv, fem<suffix>.pvd, the checkpoint tables.
  std::string suffix() const { return name.empty() ? "" : "_" + name; }
  /// Where its keys are ("Coupling/" or "Coupling/NAME/").
  std::string key_path() const { return coupling::coupling_section + "/" + (name.empty() ? "" : name + "/"); }
  /// Its FEM part's checkpoint beside a run's checkpoint (the same stop): CHECKPOINT.fem, or
  /// CHECKPOINT.NAME.fem for one of several parts.
  std::string fem_checkpoint_file(const std::string& checkpoint) const
  {
    return checkpoint + (name.empty() ? "" : "." + name) + ".fem";
  }
  /// A message of the coupling's parameter checks with the part's own keys named where they are.
  InputError error(const std::exception& e) const
  {
    std::string m = e.what();
    for (const char* key : {"mesh wall", "part file", "boundary ids", "part Young's modulus"})
    {
      const std::string bare = coupling::coupling_section + "/" + key;
      if (!name.empty() && m.rfind(bare, 0) == 0)
        m = key_path() + m.substr(coupling::coupling_section.size() + 1);
    }
    return InputError(m);
  }
};

/// Writes one part's coupling time series (rank 0) and FEM records; runs in Phase::output. The
/// FEM records are written from the coupling's window callback, i.e. at window ends, where the FEM
/// state and the DEM time agree. It also carries the part into the run's checkpoints: the
/// observer's tables, its own row state, and the FEM part's checkpoint file beside them.
class CouplingOutput : public RunObserver
{
public:
  CouplingOutput(CaseRun& run, CoupledPart& part, double fem_interval)
      : run_(run), part_(part), observer_(*part.observer), fem_(*part.fem),
        file_(run.output_dir() + "/coupling" + part.suffix() + ".csv", run.rank() == 0),
        series_(file_.active() ? &file_.out() : nullptr, part.params.output_interval),
        fem_interval_(fem_interval), output_table_("coupling" + part.suffix() + "_output")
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
    fem_.write_checkpoint(part_.fem_checkpoint_file(checkpoint)); // collective
  }

  void save_state(std::vector<dem::CheckpointTable>& tables) const override
  {
    observer_.save_state(run_.solver(), tables);
    dem::CheckpointTable t{output_table_, 1, {}};
    if (run_.rank() == 0)
      t.rows = {series_.any() ? 1.0 : 0.0, series_.last_time(), next_fem_time_, last_fem_time_};
    tables.push_back(std::move(t));
  }

  void restore_state(const std::string& checkpoint) override
  {
    const dem::CheckpointTable t = dem::read_checkpoint_table(checkpoint, output_table_, 1);
    if (t.rows.size() != 4)
      throw std::invalid_argument("checkpoint '" + checkpoint + "': its " + output_table_ +
                                  " has " + std::to_string(t.rows.size()) +
                                  " values, not 4 (the file is corrupt)");
    series_.resume(t.rows[0] != 0.0, t.rows[1]);
    next_fem_time_ = t.rows[2], last_fem_time_ = t.rows[3];
  }

private:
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
  const CoupledPart& part_;
  coupling::CouplingObserver& observer_;
  coupling::FemPart& fem_;
  SeriesFile file_; ///< under its final name, row by row: a killed run keeps its rows
  coupling::SeriesWriter series_;
  double fem_interval_;
  std::string output_table_;
  double next_fem_time_ = 0, last_fem_time_ = 0;
};

/// The keys of one part, in the Coupling section or in a part's subsection.
constexpr const char* part_keys[] = {"mesh wall", "part file", "boundary ids",
                                     "part Young's modulus"};
/// The scheme's keys, shared by all parts.
constexpr const char* shared_keys[] = {"ratio", "scheme", "load predictor", "Aitken initial factor",
                                       "relative tolerance", "absolute tolerance",
                                       "max iterations", "output interval", "overlap at start"};

void declare_part_keys(prm::ParameterHandler& prm)
{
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
  prm.declare_entry("part Young's modulus", "", Patterns::Anything(),
                    "E of the part's material [Pa], in (0, 1e12], instead of the part file's "
                    "(a part of one material); empty: the part file's. What follows from E "
                    "follows it: a part pre-stretched by its Dirichlet data (the Paper 1 rig's "
                    "strap) has its tension scale with E. A numeric key for the validation "
                    "workflow's compliance candidates.");
}

class CouplingComponent final : public CaseComponent
{
public:
  std::string section() const override { return coupling::coupling_section; }
  void declare_parameters(prm::ParameterHandler& prm) const override;
  std::string names_key() const override { return "parts"; }
  void declare_named(prm::ParameterHandler& prm,
                     const std::vector<std::string>& names) const override;
  void parse_parameters(Section& s) override;
  bool enabled() const override { return enabled_; }

  void configure(CaseSetup& c) override;
  void prepare(CaseRun& run, double time_step) override;
  void add_walls(const CaseSetup& c, std::vector<dem::Wall>& walls) override;
  void attach(CaseRun& run) override;
  void check_state(CaseRun& run) override;
  void finish(CaseRun& run) override;
  void summary(const CaseRun& run, util::Json& j) const override;
  void report(const CaseRun& run) const override;

private:
  util::Json part_summary(const CoupledPart& p) const;
  /// Loads p's FEM part (its clamp carried by the wall's motion, if it has one) and its observer.
  void load_part(CoupledPart& p, const CaseSetup& c, const dem::Wall& wall);

  MPI_Comm comm_ = MPI_COMM_NULL; ///< the run's (prepare())
  std::string output_dir_;
  double time_step_ = 0; ///< dt_DEM [s]
  bool enabled_ = false;
  std::map<std::string, std::string> shared_;
  double fem_output_interval_ = 0;
  std::vector<CoupledPart> parts_;
};

void CouplingComponent::declare_parameters(prm::ParameterHandler& prm) const
{
  prm.enter_subsection(section());
  prm.declare_entry("enable", "false", Patterns::Bool(),
                    "Couple mesh walls of the case to deformable FEM parts (coupling/README.md).");
  prm.declare_entry("parts", "", Patterns::List(Patterns::Anything()),
                    "Several coupled parts: their names, each a subsection of Coupling with its "
                    "own `mesh wall`, `part file` and `boundary ids` (the scheme's keys below "
                    "are shared; scheme = explicit). Empty: the one part of the three keys here.");
  declare_part_keys(prm);
  prm.declare_entry("ratio", "", Patterns::Anything(),
                    "n = dt_FEM / dt_DEM, an integer in [1, 100000] [-]: one FEM step per window "
                    "of n DEM steps. Required.");
  prm.declare_entry("scheme", "explicit", Patterns::Selection("explicit|iterated"),
                    "explicit: staggered, the FEM one window behind (default); iterated: "
                    "fixed-point iterations per window with Aitken relaxation (one part only).");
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
                    "A row of DIR/coupling.csv (coupling_NAME.csv per part) every this [s] of "
                    "simulated time, >= 0 (0: every window).");
  prm.declare_entry("overlap at start", "error", Patterns::Selection("error|allow"),
                    "error: a particle touching a coupled surface at the start is an input error "
                    "(default); allow: it is not, e.g. a machine's blades already inside an "
                    "imported agglomerate, as its rigid blades would be (the first windows then "
                    "carry the push-out forces to the FEM).");
  prm.declare_entry("fem output interval", "0", Patterns::Double(0),
                    "A record of DIR/fem.pvd (fem_NAME.pvd per part) at the first window end at or "
                    "after every multiple of this [s] (also at the first window's end and at the "
                    "end); 0: those two only.");
  prm.leave_subsection();
}

void CouplingComponent::declare_named(prm::ParameterHandler& prm,
                                      const std::vector<std::string>& names) const
{
  prm.enter_subsection(section());
  for (const auto& name : names)
  {
    prm.enter_subsection(name);
    declare_part_keys(prm);
    prm.leave_subsection();
  }
  prm.leave_subsection();
}

void CouplingComponent::parse_parameters(Section& s)
{
  s.enter(section());
  enabled_ = s.boolean("enable");
  const auto read = [&](const char* key, std::map<std::string, std::string>& into) {
    const std::string v = s.text(key);
    if (!v.empty())
      into[key] = v;
  };
  for (const char* key : shared_keys)
    read(key, shared_);
  fem_output_interval_ = s.real("fem output interval");
  parts_.clear();
  const std::vector<std::string> names = prm::split_string_list(s.text("parts"));
  if (names.empty())
  {
    parts_.emplace_back();
    for (const char* key : part_keys)
      read(key, parts_.back().entries);
  }
  else
  {
    for (const char* key : part_keys)
      if (!s.text(key).empty())
        throw InputError(s.path(key) + " = '" + s.text(key) + "': with " + s.path("parts") +
                         " set, each part's subsection has its own " + key +
                         " (leave this one empty)");
    for (const auto& name : names)
    {
      parts_.emplace_back();
      parts_.back().name = name;
      s.enter(name);
      for (const char* key : part_keys)
        read(key, parts_.back().entries);
      s.leave();
    }
  }
  s.leave();
}

void CouplingComponent::configure(CaseSetup& c)
{
  // Range checks of every key and the existence of the part files (coupling_parameters.h); the
  // messages name "Coupling/<key>" (or "Coupling/<part>/<key>"), the value and the allowed range.
  for (CoupledPart& p : parts_)
  {
    std::map<std::string, std::string> entries = shared_;
    entries.insert(p.entries.begin(), p.entries.end());
    try
    {
      p.params = coupling::from_entries(entries, c.dir);
    }
    catch (const std::invalid_argument& e)
    {
      throw p.error(e);
    }
  }
  if (parts_.size() > 1 && parts_.front().params.scheme == coupling::Scheme::iterated)
    throw InputError(coupling::coupling_section + "/scheme = iterated is allowed with one part "
                     "only; with " + std::to_string(parts_.size()) + " parts (" +
                     coupling::coupling_section + "/parts) use explicit (an iteration re-runs the "
                     "DEM window for one part's surface while the others would stand still)");
  for (std::size_t a = 0; a < parts_.size(); ++a)
    for (std::size_t b = 0; b < a; ++b)
      if (parts_[a].params.mesh_wall == parts_[b].params.mesh_wall)
        throw InputError(parts_[a].key_path() + "mesh wall = '" + parts_[a].params.mesh_wall +
                         "' is already coupled to part '" + parts_[b].name +
                         "' (allowed: one part per wall)");
}

void CouplingComponent::prepare(CaseRun& run, const double time_step)
{
  const std::string& restart = run.options().restart;
  for (CoupledPart& p : parts_)
    // (A missing checkpoint itself is the runner's error.)
    if (!restart.empty() && std::ifstream(restart).good() &&
        !std::ifstream(p.fem_checkpoint_file(restart)).good())
      throw InputError("--restart " + restart + ": the FEM part's checkpoint " +
                       p.fem_checkpoint_file(restart) +
                       " is missing (a coupled run writes it beside each of its checkpoints; "
                       "keep the two together)"); // before the FEM part is loaded
  // The parts are loaded in add_walls(), where their walls (and so their motions) are known.
  comm_ = run.comm();
  output_dir_ = run.output_dir();
  time_step_ = time_step;
}

coupling::RigidMotion rigid_motion(const dem::Pose& pose)
{
  // x = R X + c for a wall body point X (= the FEM part's reference point); the velocity field
  // v_c + omega x (x - c): RigidMotion with pivot 0, translation c, velocity v_c of that point.
  coupling::RigidMotion m;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      m.rotation[3 * i + j] = pose.R.m[i][j];
  m.translation = {pose.c.x, pose.c.y, pose.c.z};
  m.omega = {pose.omega.x, pose.omega.y, pose.omega.z};
  m.velocity = {pose.v_c.x, pose.v_c.y, pose.v_c.z};
  return m;
}

void CouplingComponent::load_part(CoupledPart& p, const CaseSetup& c, const dem::Wall& wall)
{
  coupling::FemPartOptions o;
  o.part_file = p.params.part_file;
  o.coupled_boundary_ids = p.params.boundary_ids;
  o.time_step = static_cast<double>(p.params.ratio) * time_step_;
  o.youngs_modulus = p.params.part_youngs_modulus;
  o.output_directory = output_dir_;
  o.output_name = "fem" + p.suffix();
  // One gravity field for particles and parts: the case's (or its machine's, e.g. the
  // separator's tilted one), not the part file's.
  o.gravity = {c.solver.gravity.x, c.solver.gravity.y, c.solver.gravity.z};
  o.override_gravity = true;
  // A wall with a prescribed motion (a machine's blade on its hub) carries the part's clamped
  // boundary: the part's reference configuration is the wall's body frame.
  if (wall.motion().type != dem::Kinematics::Type::fixed || wall.motion().placed)
  {
    const dem::Kinematics motion = wall.motion();
    o.boundary_motion = [motion](double t) { return rigid_motion(motion.at(t)); };
    o.steady_boundary_motion = motion.type == dem::Kinematics::Type::fixed;
  }
  try
  {
    p.fem = coupling::load_fem_part(o, comm_);
  }
  catch (const coupling::PartOptionError& e) // a key of the case, not of the part file
  {
    throw InputError(p.key_path() + e.what());
  }
  catch (const std::invalid_argument& e)
  {
    throw InputError(p.key_path() + "part file = '" + p.params.part_file + "': " + e.what());
  }
  p.observer = std::make_unique<coupling::CouplingObserver>(*p.fem, p.params);
  p.observer->record_energies = true;
  p.observer->checkpoint_name = "coupling" + p.suffix();
  if (!p.name.empty()) // several parts: say which one failed
    p.observer->part_label = "coupled part '" + p.name + "' (wall " + p.params.mesh_wall + ")";
}

void CouplingComponent::add_walls(const CaseSetup& c, std::vector<dem::Wall>& walls)
{
  for (CoupledPart& p : parts_)
  {
    try
    {
      coupling::validate_against_walls(p.params, walls);
      p.wall = coupling::coupled_wall_index(p.params, walls);
    }
    catch (const std::invalid_argument& e)
    {
      throw p.error(e);
    }
    load_part(p, c, walls[p.wall]);
    try
    {
      coupling::check_wall_matches_surface(walls[p.wall], p.observer->triangles(),
                                           coupling::matching_tolerance(p.fem->surface()),
                                           p.key_path() + "mesh wall");
      walls[p.wall] = coupling::make_coupled_wall(walls[p.wall], p.observer->triangles());
    }
    catch (const std::invalid_argument& e)
    {
      throw p.error(e);
    }
  }
}

void CouplingComponent::attach(CaseRun& run)
{
  // The coupling moves its walls before the wall update: its observers are the first of the
  // step (CouplingObserver::attach adds each to the solver before the runner adds the phased
  // ones), in the order of the parts.
  const std::string& restart = run.options().restart;
  for (CoupledPart& p : parts_)
  {
    if (restart.empty())
      p.observer->attach(run.solver(), p.wall);
    else
      try
      {
        p.observer->resume(run.solver(), p.wall, restart, p.fem_checkpoint_file(restart));
      }
      catch (const std::invalid_argument& e)
      {
        throw InputError("--restart " + restart + ": " + e.what());
      }
    run.add_observer(Phase::output, std::make_unique<CouplingOutput>(run, p, fem_output_interval_));
  }
}

void CouplingComponent::check_state(CaseRun& run)
{
  // An imported state (the separator's agglomerate) starts the coupling in the first step: its
  // start-up checks here, before the output directory is made.
  for (CoupledPart& p : parts_)
    try
    {
      p.observer->check_imported_start(run.solver());
    }
    catch (const std::invalid_argument& e)
    {
      throw p.error(e);
    }
}

void CouplingComponent::finish(CaseRun& run)
{
  (void)run;
  // Collective for a distributed (iterative) FEM part, so here and not in the rank-0 summary().
  for (CoupledPart& p : parts_)
  {
    p.final_energies = p.fem->energies();
    p.final_reaction = p.fem->support_reaction();
  }
}

util::Json CouplingComponent::part_summary(const CoupledPart& p) const
{
  util::Json k = util::Json::object();
  k["mesh_wall"] = p.params.mesh_wall;
  k["part_file"] = p.params.part_file;
  if (p.params.part_youngs_modulus)
    k["part_youngs_modulus_Pa"] = *p.params.part_youngs_modulus;
  k["scheme"] = coupling::to_string(p.params.scheme);
  k["load_predictor"] = coupling::to_string(p.params.predictor);
  k["ratio"] = p.params.ratio;
  k["fem_time_step_s"] = p.fem->time_step();
  k["fem_surface_nodes"] = p.fem->surface().n_nodes();
  for (const auto& [name, value] : p.observer->summary().entries())
    k[name] = value;
  k["fem_kinetic_J"] = p.final_energies.kinetic;
  k["fem_strain_J"] = p.final_energies.strain;
  k["fem_support_reaction_N"] = {p.final_reaction[0], p.final_reaction[1], p.final_reaction[2]};
  // Steps whose Newton failed whole and were retaken in substeps (fem_part_integrated.cc).
  k["fem_substepped_steps"] = static_cast<double>(p.fem->statistics().substepped_steps);
  k["fem_relinearisations"] = static_cast<double>(p.fem->statistics().relinearisations);
  // The direct model's factorisations (a neo-Hookean part: how often its Newton tangent was
  // renewed; fem/README.md, "Fast time steps for coupled parts").
  k["fem_factorisations"] = static_cast<double>(p.fem->statistics().factorisations);
  return k;
}

void CouplingComponent::summary(const CaseRun& run, util::Json& j) const
{
  (void)run;
  // One part: its keys under "coupling"; several: under "coupling" / the part's name.
  if (parts_.size() == 1 && parts_.front().name.empty())
  {
    j["coupling"] = part_summary(parts_.front());
    return;
  }
  util::Json all = util::Json::object();
  for (const CoupledPart& p : parts_)
    all[p.name] = part_summary(p);
  j["coupling"] = all;
}

void CouplingComponent::report(const CaseRun& run) const
{
  if (!run.talk())
    return;
  for (const CoupledPart& p : parts_)
  {
    const auto& r = p.observer->last_window();
    std::cout << "coupling" << (p.name.empty() ? "" : " " + p.name) << ": "
              << p.observer->windows() << " windows of " << p.params.ratio << " DEM steps ("
              << coupling::to_string(p.params.scheme) << "), max deflection "
              << r.max_deflection << " m, deformation " << r.max_deformation
              << " m (without the rigid motion) at the end; " << run.output_dir() << "/coupling"
              << p.suffix() << ".csv, fem" << p.suffix() << ".pvd" << std::endl;
  }
}
} // namespace

std::shared_ptr<CaseComponent> make_coupling()
{
  return std::make_shared<CouplingComponent>();
}
} // namespace tuberflow::apps
