#include "machines/paper2_separator/separator_machine.h"

#include "case/case_setup.h"
#include "case/standard_outputs.h"
#include "machines/paper2_separator/separator_geometry.h"
#include "util/text.h"

#include <fstream>
#include <iostream>

namespace tuberflow::apps
{
namespace
{
std::string fmt(double v, int digits = 4)
{
  return util::significant(v, digits);
}
} // namespace

void Paper2Separator::configure(CaseSetup& c)
{
  const std::string given = spec_.agglomerate_file;
  spec_.agglomerate_file = c.resolve(given);
  if (!std::ifstream(spec_.agglomerate_file).good())
    throw InputError("Paper2 separator/agglomerate file = '" + given +
                     "': file not found (looked for " + spec_.agglomerate_file + ")");
  if (!spec_.blade_surface_file.empty())
  {
    const std::string blade = spec_.blade_surface_file;
    spec_.blade_surface_file = c.resolve(blade);
    if (!std::ifstream(spec_.blade_surface_file).good())
      throw InputError("Paper2 separator/blade surface file = '" + blade +
                       "': file not found (looked for " + spec_.blade_surface_file + ")");
  }
  c.use_particle_material("Paper2 separator/soil material", spec_.soil_material);
  c.use_particle_material("Paper2 separator/potato material", spec_.potato_material);
  c.use_wall_material("Paper2 separator/chain material", spec_.chain_material);
  c.use_wall_material("Paper2 separator/blade material", spec_.blade_material);
  c.use_wall_material("Paper2 separator/frame material", spec_.frame_material);
  const SeparatorLayout g = separator_layout(spec_);
  c.set_closed_domain(g.domain);
  c.solver.gravity = g.gravity; // the tilt is applied by turning gravity (Sec. 2.2.4)
  if (spec_.delete_removed_soil)
    c.solver.sinks = g.removal_sinks();
}

void Paper2Separator::check(const CaseSetup& c) const
{
  if (!(c.solver.time_step > 0))
    throw InputError(
        "Simulation/time step = 0: the separator continues the agglomerate's state and needs "
        "an explicit time step (inputs/paper2/materials.prm)");
  if (!c.bonds.enabled)
    throw InputError("Bonds/enable = false: the agglomerate's bonds need the Bonds section "
                     "(include inputs/paper2/materials.prm)");
}

void Paper2Separator::add_walls(const CaseSetup& c, std::vector<dem::Wall>& walls)
{
  first_blade_ = static_cast<int>(walls.size()) + SeparatorWalls::blade_wall0;
  SeparatorWalls sw = separator_walls(spec_, c.material_index(spec_.chain_material),
                                      c.material_index(spec_.blade_material),
                                      c.material_index(spec_.frame_material));
  for (auto& w : sw.walls)
    walls.push_back(std::move(w));
}

InitialState Paper2Separator::initial_state(const CaseSetup& c)
{
  soil_material_ = c.material_index(spec_.soil_material);
  InitialState s;
  s.import_file = spec_.agglomerate_file;
  s.import_key = "Paper2 separator/agglomerate file";
  s.import.shift = separator_layout(spec_).agglomerate_shift;
  if (spec_.feed_at_chain_speed)
    s.import.velocity = {spec_.chain_speed, 0, 0};
  return s;
}

void Paper2Separator::check_state(CaseRun& run)
{
  const dem::DemSolver& s = run.solver();
  long long local[2] = {0, static_cast<long long>(s.bodies().size())}, totals[2];
  for (std::size_t i = 0; i < s.particles().n_owned; ++i)
    local[0] += s.particles().clump[i] == 0 && s.particles().material[i] == soil_material_;
  MPI_Allreduce(local, totals, 2, MPI_LONG_LONG, MPI_SUM, run.comm());
  start_.soil = totals[0], start_.potatoes = totals[1];
  if (start_.soil == 0 && run.options().restart.empty())
    throw InputError("Paper2 separator/agglomerate file = '" + spec_.agglomerate_file +
                     "' holds no spheres of "
                     "Paper2 separator/soil material = '" +
                     spec_.soil_material + "'");
  start_.bonds = s.bond_counts(); // a restart's: replaced by the checkpoint's (SeparatorSensors)
}

void Paper2Separator::announce(const CaseRun& run) const
{
  std::cout << "tuberflow separator " << run.options().case_file << " on " << run.ranks()
            << " rank(s): tilt " << spec_.tilt_angle_deg << " deg, blade speed "
            << spec_.blade_speed << " m/s, chain speed " << spec_.chain_speed << " m/s, "
            << rack_name(spec_.rack_type) << " rack; " << separator_layout(spec_).n_blades
            << " blades; dt = " << run.time_step() << " s, at most " << run.last_step()
            << " steps to t = " << run.setup().simulation.end_time << " s; output in "
            << run.output_dir() << "\n  agglomerate " << spec_.agglomerate_file << ": "
            << start_.soil << " soil spheres, " << start_.potatoes << " potatoes, bonds";
  for (std::size_t k = 0; k < start_.bonds.names.size(); ++k)
    std::cout << " " << start_.bonds.names[k] << " " << start_.bonds.intact[k];
  std::cout << " intact";
  if (spec_.clear_blades_at_start)
    std::cout << "\n  " << start_.soil_cleared
              << " soil spheres touching a blade at t = 0 taken out (clear blades at start)";
  if (start_.members_in_blades > 0)
    std::cout << "\n  note: " << start_.members_in_blades
              << " potato member spheres touch a blade at t = 0";
  std::cout << std::endl;
}

void Paper2Separator::attach(CaseRun& run)
{
  const SeparatorLayout g = separator_layout(spec_);
  if (run.options().restart.empty()) // a restart continues a state that is already clear
  {
    const BladesAt blades(spec_, g, 0.0);
    if (spec_.clear_blades_at_start)
      start_.soil_cleared = run.solver().remove_free_spheres_before_setup(
          [&](const dem::Vec3& x, double r) { return blades.touches(x, r); });
    const dem::ParticleStore& p = run.solver().particles();
    long long local = 0;
    for (std::size_t i = 0; i < p.n_owned; ++i)
      if (p.clump[i] != 0 && blades.touches(p.x[i], p.radius[i]))
        ++local;
    MPI_Allreduce(&local, &start_.members_in_blades, 1, MPI_LONG_LONG, MPI_SUM, run.comm());
  }
  sensors_ = &run.add_observer(
      Phase::sense, std::make_unique<SeparatorSensors>(run, g, soil_material_, start_,
                                                       spec_.check_interval, spec_.settle_time));
  run.add_observer(Phase::output, std::make_unique<SeparatorTimeSeries>(
                                      run, *sensors_, start_, spec_.time_series_interval));
  if (run.setup().output.snapshot_interval > 0)
    run.add_observer(Phase::output, std::make_unique<Snapshots>(run));
}

void Paper2Separator::finish(CaseRun& run)
{
  end_bonds_ = run.solver().bond_counts();
}

util::Json Paper2Separator::bonds_json() const
{
  util::Json bonds = util::Json::object();
  const dem::BondCounts& b0 = start_.bonds;
  for (std::size_t q = 0; q < b0.names.size(); ++q)
  {
    const long long start = b0.intact[q], intact = end_bonds_.intact[q],
                    broken = end_bonds_.broken[q] - b0.broken[q];
    const double pct = SeparatorResult::percent(start - intact, start);
    bonds[b0.names[q]] = {{"intact_at_start", start},
                          {"intact_at_end", intact},
                          {"broken_on_device", broken},
                          {"lost_with_particles", start - intact - broken},
                          {"breakage_percent", pct}};
  }
  return bonds;
}

void Paper2Separator::summary(const CaseRun& run, util::Json& j) const
{
  const Census& k = sensors_->census();
  const SeparatorResult r = result();
  const util::Json bonds = bonds_json();
  j["steps"] = run.solver().step_count();
  j["end_time_s"] = run.solver().time();
  j["wall_time_s"] = run.timing().wall_time;
  j["neighbour_rebuilds"] = run.solver().rebuilds();
  j["setting"] = {{"tilt_angle_deg", spec_.tilt_angle_deg},
                  {"blade_speed_m_s", spec_.blade_speed},
                  {"chain_speed_m_s", spec_.chain_speed},
                  {"rack_type", rack_name(spec_.rack_type)}};
  j["debris_removal_rate"] = r.debris_removal_rate();
  j["bond_breakage_potato_soil"] = r.bond_breakage(BondSpec::potato_soil);
  j["bond_breakage_soil_soil"] = r.bond_breakage(BondSpec::soil_soil);
  j["soil"] = {{"total", start_.soil},
               {"removed", k.soil_removed},
               {"collected", k.soil_collected},
               {"on_device", k.soil_on_device},
               {"lost", k.soil_lost},
               {"cleared_at_start", start_.soil_cleared}};
  j["potatoes"] = {{"total", start_.potatoes},
                   {"collected", k.potatoes_collected},
                   {"on_device", k.potatoes_on_device},
                   {"lost", k.potatoes_lost},
                   {"all_collected", k.potatoes_collected == start_.potatoes},
                   {"all_collected_time_s", sensors_->all_collected_time()}};
  j["bonds"] = bonds;
  j["device"] = {{"blades", separator_layout(spec_).n_blades},
                 {"first_blade_wall", first_blade_},
                 {"chain_length_m", spec_.chain_length},
                 {"overburden_length_m", spec_.overburden_length},
                 {"agglomerate_file", spec_.agglomerate_file}};
  j["definitions"] = {
      {"debris_removal_rate",
       "100 x soil spheres fallen through the chain (centre below the bars, upstream of the "
       "collection device) or off its tail / all soil spheres [%]"},
      {"bond_breakage",
       "100 x (bonds intact at the start - intact at the end) / intact at the start, per class; "
       "includes bonds carried away by removed soil [%]"}};
}

void Paper2Separator::report(const CaseRun& run) const
{
  if (!run.talk())
    return;
  const Census& k = sensors_->census();
  if (k.potatoes_on_device > 0)
    std::cout << "warning: Simulation/end time = " << run.setup().simulation.end_time
              << " s reached with " << k.potatoes_on_device
              << " potato(es) still on the device (summary.json: "
              << "potatoes.all_collected = false)" << std::endl;
  if (k.potatoes_lost > 0)
    std::cout << "warning: " << k.potatoes_lost << " potato(es) left the simulation box without "
              << "reaching the collection device (slid back off the chain's tail?) (summary.json: "
              << "potatoes.lost)" << std::endl;
  const SeparatorResult r = result();
  std::cout << "separator: debris removal rate " << fmt(r.debris_removal_rate()) << " %, bond "
            << "breakage potato-soil " << fmt(r.bond_breakage(BondSpec::potato_soil))
            << " %, soil-soil " << fmt(r.bond_breakage(BondSpec::soil_soil)) << " %; soil removed " << k.soil_removed
            << ", collected " << k.soil_collected << ", on device " << k.soil_on_device << ", lost "
            << k.soil_lost << " of " << start_.soil << "; " << run.solver().step_count()
            << " steps, " << fmt(run.timing().wall_time) << " s wall -> " << run.output_dir()
            << "/summary.json" << std::endl;
}

SeparatorResult Paper2Separator::result() const
{
  SeparatorResult r;
  r.soil = start_.soil;
  r.soil_removed = sensors_->census().soil_removed;
  for (int q : {BondSpec::soil_soil, BondSpec::potato_soil})
  {
    r.bonds_at_start[q] = start_.bonds.intact[q];
    r.bonds_at_end[q] = end_bonds_.intact[q];
  }
  return r;
}

const Paper2Separator& separator_of(const RunResult& r, const std::string& context)
{
  const auto* s = dynamic_cast<const Paper2Separator*>(r.machine.get());
  if (!s)
    throw InputError(context + ": the case does not enable the Paper 2 separator (Paper2 "
                               "separator/enable = true)");
  return *s;
}

std::shared_ptr<CaseComponent> make_paper2_separator()
{
  return std::make_shared<Paper2Separator>();
}
} // namespace tuberflow::apps
