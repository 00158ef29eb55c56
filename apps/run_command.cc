// `tuberflow run CASE.prm [--output DIR] [--set section/key=value ...] [--restart FILE]`
#include "case_setup.h"
#include "cli.h"
#include "commands.h"
#include "json_writer.h"
#include "run_case.h"
#include "case_args.h"
#include "util/text.h"

#include "dem/output.h"
#include "dem/restitution.h"
#include "dem/sensors.h"
#include "dem/solver.h"

#include <algorithm>
#include <chrono>
#include <memory>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>

namespace tuberflow::apps
{
namespace
{
const char* run_usage =
    "usage: tuberflow run CASE.prm [--output DIR] [--set section/key=value ...] [--restart FILE]\n"
    "       tuberflow run --print-parameters [CASE.prm]\n"
    "Runs a DEM case. Writes DIR/summary.json (headline results), DIR/timeseries.csv,\n"
    "DIR/particles.xdmf + DIR/snapshots/*.h5 (ParaView), DIR/checkpoint.h5 (restart).\n"
    "DIR defaults to output/<case name>. --restart continues from a checkpoint.\n";

RunOptions parse_args(const Args& args)
{
  RunOptions o;
  const CaseArgs c = parse_case_args(
      args, run_usage,
      [&](const std::string& a, const std::function<std::string()>& value) {
        if (a == "--restart")
          o.restart = value();
        else if (a == "--print-parameters")
          o.print_parameters = true;
        else
          return false;
        return true;
      },
      /*case_optional=*/true);
  if (c.case_file.empty() && !o.print_parameters)
    throw InputError(std::string("no case file given\n") + run_usage);
  o.case_file = c.case_file, o.output_dir = c.output_dir, o.overrides = c.overrides;
  return o;
}

std::string fmt(double v, int prec = 3) { return util::significant(v, prec); }

class CsvSeries
{
public:
  CsvSeries(std::string file, bool active) : file_(std::move(file)), active_(active)
  {
    if (active_)
      out_.open(file_ + ".part");
  }
  void header(const std::vector<dem::Wall>& walls, const std::vector<std::string>& bond_classes = {})
  {
    if (!active_)
      return;
    out_ << "step,time_s,particles,contacts,wall_contacts,kinetic_translational_J,"
            "kinetic_rotational_J,max_overlap_ratio";
    for (const auto& w : walls)
      out_ << "," << w.name() << "_Fx_N," << w.name() << "_Fy_N," << w.name() << "_Fz_N";
    for (const auto& b : bond_classes)
      out_ << ",bonds_" << b << "_intact,bonds_" << b << "_broken";
    out_ << "\n";
  }
  void row(const dem::DemSolver& s, const dem::SolverStats& st)
  {
    if (!active_)
      return;
    out_ << s.step_count() << "," << std::setprecision(10) << s.time() << "," << st.particles << ","
         << st.contacts << "," << st.wall_contacts << "," << std::setprecision(8)
         << st.kinetic_translational << "," << st.kinetic_rotational << "," << st.max_overlap_ratio;
    for (const auto& w : s.walls())
      out_ << "," << w.total_force.x << "," << w.total_force.y << "," << w.total_force.z;
    for (std::size_t k = 0; k < st.bonds.intact.size(); ++k)
      out_ << "," << st.bonds.intact[k] << "," << st.bonds.broken[k];
    out_ << "\n";
  }
  void commit()
  {
    if (!active_)
      return;
    out_.close();
    dem::commit_file(file_);
  }

private:
  std::string file_;
  bool active_;
  std::ofstream out_;
};

long long steps_for(double interval, double dt)
{
  return interval > 0 ? std::max(1LL, std::llround(interval / dt)) : 0;
}

/// The Paper 1 rig's sensors and its stop criterion ("until the belt is empty").
class RigMonitor
{
public:
  RigMonitor(dem::DemSolver& s, const CaseSetup& c, double initial_mass, long long tubers)
      : retention_(rig_layout(c.rig).retention),
        spin_(s, rig_plate_wall(c), rig_layout(c.rig).spin_axis), initial_mass_(initial_mass),
        tubers_(tubers), check_every_(std::max(1LL, std::llround(c.rig.check_interval / s.parameters().time_step)))
  {
  }
  /// After every step; returns true (on all ranks) once every tuber is retained or removed.
  bool update(dem::DemSolver& s)
  {
    retention_.update(s);
    spin_.update(s);
    if (s.step_count() % check_every_ != 0)
      return false;
    return settled(s);
  }
  bool settled(dem::DemSolver& s)
  {
    long long local[2] = {static_cast<long long>(retention_.local_events().size()),
                          static_cast<long long>(spin_.local_events().size())}, global[2];
    MPI_Allreduce(local, global, 2, MPI_LONG_LONG, MPI_SUM, s.comm());
    retained_ = global[0], spins_ = global[1];
    return retained_ + s.dropped() >= tubers_;
  }
  long long retained() const { return retained_; }
  long long spins() const { return spins_; }
  const dem::RetentionSensor& retention() const { return retention_; }
  const dem::ImpactSpinSensor& spin() const { return spin_; }
  double initial_mass() const { return initial_mass_; }
  long long tubers() const { return tubers_; }

private:
  dem::RetentionSensor retention_;
  dem::ImpactSpinSensor spin_;
  double initial_mass_;
  long long tubers_, check_every_;
  long long retained_ = 0, spins_ = 0;
};

double mean_of(const std::vector<double>& v)
{
  double m = 0;
  for (double x : v)
    m += x;
  return v.empty() ? 0.0 : m / double(v.size());
}

double std_of(const std::vector<double>& v) ///< sample standard deviation (n - 1)
{
  if (v.size() < 2)
    return 0.0;
  const double m = mean_of(v);
  double s = 0;
  for (double x : v)
    s += (x - m) * (x - m);
  return std::sqrt(s / double(v.size() - 1));
}
} // namespace

int run_command(const Args& args, MPI_Comm comm)
{
  int rank = 0;
  MPI_Comm_rank(comm, &rank);
  const RunOptions opt = parse_args(args);
  if (opt.print_parameters)
  {
    if (rank == 0)
      print_parameters(opt.case_file, std::cout);
    return 0;
  }
  run_case(opt, comm);
  return 0;
}

RunResult run_case(const RunOptions& opt, MPI_Comm comm)
{
  int rank = 0, n_ranks = 1;
  MPI_Comm_rank(comm, &rank);
  MPI_Comm_size(comm, &n_ranks);
  const bool talk = rank == 0 && !opt.quiet;

  // 1. Everything that can fail on bad input happens before any output exists.
  const CaseSetup c = read_case(opt.case_file, opt.overrides);
  if (c.separator.enabled)
    throw InputError("Paper2 separator/enable = true: run this case with `tuberflow separator " + opt.case_file + "`");
  dem::ParticleStore particles = make_particles(c);
  auto [clumps, members] = make_clumps(c, particles);
  dem::SolverParameters sp = c.solver;
  sp.time_step = std::min(choose_time_step(c, particles), choose_time_step(c, members));
  std::vector<dem::Wall> walls = make_walls(c);
  dem::MaterialTable table = make_material_table(c);
  if (!opt.restart.empty() && !std::ifstream(opt.restart).good())
    throw InputError("--restart " + opt.restart + ": checkpoint file not found");
  if (!opt.restart.empty() && c.rig.enabled)
    throw InputError("--restart: cases with Paper1 rig/enable = true cannot be restarted (the sensors' "
                     "recorded events are not part of a checkpoint); rerun the case from the start");
  double initial_mass = 0;
  for (std::size_t k = 0; k < clumps.size(); ++k)
    initial_mass += clumps.mass[k];
  const long long n_tubers = static_cast<long long>(clumps.size());

  const std::string dir = prepare_output_dir(opt.output_dir, c.name, c.output.snapshot_interval > 0, comm);

  const auto wall_start = std::chrono::steady_clock::now();
  dem::DemSolver solver(comm, sp, c.domain, std::move(table), std::move(walls));
  if (opt.restart.empty())
  {
    solver.add_particles(particles);
    solver.add_clumps(clumps, members);
  }
  else
  {
    try
    {
      dem::read_checkpoint(solver, opt.restart);
    }
    catch (const std::invalid_argument& e)
    {
      throw InputError(std::string("--restart: ") + e.what());
    }
  }
  particles = dem::ParticleStore{};
  members = dem::ParticleStore{};
  clumps = dem::BodyStore{};
  solver.setup();

  const double dt = sp.time_step;
  const long long n_steps = std::llround(c.end_time / dt);
  const long long ts_every = c.output.time_series_interval > 0 ? steps_for(c.output.time_series_interval, dt) : 100;
  const long long snap_every = steps_for(c.output.snapshot_interval, dt);
  const long long ckpt_every = steps_for(c.output.checkpoint_interval, dt);

  std::unique_ptr<RigMonitor> rig;
  if (c.rig.enabled)
    rig = std::make_unique<RigMonitor>(solver, c, initial_mass, n_tubers);
  if (talk)
  {
    std::cout << "tuberflow run " << opt.case_file << " on " << n_ranks << " rank(s): dt = " << dt
              << " s, " << n_steps << " steps to t = " << c.end_time << " s, output in " << dir
              << "\n";
    for (std::size_t m = 0; m < c.materials.size(); ++m)
      for (std::size_t q = m; q < c.materials.size(); ++q)
      {
        const auto& pp = solver.materials()(static_cast<int>(m), static_cast<int>(q));
        if (c.pairs_meet[m * c.materials.size() + q] && c.solver.normal_model == dem::NormalModel::hertz)
          std::cout << "  " << c.materials[m].name << "-" << c.materials[q].name << ": e = " << pp.restitution
                    << ", beta = " << pp.beta << " ("
                    << (c.restitution_mapping == dem::RestitutionMapping::exact ? "exact" : "edem")
                    << " map; Hertz rebound e = "
                    << fmt(dem::hertz_restitution_from_beta(pp.beta, c.solver.contact.limit_normal_force), 5)
                    << ")\n";
      }
  }

  // Bonds form once, at the step nearest to Bonds/formation time (a restart past it has them).
  const long long bond_step = c.bonds.enabled ? std::llround(c.bonds.formation_time / dt) : -1;
  auto form_bonds_now = [&] {
    if (solver.step_count() != bond_step)
      return;
    const std::vector<std::int64_t> formed = solver.form_bonds();
    if (talk)
    {
      std::cout << "  bonds formed at t = " << solver.time() << " s:";
      for (std::size_t k = 0; k < formed.size(); ++k)
        std::cout << " " << solver.parameters().bonds.classes[k].name << " " << formed[k];
      std::cout << std::endl;
    }
  };
  if (talk && c.bonds.enabled)
    for (const auto& b : solver.parameters().bonds.classes)
      std::cout << "  bonds " << b.name << ": S_n = " << b.normal_stiffness << " N/m^3, S_t = " << b.shear_stiffness
                << " N/m^3, sigma_c = " << b.normal_strength << " Pa, tau_c = " << b.shear_strength
                << " Pa, R_B = " << b.radius_multiplier << " min(R_a, R_b)\n";
  if (talk && c.bonds.enabled && bond_step > n_steps)
    std::cout << "warning: Bonds/formation time = " << c.bonds.formation_time << " s is after Simulation/end time = "
              << c.end_time << " s: no bonds will form" << std::endl;
  if (opt.restart.empty())
    form_bonds_now();

  CsvSeries csv(dir + "/timeseries.csv", rank == 0);
  std::vector<std::string> bond_classes;
  for (const auto& b : solver.parameters().bonds.classes)
    bond_classes.push_back(b.name);
  csv.header(solver.walls(), bond_classes);
  dem::XdmfIndex xdmf(dir + "/particles.xdmf");
  int snap_index = 0;
  auto snapshot = [&](long long n_particles) {
    char name[64];
    std::snprintf(name, sizeof name, "snapshots/particles_%06d.h5", snap_index++);
    dem::write_snapshot(solver, dir + "/" + name);
    if (rank == 0)
    {
      xdmf.add(solver.time(), name, static_cast<long>(n_particles));
      xdmf.write();
    }
  };

  dem::SolverStats st = solver.stats();
  csv.row(solver, st);
  if (snap_every > 0)
    snapshot(st.particles);

  const long long first_step = solver.step_count();
  const long long timed_from = first_step + c.warmup_steps;
  double t_timed_start = MPI_Wtime();
  long long particles_at_timing = st.particles;
  auto last_progress = std::chrono::steady_clock::now();
  bool belt_empty = false;
  while (solver.step_count() < n_steps && !belt_empty)
  {
    if (solver.step_count() == timed_from)
    {
      MPI_Barrier(comm);
      t_timed_start = MPI_Wtime();
      particles_at_timing = st.particles;
    }
    solver.step();
    form_bonds_now();
    if (rig)
      belt_empty = rig->update(solver);
    const long long s = solver.step_count();
    const bool ts = s % ts_every == 0 || s == n_steps || belt_empty;
    if (ts)
    {
      st = solver.stats();
      csv.row(solver, st);
      const auto now = std::chrono::steady_clock::now();
      if (talk && std::chrono::duration<double>(now - last_progress).count() >= c.output.progress_interval)
      {
        last_progress = now;
        const double elapsed = std::chrono::duration<double>(now - wall_start).count();
        const double frac = double(s - first_step) / double(std::max(1LL, n_steps - first_step));
        std::cout << "  step " << s << "/" << n_steps << " (" << fmt(100 * frac, 3) << " %)  t = "
                  << fmt(solver.time(), 4) << " s  particles " << st.particles << "  contacts "
                  << st.contacts << "  KE " << fmt(st.kinetic_translational + st.kinetic_rotational) << " J"
                  << (rig ? "  retained " + std::to_string(rig->retained()) + "/" + std::to_string(rig->tubers()) +
                                "  fallen " + std::to_string(solver.dropped()) + "  spins " + std::to_string(rig->spins())
                          : std::string())
                  << "  elapsed " << fmt(elapsed, 3) << " s  ETA "
                  << fmt(frac > 0 ? elapsed * (1 - frac) / frac : 0.0, 3) << " s (at most)" << std::endl;
      }
    }
    if (snap_every > 0 && s % snap_every == 0)
    {
      if (!ts)
        st = solver.stats();
      snapshot(st.particles);
    }
    if (ckpt_every > 0 && s % ckpt_every == 0 && s != n_steps)
      dem::write_checkpoint(solver, dir + "/checkpoint_" + std::to_string(s) + ".h5");
  }
  MPI_Barrier(comm);
  const double timed = MPI_Wtime() - t_timed_start;
  const long long timed_steps = solver.step_count() - std::max(timed_from, first_step);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  st = solver.stats();
  if (c.output.final_checkpoint)
    dem::write_checkpoint(solver, dir + "/checkpoint.h5");
  csv.commit();

  const double pps = timed > 0 && timed_steps > 0 ? double(particles_at_timing) * double(timed_steps) / timed : 0.0;

  RunResult result;
  result.case_name = c.name;
  result.output_dir = dir;
  result.wall_time = wall;
  result.steps = solver.step_count();
  JsonObject rig_json, spin_json;
  std::vector<dem::BodyEvent> spins;
  if (rig)
  {
    rig->settled(solver);
    const auto retained = dem::gather_events(rig->retention().local_events(), comm);
    spins = dem::gather_events(rig->spin().local_events(), comm);
    double m_ret = 0;
    for (const auto& e : retained)
      m_ret += e.value;
    std::vector<double> w;
    for (const auto& e : spins)
      w.push_back(e.value);
    result.rig = true;
    result.rig_spec = c.rig;
    result.belt_empty = belt_empty;
    result.relative_throughput = 100.0 * m_ret / rig->initial_mass(); // Eq. 2
    result.relative_throughput_count = 100.0 * double(retained.size()) / double(rig->tubers());
    result.omega_samples = static_cast<long long>(w.size());
    result.omega_values = w;
    result.retained_tubers = static_cast<long long>(retained.size());
    result.omega_mean = mean_of(w);
    result.omega_std = std_of(w);
    // Histogram with 2 rad/s bins on whole multiples of the width.
    const double width = 2.0;
    std::vector<double> edges, counts;
    if (!w.empty())
    {
      const double lo = width * std::floor(*std::min_element(w.begin(), w.end()) / width);
      const double hi = width * (std::floor(*std::max_element(w.begin(), w.end()) / width) + 1);
      for (double e = lo; e <= hi + 1e-9; e += width)
        edges.push_back(e);
      counts.assign(edges.size() - 1, 0.0);
      for (double x : w)
        counts[std::min(counts.size() - 1, static_cast<std::size_t>((x - lo) / width))] += 1;
    }
    spin_json.add("mean", result.omega_mean)
        .add("std", result.omega_std)
        .add("count", result.omega_samples)
        .add("axis", std::vector<double>{0, 1, 0})
        .add("samples", w)
        .add("histogram", JsonObject().add("bin_edges", edges).add("counts", counts));
    rig_json.add("belt_speed_m_per_min", 60.0 * c.rig.belt_speed)
        .add("head_angle_deg", c.rig.head_angle_deg)
        .add("base_height_mm", 1000.0 * c.rig.base_height)
        .add("potato_set", c.rig.potato_set)
        .add("tuber_shape", c.rig.shape == Paper1RigSpec::Shape::clump ? "clump" : "sphere")
        .add("tubers", rig->tubers())
        .add("initial_mass_kg", rig->initial_mass())
        .add("retained_tubers", static_cast<long long>(retained.size()))
        .add("retained_mass_kg", m_ret)
        .add("fallen_tubers", static_cast<long long>(solver.dropped()))
        .add("belt_empty", belt_empty);
    if (rank == 0)
    {
      std::ofstream out(dir + "/omega_samples.csv.part");
      out << "body_id,time_s,omega_rad_per_s\n" << std::setprecision(10);
      for (const auto& e : spins)
        out << e.body << "," << e.time << "," << e.value << "\n";
      out.close();
      dem::commit_file(dir + "/omega_samples.csv");
    }
    if (talk && !belt_empty)
      std::cout << "warning: Simulation/end time = " << c.end_time << " s reached with "
                << rig->tubers() - static_cast<long long>(retained.size()) - solver.dropped()
                << " tuber(s) still on the rig (summary.json: rig.belt_empty = false)" << std::endl;
  }
  if (rank == 0)
  {
    JsonObject walls_json;
    for (const auto& w : solver.walls())
      walls_json.add(w.name(), JsonObject()
                                   .add("force_N", std::vector<double>{w.total_force.x, w.total_force.y, w.total_force.z})
                                   .add("torque_Nm", std::vector<double>{w.total_torque.x, w.total_torque.y, w.total_torque.z}));
    JsonObject j;
    j.add("case", c.name)
        .add("ranks", n_ranks)
        .add("time_step_s", dt)
        .add("steps", solver.step_count())
        .add("end_time_s", solver.time())
        .add("particles", static_cast<long long>(st.particles))
        .add("particles_removed", static_cast<long long>(solver.dropped()))
        .add("contacts", static_cast<long long>(st.contacts))
        .add("wall_contacts", static_cast<long long>(st.wall_contacts))
        .add("contacts_per_particle", st.particles > 0 ? 2.0 * double(st.contacts) / double(st.particles) : 0.0)
        .add("kinetic_energy_J", st.kinetic_translational + st.kinetic_rotational)
        .add("max_overlap_ratio", st.max_overlap_ratio)
        .add("neighbour_rebuilds", static_cast<long long>(solver.rebuilds()))
        .add("rebalances", static_cast<long long>(solver.rebalances()))
        .add("wall_time_s", wall)
        .add("timed_steps", timed_steps)
        .add("timed_loop_s", timed)
        .add("particle_steps_per_s", pps)
        .add("walls", walls_json);
    if (c.bonds.enabled)
    {
      JsonObject bonds_json;
      const dem::BondCounts& b = st.bonds;
      for (std::size_t k = 0; k < b.names.size(); ++k)
        bonds_json.add(b.names[k], JsonObject()
                                       .add("formed", static_cast<long long>(b.formed[k]))
                                       .add("intact", static_cast<long long>(b.intact[k]))
                                       .add("broken", static_cast<long long>(b.broken[k])));
      j.add("bond_formation_time_s", static_cast<double>(bond_step) * dt).add("bonds", bonds_json);
    }
    if (rig)
      j.add("rig", rig_json)
          .add("relative_throughput", result.relative_throughput)
          .add("relative_throughput_count", result.relative_throughput_count)
          .add("omega_after_impact", spin_json);
    {
      std::ofstream out(dir + "/summary.json.part");
      out << j.str() << "\n";
    }
    dem::commit_file(dir + "/summary.json");
    if (talk && rig)
      std::cout << "rig: T_rel = " << fmt(result.relative_throughput, 4) << " % by mass ("
                << fmt(result.relative_throughput_count, 4) << " % by count), omega after impact "
                << fmt(result.omega_mean, 3) << " +- " << fmt(result.omega_std, 3) << " rad/s ("
                << result.omega_samples << " tubers)" << std::endl;
    if (talk)
      std::cout << "done: " << solver.step_count() << " steps, " << st.particles << " particles, "
              << fmt(wall, 4) << " s wall, " << fmt(pps, 4) << " particle-steps/s -> " << dir
              << "/summary.json" << std::endl;
  }
  if (!opt.keep_output)
  {
    MPI_Barrier(comm);
    if (rank == 0)
      std::filesystem::remove_all(dir);
  }
  return result;
}
} // namespace tuberflow::apps
