// `tuberflow separator CASE.prm [--output DIR] [--set section/key=value ...]`: the Paper 2
// soil-crushing and separating device (apps/paper2_separator.h) fed with a potato-soil agglomerate
// (a dem checkpoint, e.g. from `tuberflow agglomerate`), run until every potato is in the
// collection device (plus a settle time) or the end time.
//
// Sensors (paper Sec. 2.3.3, Figure 9), every soil sphere of the agglomerate is in exactly one of:
//   removed    its centre fell below the upper strand's bars (Paper2 separator/removal depth)
//              upstream of the collection device, or is behind the tail end of the chain: it
//              fell through the chain, or off its tail (thrown back by a blade at the inlet);
//   collected  its centre is inside the collection device (impurity among the potatoes);
//   on device  still in the simulation box, neither of the above (on the bars, the blades, ...);
//   lost       left the box elsewhere without being removed or collected (flung away);
// so removed + collected + on device + lost = all soil.
//   debris removal rate [%] = 100 removed / all soil.
//   bond breakage per class [%] = 100 (intact at the start - intact at the end) / intact at the start:
//   the paper's "unbroken bonds recorded when the simulation was finished"; the bonds that no longer
//   exist are those broken on the device (stress or separation) and those carried out of the box by
//   removed soil (reported separately: intact + broken + lost with particles = at the start).
#include "case_setup.h"
#include "cli.h"
#include "commands.h"
#include "case_args.h"
#include "json_writer.h"
#include "util/text.h"

#include "dem/output.h"
#include "dem/solver.h"

#include <algorithm>
#include <chrono>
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
const char* separator_usage =
    "usage: tuberflow separator CASE.prm [--output DIR] [--set section/key=value ...]\n"
    "Runs the Paper 2 soil-crushing and separating device (subsection `Paper2 separator`) on the\n"
    "agglomerate of its `agglomerate file`. Writes DIR/summary.json (debris removal rate, bond\n"
    "breakage per class, counts, the setting), DIR/separator_timeseries.csv (Figure 9: soil on the\n"
    "device, removed, collected, bonds intact per class vs time), DIR/checkpoint.h5 and, with\n"
    "Output/snapshot interval > 0, DIR/particles.xdmf. DIR defaults to output/<case name>.\n"
    "Plot: /usr/bin/python3 inputs/paper2/plot_separator.py DIR\n";

using Options = CaseArgs;

Options parse_args(const Args& args) { return parse_case_args(args, separator_usage); }

std::string fmt(double v, int prec = 4) { return util::significant(v, prec); }

/// Where the soil and the potatoes are (global counts, see the file comment).
struct Census
{
  long long soil_on_device = 0, soil_removed = 0, soil_collected = 0, soil_lost = 0;
  long long potatoes_on_device = 0, potatoes_collected = 0, potatoes_lost = 0;
};

/// The removal record: every soil sphere seen below the chain upstream of the collector, once.
/// The list of removed ids is the same on every rank (gathered at every check), so a sphere seen
/// by two ranks (migration between checks) still counts once.
class SoilTracker
{
public:
  SoilTracker(const SeparatorLayout& g, int soil_material) : g_(g), soil_(soil_material) {}

  /// Collective: records the owned soil spheres that have just fallen through.
  void check(const dem::DemSolver& s)
  {
    const dem::ParticleStore& p = s.particles();
    std::vector<long long> fresh;
    for (std::size_t i = 0; i < p.n_owned; ++i)
      if (p.clump[i] == 0 && p.material[i] == soil_ && g_.removed(p.x[i]) &&
          !std::binary_search(removed_.begin(), removed_.end(), p.gid[i]))
        fresh.push_back(p.gid[i]);
    int n_ranks = 1;
    MPI_Comm_size(s.comm(), &n_ranks);
    const int n_local = static_cast<int>(fresh.size());
    std::vector<int> counts(n_ranks), offsets(n_ranks, 0);
    MPI_Allgather(&n_local, 1, MPI_INT, counts.data(), 1, MPI_INT, s.comm());
    for (int r = 1; r < n_ranks; ++r)
      offsets[r] = offsets[r - 1] + counts[r - 1];
    const int total = offsets[n_ranks - 1] + counts[n_ranks - 1];
    if (total == 0)
      return;
    std::vector<long long> all(total);
    MPI_Allgatherv(fresh.data(), n_local, MPI_LONG_LONG, all.data(), counts.data(), offsets.data(), MPI_LONG_LONG,
                   s.comm());
    removed_.insert(removed_.end(), all.begin(), all.end());
    std::sort(removed_.begin(), removed_.end());
    removed_.erase(std::unique(removed_.begin(), removed_.end()), removed_.end());
  }

  /// Collective.
  Census census(const dem::DemSolver& s, long long soil_total, long long potato_total) const
  {
    const dem::ParticleStore& p = s.particles();
    long long local[4] = {0, 0, 0, 0}, global[4];
    for (std::size_t i = 0; i < p.n_owned; ++i)
      if (p.clump[i] == 0 && p.material[i] == soil_ &&
          !std::binary_search(removed_.begin(), removed_.end(), p.gid[i]))
        ++local[g_.collected(p.x[i]) ? 1 : 0];
    const dem::BodyStore& b = s.bodies();
    for (std::size_t k = 0; k < b.size(); ++k)
      ++local[g_.collected(b.X[k]) ? 3 : 2];
    MPI_Allreduce(local, global, 4, MPI_LONG_LONG, MPI_SUM, s.comm());
    Census c;
    c.soil_on_device = global[0];
    c.soil_collected = global[1];
    c.soil_removed = static_cast<long long>(removed_.size());
    c.soil_lost = soil_total - c.soil_removed - c.soil_collected - c.soil_on_device;
    c.potatoes_on_device = global[2];
    c.potatoes_collected = global[3];
    c.potatoes_lost = potato_total - c.potatoes_on_device - c.potatoes_collected;
    return c;
  }

private:
  SeparatorLayout g_;
  int soil_;
  std::vector<long long> removed_; ///< sorted, unique, identical on every rank
};

long long steps_for(double interval, double dt) { return std::max(1LL, std::llround(interval / dt)); }

const char* rack_name(RackType t)
{
  switch (t)
  {
    case RackType::triangular: return "triangular";
    case RackType::rectangular: return "rectangular";
    case RackType::oblique: return "oblique";
  }
  return "?";
}

double percent(long long part, long long whole) { return whole > 0 ? 100.0 * double(part) / double(whole) : 0.0; }
} // namespace

int separator_command(const Args& args, MPI_Comm comm)
{
  int rank = 0, n_ranks = 1;
  MPI_Comm_rank(comm, &rank);
  MPI_Comm_size(comm, &n_ranks);
  const Options opt = parse_args(args);
  const bool talk = rank == 0;

  // 1. Everything that can fail on bad input happens before any output exists.
  const CaseSetup c = read_case(opt.case_file, opt.overrides);
  const Paper2SeparatorSpec& sep = c.separator;
  if (!sep.enabled)
    throw InputError("Paper2 separator/enable = false: `tuberflow separator` needs the separator section "
                     "(see inputs/paper2/separator.prm)");
  if (!(c.solver.time_step > 0))
    throw InputError("Simulation/time step = 0: the separator continues the agglomerate's state and needs "
                     "an explicit time step (inputs/paper2/materials.prm)");
  if (!c.bonds.enabled)
    throw InputError("Bonds/enable = false: the agglomerate's bonds need the Bonds section "
                     "(include inputs/paper2/materials.prm)");
  const SeparatorLayout g = separator_layout(sep);
  dem::SolverParameters sp = c.solver;
  const double dt = sp.time_step;
  std::vector<dem::Wall> walls = make_walls(c);
  const int first_blade = static_cast<int>(c.walls.size()) + SeparatorWalls::blade_wall0;
  dem::DemSolver solver(comm, sp, c.domain, make_material_table(c), std::move(walls));
  dem::ImportOptions import;
  import.shift = g.agglomerate_shift;
  if (sep.feed_at_chain_speed)
    import.velocity = {sep.chain_speed, 0, 0};
  try
  {
    dem::read_checkpoint(solver, sep.agglomerate_file, import);
  }
  catch (const std::invalid_argument& e)
  {
    throw InputError("Paper2 separator/agglomerate file: " + std::string(e.what()));
  }
  solver.setup();
  const int soil_mat = material_index(c, sep.soil_material);
  SoilTracker tracker(g, soil_mat);
  long long totals_local[2] = {0, static_cast<long long>(solver.bodies().size())}, totals[2];
  for (std::size_t i = 0; i < solver.particles().n_owned; ++i)
    totals_local[0] += solver.particles().clump[i] == 0 && solver.particles().material[i] == soil_mat;
  MPI_Allreduce(totals_local, totals, 2, MPI_LONG_LONG, MPI_SUM, comm);
  const long long soil_total = totals[0], potato_total = totals[1];
  if (soil_total == 0)
    throw InputError("Paper2 separator/agglomerate file = '" + sep.agglomerate_file + "' holds no spheres of "
                     "Paper2 separator/soil material = '" + sep.soil_material + "'");
  const dem::BondCounts b0 = solver.bond_counts();

  const std::string dir = prepare_output_dir(opt.output_dir, c.name, c.output.snapshot_interval > 0, comm);

  const long long n_steps = std::llround(c.end_time / dt);
  const long long check_every = steps_for(sep.check_interval, dt);
  const long long ts_every = steps_for(sep.time_series_interval, dt);
  const long long snap_every = c.output.snapshot_interval > 0 ? steps_for(c.output.snapshot_interval, dt) : 0;
  if (talk)
  {
    std::cout << "tuberflow separator " << opt.case_file << " on " << n_ranks << " rank(s): tilt "
              << sep.tilt_angle_deg << " deg, blade speed " << sep.blade_speed << " m/s, chain speed "
              << sep.chain_speed << " m/s, " << rack_name(sep.rack_type) << " rack; " << g.n_blades
              << " blades; dt = " << dt << " s, at most " << n_steps << " steps to t = " << c.end_time
              << " s; output in " << dir << "\n  agglomerate " << sep.agglomerate_file << ": " << soil_total
              << " soil spheres, " << potato_total << " potatoes, bonds";
    for (std::size_t k = 0; k < b0.names.size(); ++k)
      std::cout << " " << b0.names[k] << " " << b0.intact[k];
    std::cout << " intact" << std::endl;
  }

  std::ofstream csv;
  if (rank == 0)
  {
    csv.open(dir + "/separator_timeseries.csv.part");
    csv << "time_s,soil_on_device,soil_removed,soil_collected,soil_lost,potatoes_on_device,potatoes_collected";
    for (const auto& n : b0.names)
      csv << ",bonds_" << n << "_intact,bonds_" << n << "_broken";
    csv << ",kinetic_energy_J\n";
  }
  auto row = [&](const Census& k) {
    const dem::SolverStats st = solver.stats(); // collective
    if (rank != 0)
      return;
    csv << std::setprecision(8) << solver.time() << "," << k.soil_on_device << "," << k.soil_removed << ","
        << k.soil_collected << "," << k.soil_lost << "," << k.potatoes_on_device << "," << k.potatoes_collected;
    for (std::size_t q = 0; q < st.bonds.intact.size(); ++q)
      csv << "," << st.bonds.intact[q] << "," << st.bonds.broken[q] - b0.broken[q];
    csv << "," << st.kinetic_translational + st.kinetic_rotational << "\n";
  };
  dem::XdmfIndex xdmf(dir + "/particles.xdmf");
  int snap_index = 0;
  auto snapshot = [&] {
    char name[64];
    std::snprintf(name, sizeof name, "snapshots/particles_%06d.h5", snap_index++);
    dem::write_snapshot(solver, dir + "/" + name);
    long long n_local = static_cast<long long>(solver.particles().n_owned), n = 0;
    MPI_Allreduce(&n_local, &n, 1, MPI_LONG_LONG, MPI_SUM, comm);
    if (rank == 0)
    {
      xdmf.add(solver.time(), name, static_cast<long>(n));
      xdmf.write();
    }
  };

  const auto wall_start = std::chrono::steady_clock::now();
  auto last_progress = wall_start;
  Census census = tracker.census(solver, soil_total, potato_total);
  row(census);
  if (snap_every > 0)
    snapshot();
  double all_collected_time = -1; ///< when the last potato reached the collector (or left) [s]
  bool finished = false;
  while (solver.step_count() < n_steps && !finished)
  {
    solver.step();
    const long long s = solver.step_count();
    if (s % check_every == 0 || s == n_steps)
    {
      tracker.check(solver);
      census = tracker.census(solver, soil_total, potato_total);
      if (all_collected_time < 0 && census.potatoes_on_device == 0)
        all_collected_time = solver.time();
      finished = all_collected_time >= 0 && solver.time() >= all_collected_time + sep.settle_time - 0.5 * dt;
    }
    if (s % ts_every == 0 || finished || s == n_steps)
    {
      row(census);
      const auto now = std::chrono::steady_clock::now();
      if (talk && std::chrono::duration<double>(now - last_progress).count() >= c.output.progress_interval)
      {
        last_progress = now;
        const double elapsed = std::chrono::duration<double>(now - wall_start).count();
        std::cout << "  t = " << fmt(solver.time()) << " s (step " << s << "/" << n_steps << ")  soil on device "
                  << census.soil_on_device << ", removed " << census.soil_removed << ", collected "
                  << census.soil_collected << ", lost " << census.soil_lost << "; potatoes collected "
                  << census.potatoes_collected << "/" << potato_total << "  elapsed " << fmt(elapsed, 3) << " s"
                  << std::endl;
      }
    }
    if (snap_every > 0 && s % snap_every == 0)
      snapshot();
  }
  tracker.check(solver);
  census = tracker.census(solver, soil_total, potato_total);
  const dem::BondCounts b1 = solver.bond_counts();
  MPI_Barrier(comm);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  if (c.output.final_checkpoint)
    dem::write_checkpoint(solver, dir + "/checkpoint.h5");

  if (rank == 0)
  {
    csv.close();
    dem::commit_file(dir + "/separator_timeseries.csv");
    const bool all_collected = census.potatoes_collected == potato_total;
    JsonObject bonds;
    double breakage[2] = {0, 0}; // soil_soil, potato_soil (BondSpec class indices)
    for (std::size_t q = 0; q < b0.names.size(); ++q)
    {
      const long long start = b0.intact[q], intact = b1.intact[q], broken = b1.broken[q] - b0.broken[q];
      const double pct = percent(start - intact, start);
      if (q < 2)
        breakage[q] = pct;
      bonds.add(b0.names[q], JsonObject()
                                 .add("intact_at_start", start)
                                 .add("intact_at_end", intact)
                                 .add("broken_on_device", broken)
                                 .add("lost_with_particles", start - intact - broken)
                                 .add("breakage_percent", pct));
    }
    JsonObject setting, soil, potatoes, device;
    setting.add("tilt_angle_deg", sep.tilt_angle_deg)
        .add("blade_speed_m_s", sep.blade_speed)
        .add("chain_speed_m_s", sep.chain_speed)
        .add("rack_type", rack_name(sep.rack_type));
    soil.add("total", soil_total)
        .add("removed", census.soil_removed)
        .add("collected", census.soil_collected)
        .add("on_device", census.soil_on_device)
        .add("lost", census.soil_lost);
    potatoes.add("total", potato_total)
        .add("collected", census.potatoes_collected)
        .add("on_device", census.potatoes_on_device)
        .add("lost", census.potatoes_lost)
        .add("all_collected", all_collected)
        .add("all_collected_time_s", all_collected_time);
    device.add("blades", g.n_blades)
        .add("first_blade_wall", first_blade)
        .add("chain_length_m", sep.chain_length)
        .add("overburden_length_m", sep.overburden_length)
        .add("agglomerate_file", sep.agglomerate_file);
    JsonObject j;
    j.add("case", c.name)
        .add("ranks", n_ranks)
        .add("time_step_s", dt)
        .add("steps", static_cast<long long>(solver.step_count()))
        .add("end_time_s", solver.time())
        .add("wall_time_s", wall)
        .add("setting", setting)
        .add("debris_removal_rate", percent(census.soil_removed, soil_total))
        .add("bond_breakage_potato_soil", breakage[BondSpec::potato_soil])
        .add("bond_breakage_soil_soil", breakage[BondSpec::soil_soil])
        .add("soil", soil)
        .add("potatoes", potatoes)
        .add("bonds", bonds)
        .add("device", device)
        .add("definitions",
             JsonObject()
                 .add("debris_removal_rate", "100 x soil spheres fallen through the chain (centre below the bars, "
                                             "upstream of the collection device) or off its tail / all soil "
                                             "spheres [%]")
                 .add("bond_breakage", "100 x (bonds intact at the start - intact at the end) / intact at the "
                                       "start, per class; includes bonds carried away by removed soil [%]"));
    {
      std::ofstream out(dir + "/summary.json.part");
      out << j.str() << "\n";
    }
    dem::commit_file(dir + "/summary.json");
    if (census.potatoes_on_device > 0)
      std::cout << "warning: Simulation/end time = " << c.end_time << " s reached with "
                << census.potatoes_on_device << " potato(es) still on the device (summary.json: "
                << "potatoes.all_collected = false)" << std::endl;
    if (census.potatoes_lost > 0)
      std::cout << "warning: " << census.potatoes_lost << " potato(es) left the simulation box without "
                << "reaching the collection device (slid back off the chain's tail?) (summary.json: "
                << "potatoes.lost)" << std::endl;
    std::cout << "separator: debris removal rate " << fmt(percent(census.soil_removed, soil_total)) << " %, bond "
              << "breakage potato-soil " << fmt(breakage[BondSpec::potato_soil]) << " %, soil-soil "
              << fmt(breakage[BondSpec::soil_soil]) << " %; soil removed " << census.soil_removed << ", collected "
              << census.soil_collected << ", on device " << census.soil_on_device << ", lost " << census.soil_lost
              << " of " << soil_total << "; " << solver.step_count() << " steps, " << fmt(wall, 4) << " s wall -> "
              << dir << "/summary.json" << std::endl;
  }
  return 0;
}
} // namespace tuberflow::apps
