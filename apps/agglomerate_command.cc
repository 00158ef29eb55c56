// `tuberflow agglomerate CASE.prm [--output DIR] [--set section/key=value ...]`: generates the
// potato-soil agglomerate of Paper 2 (Sec. 2.2.2, Figure 3) in four stages:
//
//   1 settle    soil and potatoes placed on a lattice in the trough settle under gravity
//               (settle time); the load plane is parked above the fill.
//   2 compress  the plane is put just above the bed and driven by the servo of dem/servo.h,
//               v = clip(g (F_target - F), -v_max, v_max), until |F - F_target| <= tol F_target
//               has held for `hold time` (or `max compression time` passed: warning).
//   3 bond      every pair within the formation distance (Bonds section) is bonded, once.
//   4 relax     the plane is withdrawn upwards at `release speed`; the bed relaxes for
//               `relax time`. Its final state is DIR/agglomerate.h5 (a dem checkpoint).
// With `bond moment = after release` stage 3 comes after stage 4 (bonds form in the relaxed,
// compacted bed), followed by `bonded relax time` of further relaxation.
//
// The plane's force is summed exactly (Wall::force_fixed), so its motion and the whole run are
// bitwise the same at any rank count. Outputs: agglomerate.h5, summary.json, timeseries.csv,
// stages.png (via plot_agglomerate.py and /usr/bin/python3 with matplotlib).
#include "case_setup.h"
#include "cli.h"
#include "commands.h"
#include "json_writer.h"
#include "case_args.h"
#include "paper2_agglomerate.h"
#include "util/process.h"
#include "util/text.h"

#include "dem/bonds.h"
#include "dem/material.h"
#include "dem/output.h"
#include "dem/servo.h"
#include "dem/solver.h"

#include <spawn.h>
#include <sys/wait.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>

extern char** environ;

namespace tuberflow::apps
{
namespace
{
const char* usage =
    "usage: tuberflow agglomerate CASE.prm [--output DIR] [--set section/key=value ...]\n"
    "                             [--python PATH] [--no-plot]\n"
    "Generates the Paper 2 potato-soil agglomerate (subsection `Paper2 agglomerate`): settle,\n"
    "servo-controlled compression under the load plane, bonding, release and relaxation.\n"
    "Writes DIR/agglomerate.h5 (dem checkpoint of the final state), DIR/summary.json,\n"
    "DIR/timeseries.csv and DIR/stages.png (needs matplotlib; default python /usr/bin/python3).\n"
    "DIR defaults to output/<case name>.\n";

/// Paper 2, Sec. 2.2.2: the generated model's counts.
constexpr long long paper_soil = 12732, paper_potatoes = 4, paper_potato_soil = 2854,
                    paper_soil_soil = 5771;
/// Bin width of the height histogram (bed height quantiles), relative to the soil radius [-].
constexpr double height_bin = 0.1;
/// The bed height reported: the height below which this fraction of the soil spheres' tops lie.
constexpr double bed_quantile = 0.99;

struct Options : CaseArgs
{
  std::string python = "/usr/bin/python3";
  bool plot = true;
};

Options parse_args(const Args& args)
{
  Options o;
  static_cast<CaseArgs&>(o) = parse_case_args(args, usage, [&](const std::string& a, const std::function<std::string()>& value) {
    if (a == "--python")
      o.python = value();
    else if (a == "--no-plot")
      o.plot = false;
    else
      return false;
    return true;
  });
  return o;
}

std::string fmt(double v, int prec = 4) { return util::significant(v, prec); }


const char* plot_script = R"PY(# Plots the stages of `tuberflow agglomerate` from DIR/timeseries.csv -> DIR/stages.png
import csv, json, os, sys
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
d = sys.argv[1]
rows = list(csv.DictReader(open(os.path.join(d, "timeseries.csv"))))
s = json.load(open(os.path.join(d, "summary.json")))
t = [float(r["time_s"]) for r in rows]
col = lambda k: [float(r[k]) for r in rows]
fig, ax = plt.subplots(3, 1, figsize=(8, 9), sharex=True)
ax[0].plot(t, [f / 1e3 for f in col("plane_force_N")], label="load plane", lw=0.6)
ax[0].plot(t, [f / 1e3 for f in col("plane_force_filtered_N")], label="load plane, filtered (servo input)")
ax[0].plot(t, [f / 1e3 for f in col("trough_reaction_N")], label="trough reaction (floor + walls)", lw=0.8)
ax[0].axhline(s["load"]["target_N"] / 1e3, color="k", ls="--", lw=0.8, label="target")
ax[0].set_ylabel("force [kN]"); ax[0].legend(loc="upper left", fontsize=8)
ax[1].plot(t, [1e3 * z for z in col("plane_z_m")], color="C2")
ax[1].set_ylabel("plane height [mm]")
ax[2].plot(t, col("bonds_soil_soil_intact"), label="soil-soil intact")
ax[2].plot(t, col("bonds_potato_soil_intact"), label="potato-soil intact")
ax[2].axhline(s["paper"]["soil_soil_bonds"], color="C0", ls=":", lw=0.8, label="paper soil-soil")
ax[2].axhline(s["paper"]["potato_soil_bonds"], color="C1", ls=":", lw=0.8, label="paper potato-soil")
ax[2].set_ylabel("bonds"); ax[2].set_xlabel("time [s]"); ax[2].legend(loc="upper left", fontsize=8)
st = s["stages"]
for a in ax:
    for k in ("compress_start_s", "compress_end_s", "release_end_s", "bond_time_s"):
        a.axvline(st[k], color="gray", lw=0.6)
ax[0].set_title("%s: settle | compress + hold | release + relax; bonds %s (lines: stage ends, bonding)"
                % (s["case"], st["bond_moment"]), fontsize=9)
fig.tight_layout()
fig.savefig(os.path.join(d, "stages.png.part.png"), dpi=110)
os.replace(os.path.join(d, "stages.png.part.png"), os.path.join(d, "stages.png"))
)PY";

/// Collective: the height below which `q` of the spheres of material `mat` have their tops
/// (histogram of x.z + R with bins of height_bin R; exact counts, rank-independent) [m].
double height_quantile(const dem::DemSolver& s, int mat, double R, double top, double q)
{
  const double h = height_bin * R;
  const std::size_t n_bins = static_cast<std::size_t>(std::ceil(std::max(top, h) / h)) + 1;
  std::vector<std::int64_t> local(n_bins, 0), global(n_bins, 0);
  const dem::ParticleStore& p = s.particles();
  for (std::size_t i = 0; i < p.n_owned; ++i)
    if (p.material[i] == mat)
      ++local[std::min(n_bins - 1, static_cast<std::size_t>(std::max(0.0, (p.x[i].z + p.radius[i]) / h)))];
  MPI_Allreduce(local.data(), global.data(), static_cast<int>(n_bins), MPI_INT64_T, MPI_SUM, s.comm());
  std::int64_t total = 0;
  for (auto c : global)
    total += c;
  std::int64_t below = 0;
  for (std::size_t b = 0; b < n_bins; ++b)
  {
    below += global[b];
    if (double(below) >= q * double(total))
      return double(b + 1) * h;
  }
  return double(n_bins) * h;
}

/// Collective: the highest sphere top, max(x.z + R), over all particles [m].
double highest_top(const dem::DemSolver& s)
{
  double local = -1e300, global = 0;
  const dem::ParticleStore& p = s.particles();
  for (std::size_t i = 0; i < p.n_owned; ++i)
    local = std::max(local, p.x[i].z + p.radius[i]);
  MPI_Allreduce(&local, &global, 1, MPI_DOUBLE, MPI_MAX, s.comm());
  return global;
}

enum class Stage
{
  settle,
  compress,
  release,
  relax
};
const char* stage_name(Stage s)
{
  return s == Stage::settle ? "settle" : s == Stage::compress ? "compress" : s == Stage::release ? "release" : "relax";
}

JsonObject bonds_json(const dem::BondCounts& b, const std::vector<std::int64_t>& after_bonding)
{
  JsonObject j;
  for (std::size_t k = 0; k < b.names.size(); ++k)
    j.add(b.names[k], JsonObject()
                          .add("formed", static_cast<long long>(b.formed[k]))
                          .add("intact_after_bonding", static_cast<long long>(after_bonding[k]))
                          .add("intact", static_cast<long long>(b.intact[k]))
                          .add("broken", static_cast<long long>(b.broken[k])));
  return j;
}
} // namespace

int agglomerate_command(const Args& args, MPI_Comm comm)
{
  int rank = 0, n_ranks = 1;
  MPI_Comm_rank(comm, &rank);
  MPI_Comm_size(comm, &n_ranks);
  const bool talk = rank == 0;
  const Options opt = parse_args(args);

  // 1. Everything that can fail on bad input happens before any output exists.
  const CaseSetup c = read_case(opt.case_file, opt.overrides);
  const Paper2AgglomerateSpec& a = c.agglomerate;
  if (!a.enabled)
    throw InputError("Paper2 agglomerate/enable = false in " + opt.case_file +
                     ": `tuberflow agglomerate` needs the Paper2 agglomerate section enabled");
  if (!c.bonds.enabled)
    throw InputError("Bonds/enable = false in " + opt.case_file + ": the agglomerate needs parallel bonds");
  if (std::find(c.bonds.soil_materials.begin(), c.bonds.soil_materials.end(), a.soil_material) ==
      c.bonds.soil_materials.end())
    throw InputError("Bonds/soil materials does not contain Paper2 agglomerate/soil material = '" +
                     a.soil_material + "'");
  if (a.potato_count > 0 && std::find(c.bonds.potato_materials.begin(), c.bonds.potato_materials.end(),
                                      a.potato_material) == c.bonds.potato_materials.end())
    throw InputError("Bonds/potato materials does not contain Paper2 agglomerate/potato material = '" +
                     a.potato_material + "'");
  const int soil_mat = material_index(c, a.soil_material);
  const int potato_mat = material_index(c, a.potato_material);
  AgglomerateFill fill = make_agglomerate_fill(a, soil_mat, c.materials[soil_mat].density, potato_mat,
                                               c.materials[potato_mat].density);
  dem::SolverParameters sp = c.solver;
  sp.time_step = std::min(choose_time_step(c, fill.soil), choose_time_step(c, fill.potato_spheres));
  const double dt = sp.time_step;
  // Stability estimates, for the record: Rayleigh time of a soil sphere and the bond bound.
  const double rayleigh = dem::rayleigh_time(a.soil_radius, c.materials[soil_mat]);
  const double soil_mass = fill.soil.size() ? fill.soil.mass[0] : 0.0;
  const double bond_dt =
      dem::bond_stable_time_step(c.solver.bonds.classes[BondSpec::soil_soil], a.soil_radius, soil_mass);
  std::vector<dem::Wall> walls = make_walls(c); // the case's own walls (normally none)
  const std::size_t first_trough = walls.size();
  for (auto& w : trough_walls(a, material_index(c, a.trough_material)))
    walls.push_back(std::move(w));
  const std::size_t plane = walls.size();
  const double park_z = a.trough_height + a.plane_clearance + a.soil_radius;
  walls.push_back(load_plane(a, material_index(c, a.plane_material), park_z));
  const std::size_t floor = first_trough; // trough_walls(): floor first, then the four sides
  dem::MaterialTable table = make_material_table(c);
  const double gravity = dem::norm(sp.gravity);
  double total_mass = 0;
  for (std::size_t i = 0; i < fill.soil.size(); ++i)
    total_mass += fill.soil.mass[i];
  for (double m : fill.potato_masses)
    total_mass += m;
  const double weight = total_mass * gravity;
  const long long n_soil = static_cast<long long>(fill.soil.size());
  const long long n_potatoes = static_cast<long long>(fill.potatoes.size());

  const std::string dir = prepare_output_dir(opt.output_dir, c.name, false, comm);

  const auto wall_start = std::chrono::steady_clock::now();
  dem::DemSolver solver(comm, sp, c.domain, std::move(table), std::move(walls));
  solver.add_particles(fill.soil);
  solver.add_clumps(fill.potatoes, fill.potato_spheres);
  fill.soil = dem::ParticleStore{};
  fill.potato_spheres = dem::ParticleStore{};
  solver.setup();

  auto steps_of = [&](double t) { return std::max(0LL, static_cast<long long>(std::llround(t / dt))); };
  const long long n_settle = steps_of(a.settle_time);
  const long long n_hold = std::max(1LL, steps_of(a.hold_time));
  const long long n_compress_max = std::max(1LL, steps_of(a.max_compression_time));
  const long long n_relax = steps_of(a.relax_time);
  const long long n_bonded_relax = steps_of(a.bonded_relax_time);
  const long long ts_every = std::max(1LL, steps_of(a.time_series_interval));
  const dem::ServoController servo({a.load_force, a.servo_gain, a.servo_max_speed});

  if (talk)
  {
    std::cout << "tuberflow agglomerate " << opt.case_file << " on " << n_ranks << " rank(s): " << n_soil
              << " soil spheres, " << n_potatoes << " potatoes (";
    for (std::size_t k = 0; k < fill.potato_masses.size(); ++k)
      std::cout << (k ? ", " : "") << fmt(fill.potato_masses[k], 3);
    std::cout << " kg), trough " << a.trough_length << " x " << a.trough_width << " m, load " << a.load_force
              << " N\n  dt = " << dt << " s (soil Rayleigh time " << fmt(rayleigh, 3)
              << " s, bond stability bound " << fmt(bond_dt, 3) << " s), output in " << dir << std::endl;
  }

  // --- time series -------------------------------------------------------------------------
  std::ofstream csv;
  if (rank == 0)
  {
    csv.open(dir + "/timeseries.csv.part");
    csv << "step,time_s,stage,plane_z_m,plane_velocity_m_per_s,plane_force_N,plane_force_filtered_N,floor_reaction_N,"
           "trough_reaction_N,kinetic_energy_J,max_overlap_ratio,contacts";
    for (const auto& b : solver.parameters().bonds.classes)
      csv << ",bonds_" << b.name << "_intact,bonds_" << b.name << "_broken";
    csv << "\n";
  }
  double plane_z = park_z, plane_v = 0; // v: velocity along -z (down, into the bed) [m/s]
  double F_plane = 0, F_filtered = 0, R_floor = 0, R_trough = 0;
  // First-order low-pass filter of the plane force (exponential moving average):
  // F_f <- F_f + (dt / max(tau, dt)) (F - F_f); the servo and the hold criterion use F_f.
  const double filter_weight = dt / std::max(a.force_filter_time, dt);
  auto measure = [&] {
    const std::vector<dem::Vec3> f = dem::exact_wall_forces(solver.walls(), comm);
    F_plane = f[plane].z; // the particles push the plane up
    F_filtered += filter_weight * (F_plane - F_filtered);
    R_floor = -f[floor].z;
    R_trough = 0;
    for (std::size_t w = first_trough; w < first_trough + 5; ++w)
      R_trough -= f[w].z;
  };
  auto last_progress = std::chrono::steady_clock::now();
  dem::SolverStats st;
  long long last_row = -1; // step of the last CSV row (a stage end may coincide with a regular row)
  auto row = [&](Stage stage, bool force_progress) {
    st = solver.stats();
    const double ke = st.kinetic_translational + st.kinetic_rotational;
    if (rank == 0 && solver.step_count() != last_row)
    {
      last_row = solver.step_count();
      csv << solver.step_count() << "," << std::setprecision(10) << solver.time() << "," << stage_name(stage) << ","
          << plane_z << "," << plane_v << "," << F_plane << "," << F_filtered << "," << R_floor << "," << R_trough << ","
          << std::setprecision(8) << ke << "," << st.max_overlap_ratio << "," << st.contacts;
      for (std::size_t k = 0; k < st.bonds.intact.size(); ++k)
        csv << "," << st.bonds.intact[k] << "," << st.bonds.broken[k];
      csv << "\n";
    }
    const auto now = std::chrono::steady_clock::now();
    if (talk && (force_progress || std::chrono::duration<double>(now - last_progress).count() >= c.output.progress_interval))
    {
      last_progress = now;
      std::cout << "  [" << stage_name(stage) << "] t = " << fmt(solver.time(), 4) << " s  plane z = "
                << fmt(1e3 * plane_z, 5) << " mm  F = " << fmt(F_plane, 5) << " N (filtered " << fmt(F_filtered, 5)
                << ")  KE = " << fmt(ke, 3)
                << " J  max overlap " << fmt(st.max_overlap_ratio, 3);
      for (std::size_t k = 0; k < st.bonds.intact.size(); ++k)
        std::cout << "  " << st.bonds.names[k] << " " << st.bonds.intact[k];
      std::cout << "  rebuilds " << solver.rebuilds() << "  elapsed " << fmt(std::chrono::duration<double>(now - wall_start).count(), 4) << " s"
                << std::endl;
    }
  };
  // One step with the plane driven: position for t + dt from the velocity chosen now, then the
  // DEM step (whose force evaluation sees the plane there), then the exact plane force.
  auto advance = [&](Stage stage) {
    plane_z -= dt * plane_v;
    drive_load_plane(solver.walls()[plane], plane_z, plane_v);
    solver.step();
    measure();
    if (solver.step_count() % ts_every == 0)
      row(stage, false);
  };

  measure();
  row(Stage::settle, true);
  // --- 1 settle ---
  for (long long k = 0; k < n_settle; ++k)
    advance(Stage::settle);
  const double settle_ke = st.kinetic_translational + st.kinetic_rotational;

  // --- 2 compress and hold ---
  const double compress_start = solver.time();
  const double settled_top = highest_top(solver);
  plane_z = settled_top + a.plane_clearance;
  drive_load_plane(solver.walls()[plane], plane_z, 0.0);
  if (talk)
    std::cout << "  settled: highest sphere top " << fmt(1e3 * settled_top, 5) << " mm; compressing" << std::endl;
  long long held = 0, compress_steps = 0;
  double sum_F = 0, sum_floor = 0, sum_trough = 0, sum_err2 = 0, max_err = 0;
  bool reached = false;
  while (compress_steps < n_compress_max)
  {
    plane_v = servo.speed(F_filtered);
    advance(Stage::compress);
    ++compress_steps;
    const double err = servo.relative_error(F_filtered);
    if (std::abs(err) <= a.load_tolerance)
    {
      if (held == 0)
        sum_F = sum_floor = sum_trough = sum_err2 = max_err = 0;
      ++held;
      sum_F += F_plane, sum_floor += R_floor, sum_trough += R_trough; // unfiltered means
      sum_err2 += err * err;
      max_err = std::max(max_err, std::abs(err));
      if (held >= n_hold)
      {
        reached = true;
        break;
      }
    }
    else
      held = 0;
  }
  const double compress_end = solver.time();
  const long long n_avg = std::max(1LL, held);
  const double hold_F = sum_F / double(n_avg), hold_floor = sum_floor / double(n_avg),
               hold_trough = sum_trough / double(n_avg);
  const double hold_rms_err = std::sqrt(sum_err2 / double(n_avg));
  const double compressed_height = plane_z;
  row(Stage::compress, true);
  const double compressed_overlap = st.max_overlap_ratio;
  const double compressed_ke = st.kinetic_translational + st.kinetic_rotational;
  const double compressed_q99 = height_quantile(solver, soil_mat, a.soil_radius, settled_top, bed_quantile);
  if (talk && !reached)
    std::cout << "warning: Paper2 agglomerate/max compression time = " << a.max_compression_time
              << " s reached without holding the load within " << a.load_tolerance * 100 << " % for "
              << a.hold_time << " s (F = " << F_plane << " N); bonding anyway (summary.json: load.reached = false)"
              << std::endl;

  // --- 3 bond (under load, or after the release of stage 4) and 4 release and relax ---
  double bond_time = 0;
  dem::BondCounts after_bonding;
  auto bond = [&] {
    bond_time = solver.time();
    const std::vector<std::int64_t> formed = solver.form_bonds();
    after_bonding = solver.bond_counts();
    if (talk)
    {
      std::cout << "  bonds formed at t = " << fmt(bond_time, 5) << " s:";
      for (std::size_t k = 0; k < formed.size(); ++k)
        std::cout << " " << after_bonding.names[k] << " " << formed[k];
      std::cout << "  (paper: potato_soil " << paper_potato_soil << ", soil_soil " << paper_soil_soil << ")"
                << std::endl;
    }
  };
  const bool under_load = a.bond_moment == Paper2AgglomerateSpec::BondMoment::under_load;
  if (under_load)
    bond();
  // Release: the plane withdraws at the release speed until it is clear of the bed (no force,
  // `plane clearance` above the highest sphere; at most `max compression time`), and on during the
  // relaxation.
  plane_v = -a.release_speed;
  const double release_start = solver.time();
  for (long long k = 0; k < n_compress_max; ++k)
  {
    advance(Stage::release);
    if (F_plane == 0.0 && plane_z > highest_top(solver) + a.plane_clearance)
      break;
  }
  const double release_end = solver.time();
  row(Stage::release, true);
  for (long long k = 0; k < n_relax; ++k)
    advance(Stage::relax);
  row(Stage::relax, true);
  if (!under_load)
  {
    bond();
    for (long long k = 0; k < n_bonded_relax; ++k)
      advance(Stage::relax);
    row(Stage::relax, true);
  }
  const double wall_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  const double final_top = highest_top(solver);
  const double final_q99 = height_quantile(solver, soil_mat, a.soil_radius, final_top, bed_quantile);
  const dem::SolverStats final_stats = st;
  dem::write_checkpoint(solver, dir + "/agglomerate.h5");

  if (rank == 0)
  {
    csv.close();
    dem::commit_file(dir + "/timeseries.csv");
    std::vector<std::int64_t> intact_after_bonding = after_bonding.intact;
    const dem::BondCounts& b = final_stats.bonds;
    auto count_of = [&](const std::string& name, const std::vector<std::int64_t>& v) -> long long {
      for (std::size_t k = 0; k < b.names.size(); ++k)
        if (b.names[k] == name)
          return static_cast<long long>(v[k]);
      return 0;
    };
    JsonObject j;
    j.add("case", c.name)
        .add("ranks", n_ranks)
        .add("time_step_s", dt)
        .add("soil_rayleigh_time_s", rayleigh)
        .add("bond_stable_time_step_s", bond_dt)
        .add("steps", static_cast<long long>(solver.step_count()))
        .add("end_time_s", solver.time())
        .add("soil_particles", n_soil)
        .add("potatoes", n_potatoes)
        .add("potato_masses_kg", fill.potato_masses)
        .add("particles_removed", static_cast<long long>(solver.dropped()))
        .add("total_mass_kg", total_mass)
        .add("stages", JsonObject()
                           .add("settle_end_s", compress_start)
                           .add("settle_kinetic_energy_J", settle_ke)
                           .add("compress_start_s", compress_start)
                           .add("compress_end_s", compress_end)
                           .add("release_start_s", release_start)
                           .add("release_end_s", release_end)
                           .add("bond_moment", under_load ? "under load" : "after release")
                           .add("bond_time_s", bond_time)
                           .add("relax_end_s", solver.time()))
        .add("load", JsonObject()
                         .add("target_N", a.load_force)
                         .add("reached", reached)
                         .add("tolerance", a.load_tolerance)
                         .add("hold_time_s", double(held) * dt)
                         .add("plane_force_at_bonding_N", F_plane)
                         .add("hold_mean_force_N", hold_F)
                         .add("hold_rms_relative_error", hold_rms_err)
                         .add("hold_max_relative_error", max_err)
                         .add("servo_gain_m_per_s_N", a.servo_gain)
                         .add("servo_max_speed_m_per_s", a.servo_max_speed))
        .add("equilibrium_during_hold",
             JsonObject()
                 .add("plane_force_N", hold_F)
                 .add("weight_N", weight)
                 .add("trough_reaction_N", hold_trough)
                 .add("floor_reaction_N", hold_floor)
                 .add("relative_residual", (hold_trough - hold_F - weight) / (hold_F + weight)))
        .add("bed", JsonObject()
                        .add("settled_top_m", settled_top)
                        .add("compressed_height_m", compressed_height)
                        .add("compressed_soil_height_q99_m", compressed_q99)
                        .add("relaxed_top_m", final_top)
                        .add("relaxed_soil_height_q99_m", final_q99))
        .add("max_overlap_ratio_compressed", compressed_overlap)
        .add("max_overlap_ratio", final_stats.max_overlap_ratio)
        .add("kinetic_energy_compressed_J", compressed_ke)
        .add("kinetic_energy_J", final_stats.kinetic_translational + final_stats.kinetic_rotational)
        .add("bonds", bonds_json(b, intact_after_bonding))
        .add("counts", JsonObject()
                           .add("soil_particles", n_soil)
                           .add("potatoes", n_potatoes)
                           .add("potato_soil_bonds_after_bonding", count_of("potato_soil", intact_after_bonding))
                           .add("soil_soil_bonds_after_bonding", count_of("soil_soil", intact_after_bonding))
                           .add("potato_soil_bonds_after_relax", count_of("potato_soil", b.intact))
                           .add("soil_soil_bonds_after_relax", count_of("soil_soil", b.intact)))
        .add("paper", JsonObject()
                          .add("soil_particles", paper_soil)
                          .add("potatoes", paper_potatoes)
                          .add("potato_soil_bonds", paper_potato_soil)
                          .add("soil_soil_bonds", paper_soil_soil))
        .add("contacts", static_cast<long long>(final_stats.contacts))
        .add("neighbour_rebuilds", static_cast<long long>(solver.rebuilds()))
        .add("rebalances", static_cast<long long>(solver.rebalances()))
        .add("wall_time_s", wall_time)
        .add("state_file", "agglomerate.h5");
    {
      std::ofstream out(dir + "/summary.json.part");
      out << j.str() << "\n";
    }
    dem::commit_file(dir + "/summary.json");
    if (opt.plot)
    {
      const std::string script = dir + "/plot_agglomerate.py";
      std::ofstream(script) << plot_script;
      const int status = util::run_process({opt.python, script, dir});
      if (status != 0)
        std::cout << "warning: plotting failed (" << opt.python << " " << script << " exited with " << status
                  << "); it needs matplotlib; stages.png not written" << std::endl;
    }
    std::cout << "done: " << n_soil << " soil, " << n_potatoes << " potatoes; bonds after bonding / after relax: "
              << "potato_soil " << count_of("potato_soil", intact_after_bonding) << " / "
              << count_of("potato_soil", b.intact) << ", soil_soil " << count_of("soil_soil", intact_after_bonding)
              << " / " << count_of("soil_soil", b.intact) << " (paper " << paper_soil << " / " << paper_potatoes
              << " / " << paper_potato_soil << " / " << paper_soil_soil << "); load "
              << (reached ? "reached" : "NOT reached") << ", " << fmt(wall_time, 4) << " s wall -> " << dir
              << "/summary.json" << std::endl;
  }
  return 0;
}
} // namespace tuberflow::apps
