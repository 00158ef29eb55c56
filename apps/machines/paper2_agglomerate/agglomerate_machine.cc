#include "machines/paper2_agglomerate/agglomerate_machine.h"

#include "case/case_setup.h"
#include "case/standard_outputs.h"
#include "machines/paper2_agglomerate/agglomerate_geometry.h"
#include "machines/paper2_agglomerate/plot_agglomerate.h"
#include "util/text.h"

#include "dem/material.h"

#include <algorithm>
#include <iostream>

namespace tuberflow::apps
{
namespace
{
std::string fmt(double v, int digits = 4)
{
  return util::significant(v, digits);
}

bool contains(const std::vector<std::string>& v, const std::string& x)
{
  return std::find(v.begin(), v.end(), x) != v.end();
}

/// The count of bond class `name` in `v` (indexed like b.names): 0 if there is no such class,
/// null if `v` is empty (the counts after bonding of a run stopped before it bonded).
util::Json count_of(const dem::BondCounts& b, const std::string& name,
                    const std::vector<std::int64_t>& v)
{
  if (v.empty())
    return nullptr;
  for (std::size_t k = 0; k < b.names.size() && k < v.size(); ++k)
    if (b.names[k] == name)
      return static_cast<long long>(v[k]);
  return 0;
}

double rayleigh_of(const CaseRun& run, const Paper2AgglomerateSpec& a, int soil)
{
  return dem::rayleigh_time(a.soil_radius, run.setup().materials[soil]);
}
} // namespace

void Paper2Agglomerate::configure(CaseSetup& c)
{
  c.use_particle_material("Paper2 agglomerate/soil material", spec_.soil_material);
  c.use_particle_material("Paper2 agglomerate/potato material", spec_.potato_material);
  c.use_wall_material("Paper2 agglomerate/trough material", spec_.trough_material);
  c.use_wall_material("Paper2 agglomerate/plane material", spec_.plane_material);
  c.set_closed_domain(agglomerate_domain(spec_));
}

void Paper2Agglomerate::check(const CaseSetup& c) const
{
  if (!c.bonds.enabled)
    throw InputError("Bonds/enable = false in " + c.file +
                     ": the agglomerate needs parallel bonds");
  if (!contains(c.bonds.soil_materials, spec_.soil_material))
    throw InputError("Bonds/soil materials does not contain Paper2 agglomerate/soil material = '" +
                     spec_.soil_material + "'");
  if (spec_.soil_bond_rule == Paper2AgglomerateSpec::SoilBondRule::compaction &&
      c.solver.normal_model != dem::NormalModel::hertz)
    throw InputError("Paper2 agglomerate/soil-soil bond rule = compaction measures the compaction "
                     "force with the Hertz law: it needs Contact model/normal force = hertz (is "
                     "linear)");
  if (spec_.potato_count > 0 && !contains(c.bonds.potato_materials, spec_.potato_material))
    throw InputError(
        "Bonds/potato materials does not contain Paper2 agglomerate/potato material = '" +
        spec_.potato_material + "'");
}

void Paper2Agglomerate::add_walls(const CaseSetup& c, std::vector<dem::Wall>& walls)
{
  walls_.floor = walls.size(); // trough_walls(): floor first, then the four sides
  for (auto& w : trough_walls(spec_, c.material_index(spec_.trough_material)))
    walls.push_back(std::move(w));
  walls_.plane = walls.size();
  walls_.park_z = spec_.trough_height + spec_.plane_clearance + spec_.soil_radius;
  walls.push_back(load_plane(spec_, c.material_index(spec_.plane_material), walls_.park_z));
}

InitialState Paper2Agglomerate::initial_state(const CaseSetup& c)
{
  soil_material_ = c.material_index(spec_.soil_material);
  const int potato = c.material_index(spec_.potato_material);
  AgglomerateFill fill =
      make_agglomerate_fill(spec_, soil_material_, c.materials[soil_material_].density, potato,
                            c.materials[potato].density);
  soil_count_ = static_cast<long long>(fill.soil.size());
  potato_masses_ = fill.potato_masses;
  for (std::size_t i = 0; i < fill.soil.size(); ++i)
    total_mass_ += fill.soil.mass[i];
  for (double m : fill.potato_masses)
    total_mass_ += m;
  soil_mass_ = fill.soil.size() ? fill.soil.mass[0] : 0.0;
  InitialState s;
  s.spheres = std::move(fill.soil);
  s.clumps = std::move(fill.potatoes);
  s.members = std::move(fill.potato_spheres);
  return s;
}

void Paper2Agglomerate::announce(const CaseRun& run) const
{
  const CaseSetup& c = run.setup();
  const double bond_dt = dem::bond_stable_time_step(c.solver.bonds.classes[BondSpec::soil_soil],
                                                    spec_.soil_radius, soil_mass_);
  std::cout << "tuberflow agglomerate " << run.options().case_file << " on " << run.ranks()
            << " rank(s): " << soil_count_ << " soil spheres, " << potato_masses_.size()
            << " potatoes (";
  for (std::size_t k = 0; k < potato_masses_.size(); ++k)
    std::cout << (k ? ", " : "") << fmt(potato_masses_[k], 3);
  std::cout << " kg), trough " << spec_.trough_length << " x " << spec_.trough_width << " m, load "
            << spec_.load_force << " N\n  dt = " << run.time_step() << " s (soil Rayleigh time "
            << fmt(rayleigh_of(run, spec_, soil_material_), 3) << " s, bond stability bound "
            << fmt(bond_dt, 3) << " s), output in " << run.output_dir() << std::endl;
}

void Paper2Agglomerate::attach(CaseRun& run)
{
  stages_ = &run.add_observer(
      Phase::drive, std::make_unique<AgglomerateStages>(run, spec_, walls_, soil_material_));
  if (run.setup().output.snapshot_interval > 0)
    run.add_observer(Phase::output, std::make_unique<Snapshots>(run));
}

util::Json Paper2Agglomerate::stage_json() const
{
  const StageRecord& r = stages_->record();
  return {{"settle_end_s", r.compress_start},
          {"settle_kinetic_energy_J", r.settle_kinetic_energy},
          {"compress_start_s", r.compress_start},
          {"compress_end_s", r.compress_end},
          {"release_start_s", r.release_start},
          {"release_end_s", r.release_end},
          {"bond_moment", Paper2AgglomerateSpec::name(spec_.bond_moment)},
          {"bond_time_s", r.bond_time},
          {"soil_soil_bond_rule",
           spec_.soil_bond_rule == Paper2AgglomerateSpec::SoilBondRule::compaction
               ? "compaction"
               : "contact reach"},
          {"compacted_soil_soil_pairs", r.compacted_pairs}};
}

util::Json Paper2Agglomerate::load_json(const CaseRun& run) const
{
  const StageRecord& r = stages_->record();
  return {{"target_N", spec_.load_force},
          {"reached", r.reached},
          {"tolerance", spec_.load_tolerance},
          {"hold_time_s", double(r.held) * run.time_step()},
          {"plane_force_at_bonding_N", r.final_plane_force},
          {"hold_mean_force_N", r.hold_force},
          {"hold_rms_relative_error", r.hold_rms_error},
          {"hold_max_relative_error", r.hold_max_error},
          {"servo_gain_m_per_s_N", spec_.servo_gain},
          {"servo_max_speed_m_per_s", spec_.servo_max_speed}};
}

util::Json Paper2Agglomerate::bed_json() const
{
  const StageRecord& r = stages_->record();
  return {{"settled_top_m", r.settled_top},
          {"compressed_height_m", r.compressed_height},
          {"compressed_soil_height_q99_m", r.compressed_q99},
          {"relaxed_top_m", r.final_top},
          {"relaxed_soil_height_q99_m", r.final_q99}};
}

util::Json Paper2Agglomerate::bond_json() const
{
  const StageRecord& r = stages_->record();
  const dem::BondCounts& b = r.final_stats.bonds;
  util::Json j = util::Json::object();
  for (std::size_t k = 0; k < b.names.size(); ++k)
    j[b.names[k]] = {{"formed", b.formed[k]},
                     {"intact_after_bonding", count_of(b, b.names[k], r.after_bonding.intact)},
                     {"intact", b.intact[k]},
                     {"broken", b.broken[k]}};
  return j;
}

void Paper2Agglomerate::summary(const CaseRun& run, util::Json& j) const
{
  const CaseSetup& c = run.setup();
  const dem::DemSolver& s = run.solver();
  const StageRecord& r = stages_->record();
  const dem::BondCounts& b = r.final_stats.bonds;
  const std::vector<std::int64_t>& after = r.after_bonding.intact;
  const double weight = total_mass_ * dem::norm(c.solver.gravity);
  const long long potatoes = static_cast<long long>(potato_masses_.size());
  j["soil_rayleigh_time_s"] = rayleigh_of(run, spec_, soil_material_);
  j["bond_stable_time_step_s"] = dem::bond_stable_time_step(
      c.solver.bonds.classes[BondSpec::soil_soil], spec_.soil_radius, soil_mass_);
  j["steps"] = s.step_count();
  j["end_time_s"] = s.time();
  j["soil_particles"] = soil_count_;
  j["potatoes"] = potatoes;
  j["potato_masses_kg"] = potato_masses_;
  j["particles_removed"] = s.dropped();
  j["total_mass_kg"] = total_mass_;
  j["stages"] = stage_json();
  j["stages"]["relax_end_s"] = s.time();
  j["load"] = load_json(run);
  j["equilibrium_during_hold"] = {
      {"plane_force_N", r.hold_force},
      {"weight_N", weight},
      {"trough_reaction_N", r.hold_trough},
      {"floor_reaction_N", r.hold_floor},
      {"relative_residual", (r.hold_trough - r.hold_force - weight) / (r.hold_force + weight)}};
  j["bed"] = bed_json();
  j["max_overlap_ratio_compressed"] = r.compressed_overlap;
  j["max_overlap_ratio"] = r.final_stats.max_overlap_ratio;
  j["kinetic_energy_compressed_J"] = r.compressed_kinetic_energy;
  j["kinetic_energy_J"] = r.final_stats.kinetic_translational + r.final_stats.kinetic_rotational;
  j["bonds"] = bond_json();
  j["counts"] = {{"soil_particles", soil_count_},
                 {"potatoes", potatoes},
                 {"potato_soil_bonds_after_bonding", count_of(b, "potato_soil", after)},
                 {"soil_soil_bonds_after_bonding", count_of(b, "soil_soil", after)},
                 {"potato_soil_bonds_after_relax", count_of(b, "potato_soil", b.intact)},
                 {"soil_soil_bonds_after_relax", count_of(b, "soil_soil", b.intact)}};
  j["paper"] = {{"soil_particles", paper2::soil_spheres},
                {"potatoes", paper2::potatoes},
                {"potato_soil_bonds", paper2::potato_soil_bonds},
                {"soil_soil_bonds", paper2::soil_soil_bonds}};
  j["contacts"] = r.final_stats.contacts;
  j["neighbour_rebuilds"] = s.rebuilds();
  j["rebalances"] = s.rebalances();
  j["wall_time_s"] = run.timing().wall_time;
  j["state_file"] = "agglomerate.h5";
}

void Paper2Agglomerate::report(const CaseRun& run) const
{
  if (run.options().plot)
    plot_agglomerate(run.options().python, run.output_dir());
  if (!run.talk())
    return;
  const StageRecord& r = stages_->record();
  const dem::BondCounts& b = r.final_stats.bonds;
  const std::vector<std::int64_t>& after = r.after_bonding.intact;
  std::cout << "done: " << soil_count_ << " soil, " << potato_masses_.size()
            << " potatoes; bonds after bonding / after relax: potato_soil "
            << count_of(b, "potato_soil", after) << " / " << count_of(b, "potato_soil", b.intact)
            << ", soil_soil " << count_of(b, "soil_soil", after) << " / "
            << count_of(b, "soil_soil", b.intact) << " (paper " << paper2::soil_spheres << " / "
            << paper2::potatoes << " / " << paper2::potato_soil_bonds << " / "
            << paper2::soil_soil_bonds << "); load " << (r.reached ? "reached" : "NOT reached")
            << ", " << fmt(run.timing().wall_time) << " s wall -> " << run.output_dir()
            << "/summary.json" << std::endl;
}

std::shared_ptr<CaseComponent> make_paper2_agglomerate()
{
  return std::make_shared<Paper2Agglomerate>();
}
} // namespace tuberflow::apps
