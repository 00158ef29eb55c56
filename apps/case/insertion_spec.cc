#include "case/insertion_spec.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <random>

namespace tuberflow::apps
{
namespace
{
void declare_batch(prm::ParameterHandler& prm, const CaseNames& names, const std::string& b)
{
  namespace Patterns = prm::Patterns;
  prm.enter_subsection(b);
  prm.declare_entry("type", "lattice", Patterns::Selection("lattice|data file"),
                    "lattice: jittered lattice in a box region; data file: LAMMPS/LIGGGHTS "
                    "read_data file (Atoms: id type diameter density x y z).");
  prm.declare_entry("material", "", RequiredSelection(selection(names.materials)),
                    "Particle material, one of Materials/names (required).");
  prm.declare_entry("shape", "sphere", Patterns::Selection("sphere|tuber"),
                    "sphere; tuber: Paper 1 six-sphere rigid clumps (Table 1), scaled per tuber by "
                    "its mass (Eq. 1), centres on a lattice in the region, random orientations");
  // Required for tubers (Paper 1, Table 1: mean mass 0.1199 kg, std 0.030 kg, length 74.8 mm,
  // tip radius 21.4 mm; inputs/paper1/rig.prm).
  prm.declare_entry("tuber mean mass", "", Required(Patterns::Double(0)),
                    "tuber: mean mass [kg] (required)");
  prm.declare_entry("tuber mass std", "", Required(Patterns::Double(0)),
                    "tuber: mass standard deviation [kg] (required)");
  prm.declare_entry("tuber length", "", Required(Patterns::Double(0)),
                    "tuber: mean length [m] (required)");
  prm.declare_entry("tuber tip radius", "", Required(Patterns::Double(0)),
                    "tuber: mean tip radius [m] (required)");
  prm.declare_entry("count", "", Required(Patterns::Integer(0)),
                    "lattice: number of spheres or tubers (> 0, required)");
  prm.declare_entry("radius", "", Required(Patterns::Double(0)),
                    "lattice, spheres: mean radius [m] (> 0, required)");
  prm.declare_entry("radius spread", "0", Patterns::Double(0, 0.9),
                    "lattice: radii uniform in radius x [1 - spread, 1 + spread] [-]");
  declare_required_vec(prm, "lower corner", "lattice: region lower corner [m]");
  declare_required_vec(prm, "upper corner", "lattice: region upper corner [m]");
  declare_vec(prm, "velocity", "0, 0, 0", "lattice: initial velocity [m/s]");
  prm.declare_entry("gap", "0.2", Patterns::Double(0, 10),
                    "lattice: gap between lattice neighbours relative to the largest radius [-]");
  prm.declare_entry("seed", "1", Patterns::Integer(0), "lattice: random seed (jitter, radii)");
  prm.declare_entry("file", "", Patterns::Anything(), "data file: path (relative to the .prm)");
  prm.leave_subsection();
}

void parse_tuber(Section& s, InsertionSpec& ins)
{
  ins.tuber.mean_mass = s.positive("tuber mean mass");
  ins.tuber.mass_std = s.real("tuber mass std");
  ins.tuber.length = s.positive("tuber length");
  ins.tuber.tip_radius = s.positive("tuber tip radius");
  if (!(ins.tuber.length > 2 * ins.tuber.tip_radius))
    throw InputError(s.path("tuber length") + " = " + s.text("tuber length") +
                     " must exceed twice the tip radius (" + s.text("tuber tip radius") + ")");
  if (!(ins.tuber.mass_std < 0.5 * ins.tuber.mean_mass))
    throw InputError(s.path("tuber mass std") + " = " + s.text("tuber mass std") +
                     " must be below half the mean mass (masses are drawn within 2 std)");
  if (s.text("type") != "lattice")
    throw InputError(s.path("type") + ": tubers are inserted on a lattice");
}

void parse_lattice(Section& s, dem::LatticeInsertion& L, bool spheres)
{
  L.count = s.integer("count");
  if (L.count <= 0)
    throw InputError(s.path("count") + " = " + std::to_string(L.count) + " must be > 0");
  if (spheres) // tubers: the lattice spacing follows from the largest tuber
  {
    L.radius = s.positive("radius");
    L.radius_spread = s.real("radius spread");
  }
  L.region = {s.vec("lower corner"), s.vec("upper corner")};
  for (int d = 0; d < 3; ++d)
    if (!(L.region.hi[d] > L.region.lo[d]))
      throw InputError(s.path("upper corner") + " must exceed " + s.path("lower corner") +
                       " in every direction: the insertion region is empty");
  L.velocity = s.vec("velocity");
  L.gap = s.real("gap");
  L.seed = static_cast<std::uint64_t>(s.integer("seed"));
}

InsertionSpec parse_batch(Section& s, const std::string& case_dir, const std::string& name)
{
  InsertionSpec ins;
  ins.name = name;
  ins.material = s.required_text("material", "Materials/names");
  ins.shape =
      s.text("shape") == "tuber" ? InsertionSpec::Shape::tuber : InsertionSpec::Shape::sphere;
  if (ins.shape == InsertionSpec::Shape::tuber)
    parse_tuber(s, ins);
  if (s.text("type") == "lattice")
  {
    ins.type = InsertionSpec::Type::lattice;
    parse_lattice(s, ins.lattice, ins.shape == InsertionSpec::Shape::sphere);
  }
  else
  {
    ins.type = InsertionSpec::Type::data_file;
    const std::string file = s.text("file");
    ins.file = file.empty() || file[0] == '/' ? file : case_dir + "/" + file;
    if (!std::ifstream(ins.file).good())
      throw InputError(s.path("file") + " = '" + file + "': file not found (looked for " +
                       ins.file + ")");
  }
  return ins;
}

/// The index of the batch's material (no fallback: Insertion/<batch>/material is required).
int material_of(const std::vector<dem::Material>& materials, const InsertionSpec& ins)
{
  for (std::size_t m = 0; m < materials.size(); ++m)
    if (materials[m].name == ins.material)
      return static_cast<int>(m);
  throw InputError("Insertion/" + ins.name + "/material = '" + ins.material +
                   "' is not one of Materials/names");
}

/// The spheres of one sphere batch, ids from next_id.
dem::ParticleStore sphere_batch(const InsertionSpec& ins,
                                const std::vector<dem::Material>& materials, dem::GlobalId next_id)
{
  const int mat = material_of(materials, ins);
  try
  {
    if (ins.type == InsertionSpec::Type::data_file)
      return dem::read_lammps_data(ins.file, mat, next_id - 1);
    dem::LatticeInsertion L = ins.lattice;
    L.material = mat;
    L.density = materials[mat].density;
    return dem::make_lattice(L, next_id);
  }
  catch (const std::invalid_argument& e)
  {
    throw InputError("Insertion/" + ins.name + ": " + e.what());
  }
}

/// Centres of one tuber batch on a lattice with room for the largest tuber in any orientation.
dem::ParticleStore tuber_sites(const InsertionSpec& ins, const dem::TuberModel& model,
                               const dem::ClumpShape& mean, int mat)
{
  const double s_max = std::cbrt((model.mean_mass + 2.2 * model.mass_std) / mean.mass);
  dem::LatticeInsertion L = ins.lattice;
  L.radius = s_max * 0.5 * model.length;
  L.radius_spread = 0;
  L.density = model.density;
  L.material = mat;
  try
  {
    return dem::make_lattice(L, 0);
  }
  catch (const std::invalid_argument& e)
  {
    throw InputError("Insertion/" + ins.name + ": " + e.what());
  }
}

/// Appends the clumps of one tuber batch (masses per Eq. 1, random orientations).
void tuber_batch(const InsertionSpec& ins, const std::vector<dem::Material>& materials,
                 dem::BodyStore& bodies, dem::ParticleStore& members, dem::GlobalId& next_clump,
                 dem::GlobalId& next_sphere)
{
  const int mat = material_of(materials, ins);
  dem::TuberModel model = ins.tuber;
  model.density = materials[mat].density;
  dem::ClumpShape mean;
  try
  {
    mean = dem::mean_tuber(model);
  }
  catch (const std::invalid_argument& e)
  {
    throw InputError("Insertion/" + ins.name + ": " + e.what());
  }
  const auto masses = dem::tuber_masses(static_cast<int>(ins.lattice.count), model.mean_mass,
                                        model.mass_std, ins.lattice.seed);
  const dem::ParticleStore sites = tuber_sites(ins, model, mean, mat);
  std::mt19937_64 rng(ins.lattice.seed + 7919);
  std::normal_distribution<double> n01(0.0, 1.0);
  for (std::size_t k = 0; k < sites.size(); ++k)
  {
    const dem::ClumpShape t = dem::scale_to_mass(mean, masses[k]);
    dem::Quaternion q{n01(rng), n01(rng), n01(rng), n01(rng)}; // uniform random orientation
    q.normalize();
    const dem::GlobalId id = next_clump++;
    bodies.push_back(id, t.mass, t.inertia, sites.x[k], ins.lattice.velocity, q, {});
    for (std::size_t m = 0; m < t.offsets.size(); ++m)
    {
      members.push_back_sphere(next_sphere++, mat, t.radii[m], t.mass,
                               sites.x[k] + q.rotate(t.offsets[m]), ins.lattice.velocity, {});
      members.clump.back() = id;
      members.body_offset.back() = t.offsets[m];
    }
  }
}
} // namespace

void InsertionSpec::declare_parameters(prm::ParameterHandler& prm, const CaseNames& names)
{
  prm.enter_subsection("Insertion");
  prm.declare_entry("names", "", prm::Patterns::List(prm::Patterns::Anything()),
                    "Names of the insertion batches (all inserted at t = 0).");
  for (const auto& b : names.insertions)
    declare_batch(prm, names, b);
  prm.leave_subsection();
}

std::vector<InsertionSpec> InsertionSpec::parse_parameters(Section& s, const std::string& case_dir)
{
  std::vector<InsertionSpec> batches;
  s.enter("Insertion");
  for (const auto& b : prm::split_string_list(s.text("names")))
  {
    s.enter(b);
    batches.push_back(parse_batch(s, case_dir, b));
    s.leave();
  }
  s.leave();
  return batches;
}

dem::ParticleStore make_particles(const std::vector<InsertionSpec>& insertions,
                                  const std::vector<dem::Material>& materials)
{
  dem::ParticleStore all;
  dem::GlobalId next_id = 1;
  for (const auto& ins : insertions)
  {
    if (ins.shape == InsertionSpec::Shape::tuber)
      continue;
    dem::ParticleStore batch = sphere_batch(ins, materials, next_id);
    for (std::size_t k = 0; k < batch.size(); ++k)
      next_id = std::max(next_id, batch.gid[k] + 1);
    if (all.size() == 0)
      all = std::move(batch); // no copy of a large bed
    else
      for (std::size_t k = 0; k < batch.size(); ++k)
        all.push_back_from(batch, k);
  }
  all.n_owned = all.size();
  // Ids must be unique (data files may collide with earlier batches).
  std::vector<dem::GlobalId> ids(all.gid);
  std::sort(ids.begin(), ids.end());
  if (std::adjacent_find(ids.begin(), ids.end()) != ids.end())
    throw InputError(
        "Insertion: two batches produce the same particle id; put data-file batches first");
  return all;
}

std::pair<dem::BodyStore, dem::ParticleStore>
make_clumps(const std::vector<InsertionSpec>& insertions,
            const std::vector<dem::Material>& materials, const dem::ParticleStore& spheres)
{
  dem::BodyStore bodies;
  dem::ParticleStore members;
  dem::GlobalId next_sphere = 1, next_clump = 1;
  for (std::size_t i = 0; i < spheres.size(); ++i)
    next_sphere = std::max(next_sphere, spheres.gid[i] + 1);
  for (const auto& ins : insertions)
    if (ins.shape == InsertionSpec::Shape::tuber)
      tuber_batch(ins, materials, bodies, members, next_clump, next_sphere);
  members.n_owned = members.size();
  return {bodies, members};
}
} // namespace tuberflow::apps
