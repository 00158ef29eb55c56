#include "case/generic_case.h"

#include "case/insertion_spec.h"
#include "case/standard_outputs.h"
#include "util/text.h"

#include "dem/restitution.h"

#include <iostream>

namespace tuberflow::apps
{
namespace
{
std::string fmt(double v, int digits)
{
  return util::significant(v, digits);
}

/// Restitution and damping of every pair of materials that meet (Hertz law).
void announce_pairs(const CaseRun& run)
{
  const CaseSetup& c = run.setup();
  const std::size_t n = c.materials.size();
  if (c.solver.normal_model != dem::NormalModel::hertz)
    return;
  for (std::size_t m = 0; m < n; ++m)
    for (std::size_t q = m; q < n; ++q)
    {
      if (!c.pairs_meet[m * n + q])
        continue;
      const auto& pp = run.solver().materials()(static_cast<int>(m), static_cast<int>(q));
      std::cout << "  " << c.materials[m].name << "-" << c.materials[q].name
                << ": e = " << pp.restitution << ", beta = " << pp.beta << " ("
                << (c.restitution_mapping == dem::RestitutionMapping::exact ? "exact" : "edem")
                << " map; Hertz rebound e = "
                << fmt(dem::hertz_restitution_from_beta(pp.beta,
                                                        c.solver.contact.limit_normal_force),
                       5)
                << ")\n";
    }
}

void announce_bonds(const CaseRun& run)
{
  const CaseSetup& c = run.setup();
  if (!c.bonds.enabled)
    return;
  for (const auto& b : run.solver().parameters().bonds.classes)
    std::cout << "  bonds " << b.name << ": S_n = " << b.normal_stiffness
              << " N/m^3, S_t = " << b.shear_stiffness << " N/m^3, sigma_c = " << b.normal_strength
              << " Pa, tau_c = " << b.shear_strength << " Pa, R_B = " << b.radius_multiplier
              << " min(R_a, R_b)\n";
  if (std::llround(c.bonds.formation_time / run.time_step()) > run.last_step())
    std::cout << "warning: Bonds/formation time = " << c.bonds.formation_time
              << " s is after Simulation/end time = " << c.simulation.end_time
              << " s: no bonds will form" << std::endl;
}

util::Json vec_json(const dem::Vec3& v)
{
  return util::Json::array({v.x, v.y, v.z});
}
} // namespace

InitialState Machine::initial_state(const CaseSetup& c)
{
  InitialState s;
  s.spheres = make_particles(c.insertions, c.materials);
  std::tie(s.clumps, s.members) = make_clumps(c.insertions, c.materials, s.spheres);
  return s;
}

void GenericCase::announce(const CaseRun& run) const
{
  std::cout << "tuberflow run " << run.options().case_file << " on " << run.ranks()
            << " rank(s): dt = " << run.time_step() << " s, " << run.last_step()
            << " steps to t = " << run.setup().simulation.end_time << " s, output in "
            << run.output_dir() << "\n";
  announce_pairs(run);
  announce_bonds(run);
}

void GenericCase::attach(CaseRun& run)
{
  if (run.setup().bonds.enabled)
    bonds_ = &run.add_observer(Phase::modify, std::make_unique<BondFormation>(run));
  run.add_observer(Phase::output, std::make_unique<TimeSeriesCsv>(
                                      run, [this, &run] { return progress_fields(run); }));
  if (run.setup().output.snapshot_interval > 0)
    run.add_observer(Phase::output, std::make_unique<Snapshots>(run));
}

void GenericCase::finish(CaseRun& run)
{
  final_ = run.solver().stats();
}

void GenericCase::summary(const CaseRun& run, util::Json& j) const
{
  const dem::DemSolver& s = run.solver();
  const dem::SolverStats& st = final_;
  util::Json walls = util::Json::object();
  for (const auto& w : s.walls())
    walls[w.name()] = {{"force_N", vec_json(w.total_force)},
                       {"torque_Nm", vec_json(w.total_torque)}};
  const LoopTiming& t = run.timing();
  j["steps"] = s.step_count();
  j["end_time_s"] = s.time();
  j["particles"] = st.particles;
  j["particles_removed"] = s.dropped();
  j["contacts"] = st.contacts;
  j["wall_contacts"] = st.wall_contacts;
  j["contacts_per_particle"] =
      st.particles > 0 ? 2.0 * double(st.contacts) / double(st.particles) : 0.0;
  j["kinetic_energy_J"] = st.kinetic_translational + st.kinetic_rotational;
  j["max_overlap_ratio"] = st.max_overlap_ratio;
  j["neighbour_rebuilds"] = s.rebuilds();
  j["rebalances"] = s.rebalances();
  j["wall_time_s"] = t.wall_time;
  j["timed_steps"] = t.timed_steps;
  j["timed_loop_s"] = t.timed_loop;
  j["particle_steps_per_s"] = t.particle_steps_per_s();
  j["walls"] = walls;
  if (!bonds_)
    return;
  util::Json bonds = util::Json::object();
  const dem::BondCounts& b = st.bonds;
  for (std::size_t k = 0; k < b.names.size(); ++k)
    bonds[b.names[k]] = {{"formed", b.formed[k]}, {"intact", b.intact[k]}, {"broken", b.broken[k]}};
  j["bond_formation_time_s"] = static_cast<double>(bonds_->step()) * run.time_step();
  j["bonds"] = bonds;
}

void GenericCase::report(const CaseRun& run) const
{
  if (!run.talk())
    return;
  std::cout << "done: " << run.solver().step_count() << " steps, " << final_.particles
            << " particles, " << fmt(run.timing().wall_time, 4) << " s wall, "
            << fmt(run.timing().particle_steps_per_s(), 4) << " particle-steps/s -> "
            << run.output_dir() << "/summary.json" << std::endl;
}
} // namespace tuberflow::apps
