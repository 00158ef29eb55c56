#include "machines/paper1_rig/rig_machine.h"

#include "case/case_setup.h"
#include "case/output_file.h"
#include "machines/paper1_rig/rig_geometry.h"
#include "machines/paper1_rig/rig_sensors.h"
#include "util/text.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <iostream>

namespace tuberflow::apps
{
namespace
{
/// Width of the bins of the angular-velocity histogram [rad/s]; bins on whole multiples of it.
constexpr double histogram_bin = 2.0;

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

util::Json histogram(const std::vector<double>& w)
{
  std::vector<double> edges, counts;
  if (!w.empty())
  {
    const double lo =
        histogram_bin * std::floor(*std::min_element(w.begin(), w.end()) / histogram_bin);
    const double hi =
        histogram_bin * (std::floor(*std::max_element(w.begin(), w.end()) / histogram_bin) + 1);
    for (double e = lo; e <= hi + 1e-9; e += histogram_bin)
      edges.push_back(e);
    counts.assign(edges.size() - 1, 0.0);
    for (double x : w)
      counts[std::min(counts.size() - 1, static_cast<std::size_t>((x - lo) / histogram_bin))] += 1;
  }
  return {{"bin_edges", edges}, {"counts", counts}};
}

void write_omega_samples(const std::string& dir, const std::vector<dem::BodyEvent>& spins)
{
  OutputFile f(dir + "/omega_samples.csv", true);
  f.open();
  f.out() << "body_id,time_s,omega_rad_per_s\n" << std::setprecision(10);
  for (const auto& e : spins)
    f.out() << e.body << "," << e.time << "," << e.value << "\n";
  f.commit();
}

std::string fmt(double v, int digits)
{
  return util::significant(v, digits);
}
} // namespace

void Paper1Rig::configure(CaseSetup& c)
{
  c.use_particle_material("Paper1 rig/tuber material", spec_.tuber_material);
  c.use_wall_material("Paper1 rig/belt material", spec_.belt_material);
  c.use_wall_material("Paper1 rig/plate material", spec_.plate_material);
  c.use_wall_material("Paper1 rig/box material", spec_.box_material);
  c.set_closed_domain(rig_layout(spec_).domain);
  if (spec_.compliant_belt)
  {
    const std::string given = spec_.strap_surface_file;
    spec_.strap_surface_file = c.resolve(given);
    if (!std::ifstream(spec_.strap_surface_file).good())
      throw InputError("Paper1 rig/strap surface file = '" + given +
                       "': file not found (looked for " + spec_.strap_surface_file + ")");
  }
}

void Paper1Rig::add_walls(const CaseSetup& c, std::vector<dem::Wall>& walls)
{
  plate_wall_ = static_cast<int>(walls.size()) + RigWalls::plate_wall;
  RigWalls rw =
      rig_walls(spec_, c.material_index(spec_.belt_material),
                c.material_index(spec_.plate_material), c.material_index(spec_.box_material));
  const int belt = static_cast<int>(walls.size()); // rig_walls: the rod belt first
  for (auto& w : rw.walls)
    walls.push_back(std::move(w));
  if (spec_.compliant_belt)
  {
    walls.push_back(strap_wall(spec_, c.material_index(spec_.belt_material)));
    auto& rods = std::get<dem::RodBeltGeometry>(walls[static_cast<std::size_t>(belt)].geometry());
    rods.carriers = {static_cast<int>(walls.size()) - 1};
    rods.offset_bound = spec_.strap_offset_bound;
    rods.offset_bound_key = "Paper1 rig/strap offset bound";
    // A rod centre on the upper strand is a rod radius above the strap's top face; the strap's
    // bottom face and the lower strand are farther (thickness, sprocket diameter).
    rods.carrier_reach = spec_.rod_diameter;
  }
}

InitialState Paper1Rig::initial_state(const CaseSetup& c)
{
  InitialState s = GenericCase::initial_state(c);
  dem::GlobalId next_clump = 1, next_sphere = 1;
  for (std::size_t k = 0; k < s.clumps.size(); ++k)
    next_clump = std::max(next_clump, s.clumps.gid[k] + 1);
  for (const dem::ParticleStore* p : {&s.spheres, &s.members})
    for (std::size_t i = 0; i < p->size(); ++i)
      next_sphere = std::max(next_sphere, p->gid[i] + 1);
  const int mat = c.material_index(spec_.tuber_material);
  auto [bodies, members] =
      rig_tubers(spec_, mat, c.materials[mat].density, next_clump, next_sphere);
  for (std::size_t k = 0; k < bodies.size(); ++k)
    s.clumps.append(bodies, k);
  for (std::size_t i = 0; i < members.size(); ++i)
    s.members.push_back_from(members, i);
  s.members.n_owned = s.members.size();
  return s;
}

void Paper1Rig::attach(CaseRun& run)
{
  GenericCase::attach(run);
  const RigLayout g = rig_layout(spec_);
  sensors_ = &run.add_observer(
      Phase::sense,
      std::make_unique<RigSensors>(run, g.retention, plate_wall_, g.spin_axis, spec_.check_interval,
                                   run.initial().clump_mass, run.initial().clumps));
}

std::string Paper1Rig::progress_fields(const CaseRun& run) const
{
  return "  retained " + std::to_string(sensors_->retained()) + "/" +
         std::to_string(sensors_->tubers()) + "  fallen " + std::to_string(run.solver().dropped()) +
         "  spins " + std::to_string(sensors_->spins());
}

void Paper1Rig::finish(CaseRun& run)
{
  GenericCase::finish(run);
  const auto retained = dem::gather_events(sensors_->retention().local_events(), run.comm());
  const auto spins = dem::gather_events(sensors_->spin().local_events(), run.comm());
  RigResult& r = result_;
  r.spec = spec_;
  r.belt_empty = sensors_->belt_empty();
  for (const auto& e : retained)
    r.retained_mass += e.value;
  for (const auto& e : spins)
    r.omega_values.push_back(e.value);
  r.relative_throughput = 100.0 * r.retained_mass / sensors_->initial_mass(); // Eq. 2
  r.relative_throughput_count = 100.0 * double(retained.size()) / double(sensors_->tubers());
  r.omega_samples = static_cast<long long>(r.omega_values.size());
  r.retained_tubers = static_cast<long long>(retained.size());
  r.omega_mean = mean_of(r.omega_values);
  r.omega_std = std_of(r.omega_values);
  if (run.rank() == 0)
    write_omega_samples(run.output_dir(), spins);
  if (run.talk() && !r.belt_empty)
    std::cout << "warning: Simulation/end time = " << run.setup().simulation.end_time
              << " s reached with "
              << sensors_->tubers() - r.retained_tubers - run.solver().dropped()
              << " tuber(s) still on the rig (summary.json: rig.belt_empty = false)" << std::endl;
}

void Paper1Rig::summary(const CaseRun& run, util::Json& j) const
{
  GenericCase::summary(run, j);
  const RigResult& r = result_;
  j["rig"] = {{"belt_speed_m_per_min", 60.0 * spec_.belt_speed},
              {"belt_slip", spec_.belt_slip},
              {"head_angle_deg", spec_.head_angle_deg},
              {"base_height_mm", 1000.0 * spec_.base_height},
              {"potato_set", spec_.potato_set},
              {"tuber_shape", spec_.shape == Paper1RigSpec::Shape::clump ? "clump" : "sphere"},
              {"tubers", sensors_->tubers()},
              {"initial_mass_kg", sensors_->initial_mass()},
              {"retained_tubers", r.retained_tubers},
              {"retained_mass_kg", r.retained_mass},
              {"fallen_tubers", run.solver().dropped()},
              {"belt_empty", r.belt_empty}};
  j["relative_throughput"] = r.relative_throughput;
  j["relative_throughput_count"] = r.relative_throughput_count;
  j["omega_after_impact"] = {{"mean", r.omega_mean},      {"std", r.omega_std},
                             {"count", r.omega_samples},  {"axis", std::vector<double>{0, 1, 0}},
                             {"samples", r.omega_values}, {"histogram", histogram(r.omega_values)}};
}

void Paper1Rig::report(const CaseRun& run) const
{
  if (run.talk())
    std::cout << "rig: T_rel = " << fmt(result_.relative_throughput, 4) << " % by mass ("
              << fmt(result_.relative_throughput_count, 4) << " % by count), omega after impact "
              << fmt(result_.omega_mean, 3) << " +- " << fmt(result_.omega_std, 3) << " rad/s ("
              << result_.omega_samples << " tubers)" << std::endl;
  GenericCase::report(run);
}

const Paper1Rig& rig_of(const RunResult& r, const std::string& context)
{
  const auto* rig = dynamic_cast<const Paper1Rig*>(r.machine.get());
  if (!rig)
    throw InputError(context +
                     ": the case does not enable the Paper 1 rig (Paper1 rig/enable = true)");
  return *rig;
}

std::shared_ptr<CaseComponent> make_paper1_rig()
{
  return std::make_shared<Paper1Rig>();
}
} // namespace tuberflow::apps
